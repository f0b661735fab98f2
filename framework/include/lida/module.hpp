#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lida/error.hpp"
#include "lida/events.hpp"
#include "lida/logging.hpp"
#include "lida/params.hpp"
#include "lida/random.hpp"
#include "lida/task.hpp"
#include "lida/world.hpp"

namespace lida {

class Agent;
class Module;
class Registry;

// What a module may use of its agent: its connections, its logger and random stream, the
// task manager (to spawn codelets), the environment (senses and motor plant only) and the
// event stream. One per module instance.
class ModuleContext {
 public:
  ModuleContext(Agent& agent, std::string name, std::string type);

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }
  Logger& log() { return log_; }
  Rng& rng() { return rng_; }
  std::int64_t tick() const;
  std::int64_t cycle() const;

  // The single module connected under `name`, or nullptr for an optional one left out.
  template <class T>
  T* connection(const std::string& name) const {
    const auto& mods = connected(name);
    if (mods.empty()) return nullptr;
    return checked<T>(name, mods.front());
  }
  // Every module connected under `name` (for `multiple` connections).
  template <class T>
  std::vector<T*> connections(const std::string& name) const {
    std::vector<T*> out;
    for (Module* m : connected(name)) out.push_back(checked<T>(name, m));
    return out;
  }

  Task* spawn(std::unique_ptr<Task> task, std::int64_t delay = -1);
  void cancel(Task* task);

  // The world as the body feels it; nullptr for an agent without a world.
  Environment* environment() const;

  // The registry the agent is built from, for a module that makes extension objects (e.g.
  // its η policy) while it is configured. Only during configure(): the agent may outlive
  // the registry (throws std::logic_error afterwards).
  const Registry& registry() const;

  // Emits an event; `fill` writes its data and is called only when someone listens.
  void emit(const std::string& kind, const std::function<void(Json&)>& fill = {});
  bool listening() const;

  void set_connections(std::map<std::string, std::vector<Module*>> c) { connections_ = std::move(c); }

 private:
  const std::vector<Module*>& connected(const std::string& name) const;
  template <class T>
  T* checked(const std::string& name, Module* m) const {
    T* t = dynamic_cast<T*>(m);
    if (t == nullptr) bad_connection(name, m);
    return t;
  }
  [[noreturn]] void bad_connection(const std::string& name, Module* m) const;

  Agent& agent_;
  std::string name_;
  std::string type_;
  Logger log_;
  Rng rng_;
  std::map<std::string, std::vector<Module*>> connections_;
};

// A module of a LIDA-style agent.
//
// Lifecycle: configure (params → state, connections resolved, problems into `diag`; nothing
// runs yet) → start → every tick decay(1) and the module's tasks → stop. reset() returns the
// short-term state to its start value between trials; long-term state survives it.
class Module {
 public:
  virtual ~Module() = default;

  virtual void configure(const Params& params, Diagnostics& diag) {
    (void)params;
    (void)diag;
  }
  virtual void start() {}
  // Called once per tick that passes, before that tick's tasks.
  virtual void decay(std::int64_t ticks) { (void)ticks; }
  virtual void stop() {}
  virtual void reset() {}
  // Printable content for logs and the step prompt (`p <module>`).
  virtual std::string summary() const { return "(no content)"; }

  const std::string& name() const { return ctx_->name(); }
  const std::string& type() const { return ctx_->type(); }
  ModuleContext& ctx() const { return *ctx_; }
  void attach(std::unique_ptr<ModuleContext> ctx) { ctx_ = std::move(ctx); }

 private:
  std::unique_ptr<ModuleContext> ctx_;
};

}  // namespace lida
