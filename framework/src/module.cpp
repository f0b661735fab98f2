#include "lida/module.hpp"

#include "lida/agent.hpp"

namespace lida {

ModuleContext::ModuleContext(Agent& agent, std::string name, std::string type)
    : agent_(agent), name_(std::move(name)), type_(std::move(type)) {
  log_ = agent_.logs().get("lida." + name_);
  rng_ = agent_.rng().derive(name_);
}

std::int64_t ModuleContext::tick() const { return agent_.current_tick(); }
std::int64_t ModuleContext::cycle() const { return agent_.current_cycle(); }

const std::vector<Module*>& ModuleContext::connected(const std::string& name) const {
  static const std::vector<Module*> none;
  auto it = connections_.find(name);
  return it == connections_.end() ? none : it->second;
}

void ModuleContext::bad_connection(const std::string& name, Module* m) const {
  throw ConfigError("module '" + name_ + "': connection '" + name + "' is module '" + m->name() +
                    "' of type '" + m->type() + "', which does not implement the interface this module needs");
}

Task* ModuleContext::spawn(std::unique_ptr<Task> task, std::int64_t delay) {
  if (task->name().empty()) task->set_name(name_);
  return agent_.tasks().add(std::move(task), delay);
}

void ModuleContext::cancel(Task* task) { agent_.tasks().cancel(task); }

Environment* ModuleContext::environment() const { return agent_.environment(); }

const Registry& ModuleContext::registry() const {
  const Registry* r = agent_.building_registry();
  if (r == nullptr) throw std::logic_error("module '" + name_ + "': the registry is reachable only in configure()");
  return *r;
}

void ModuleContext::emit(const std::string& kind, const std::function<void(Json&)>& fill) {
  agent_.emit(name_, kind, fill);
}

bool ModuleContext::listening() const { return agent_.listening(); }

}  // namespace lida
