#include "lida/sensory_motor/sensory_motor_system.hpp"

#include <sstream>

#include <lida/plugin.hpp>

namespace lida::sms {

ManifestBuilder SensoryMotorSystem::manifest_builder(const std::string& type, const std::string& doc) {
  ManifestBuilder b(type, TypeKind::Module, doc);
  b.param_yaml("templates", false,
               "motor plan templates: map of action name to {defaults, layers: [{name, start, states}]} "
               "(see docs/modules/sensory_motor.md)")
      .param_bool("replace", true,
                  "a behaviour selected while a plan runs replaces it; false drops the new behaviour until the plan ends")
      .connection("sensory_memory", SensoryMemory::kInterface, true, false,
                  "the latest sensory frame (dorsal stream) that plans are controlled by")
      .provides(ActionListener::kInterface)
      .provides(kInterface);
  return b;
}

Manifest SensoryMotorSystem::manifest() {
  return manifest_builder("lida.sensory_motor_system",
                          "Specifies motor plan templates (layered finite-state machines) for selected behaviours "
                          "and runs them online against sensory memory.")
      .build();
}

void SensoryMotorSystem::configure(const Params& p, Diagnostics& diag) {
  replace_ = p.get_bool("replace");
  sensory_ = ctx().connection<SensoryMemory>("sensory_memory");
  env_ = ctx().environment();
  if (env_ == nullptr) {
    diag.add(p.error("", "module '" + name() + "' needs a world: it sends motor commands to the environment's actuators"));
    return;
  }
  templates_ = parse_templates(p.get_yaml("templates"), "templates", p, env_->actuators(), env_->sensors(), diag);
  step_out_.resize(env_->actuators().size());
  held_.resize(env_->actuators().size());
  last_sent_.resize(env_->actuators().size());
}

void SensoryMotorSystem::start() {
  // Channels are bound here, not in configure(): sensory memory may be configured after us.
  std::vector<Diagnostic> problems;
  for (const auto& [action, t] : templates_)
    for (const auto& c : t.channels()) {
      if (channel_index_.count(c)) continue;
      try {
        channel_index_[c] = sensory_->channel_index(c);
      } catch (const ConfigError& e) {
        problems.push_back(Diagnostic{"", 0, 0, "modules." + name() + ".params.templates." + action,
                                      "reads sensor channel '" + c + "', which the connected sensory memory does not carry: " +
                                          e.what()});
      }
    }
  if (!problems.empty()) throw ConfigError(problems);
}

void SensoryMotorSystem::reset() {
  plan_.reset();
  action_.clear();
  scheme_.clear();
  origin_.clear();
  held_.clear();
  last_sent_.clear();
}

void SensoryMotorSystem::add_plan(const std::string& action, PlanFactory factory) {
  factories_[action] = std::move(factory);
}

void SensoryMotorSystem::add_template(MotorPlanTemplate t) {
  const std::string action = t.name;
  templates_[action] = std::move(t);
}

void SensoryMotorSystem::receive_action(const Behaviour& b) {
  auto missing = [&](const std::string& reason) {
    ctx().log().warn("no motor plan for action '{}' (scheme '{}'): {}", b.action, b.scheme, reason);
    ctx().emit("motor_plan_missing", [&](Json& d) {
      d["action"] = b.action;
      d["scheme"] = b.scheme;
      d["reason"] = reason;
    });
  };
  if (plan_ && !replace_) {
    ctx().log().debug("action '{}' ignored: plan '{}' is still running", b.action, action_);
    ctx().emit("motor_plan_ignored", [&](Json& d) {
      d["action"] = b.action;
      d["scheme"] = b.scheme;
      d["running"] = action_;
    });
    return;
  }
  std::unique_ptr<MotorPlan> plan;
  std::string origin;
  if (auto f = factories_.find(b.action); f != factories_.end()) {
    plan = f->second(b);
    origin = "(c++)";
    if (!plan) return missing("its C++ plan factory made no plan");
  } else if (auto t = templates_.find(b.action); t != templates_.end()) {
    try {
      for (const auto& c : t->second.channels())
        if (!channel_index_.count(c)) channel_index_[c] = sensory_->channel_index(c);
      auto layered = specify(t->second, b.arguments, channel_index_);
      layered->on_transition([this](const std::string& layer, const std::string& from, const std::string& to) {
        ctx().log().debug("plan '{}' layer '{}': {} -> {}", action_, layer, from, to);
        ctx().emit("motor_state", [&](Json& d) {
          d["action"] = action_;
          d["layer"] = layer;
          d["from"] = from;
          d["to"] = to;
        });
      });
      plan = std::move(layered);
    } catch (const SpecifyError& e) {
      return missing(e.what());
    } catch (const ConfigError& e) {
      return missing(e.what());
    }
    origin = t->first;
  } else {
    return missing("no motor plan template has that name");
  }
  const std::string replaced = plan_ ? action_ : std::string();
  plan_ = std::move(plan);
  action_ = b.action;
  scheme_ = b.scheme;
  origin_ = origin;
  plan_started_ = ctx().tick();
  plan_steps_ = 0;
  std::string args;
  for (const auto& [k, v] : b.arguments) args += (args.empty() ? "" : ", ") + k + "=" + fmt::format("{}", v);
  ctx().log().debug("motor plan '{}' specified from template {} for scheme '{}' ({}){}", action_, origin_, scheme_,
                    args.empty() ? "no arguments" : args, replaced.empty() ? "" : ", replacing '" + replaced + "'");
  ctx().emit("motor_plan", [&](Json& d) {
    d["action"] = action_;
    d["scheme"] = scheme_;
    d["template"] = origin_;
    Json a = Json::object();
    for (const auto& [k, v] : b.arguments) a[k] = v;
    d["arguments"] = a;
    if (!replaced.empty()) d["replaced"] = replaced;
  });
}

void SensoryMotorSystem::control_step() {
  if (env_ == nullptr) return;
  const SensoryFrame& frame = sensory_->latest();
  if (plan_) {
    step_out_.clear();
    plan_->step(frame, step_out_);
    ++plan_steps_;
    held_.overlay(step_out_);
  }
  for (std::size_t i = 0; i < held_.size(); ++i)
    if (held_.is_set(i)) env_->command(i, held_.value(i));
  if (!(held_ == last_sent_)) {
    last_sent_ = held_;
    // The argument is built only if it is logged: this runs on every tick the command changes.
    if (ctx().log().enabled(spdlog::level::debug)) ctx().log().debug("motor command {}", commands_text(held_));
    ctx().emit("motor_command", [&](Json& d) {
      for (std::size_t i = 0; i < held_.size(); ++i)
        if (held_.is_set(i)) d[env_->actuators()[i].name] = held_.value(i);
    });
  }
  efference_copy(frame, held_);
  if (plan_ && plan_->done()) end_plan("done");
}

void SensoryMotorSystem::end_plan(const char* why) {
  // Moved out first: a listener of the event may select the next behaviour right away.
  const std::unique_ptr<MotorPlan> finished = std::move(plan_);
  const std::string action = std::move(action_), scheme = std::move(scheme_);
  action_.clear();
  scheme_.clear();
  ctx().log().debug("motor plan '{}' {} after {} steps: {}", action, why, plan_steps_, finished->describe());
  ctx().emit("motor_plan_done", [&](Json& d) {
    d["action"] = action;
    d["scheme"] = scheme;
    d["steps"] = plan_steps_;
    Json states = Json::object();
    for (const auto& [layer, state] : finished->layer_states()) states[layer] = state;
    d["states"] = states;
  });
}

std::string SensoryMotorSystem::commands_text(const MotorCommands& c) const {
  std::string out;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.is_set(i)) out += (out.empty() ? "" : " ") + env_->actuators()[i].name + "=" + fmt::format("{}", c.value(i));
  return out.empty() ? std::string("(none)") : out;
}

std::string SensoryMotorSystem::summary() const {
  std::ostringstream os;
  if (plan_)
    os << "plan " << action_ << " (template " << origin_ << ", scheme '" << scheme_ << "', since tick " << plan_started_
       << "): " << plan_->describe();
  else
    os << "no plan running";
  os << "; last commands: " << (env_ ? commands_text(last_sent_) : std::string("(no world)"));
  return os.str();
}

namespace {
class ControlTask final : public Task {
 public:
  explicit ControlTask(SensoryMotorSystem& s) : Task(1, phase::kMotor), sms_(s) {}
  void run(std::int64_t) override { sms_.control_step(); }

 private:
  SensoryMotorSystem& sms_;
};
}  // namespace

Manifest control_task_manifest() {
  return ManifestBuilder("lida.sms_control", TypeKind::Task,
                         "Steps a sensory-motor system's motor plan against sensory memory and sends its commands "
                         "(typically ticks_per_run 1, phase 70).")
      .module_interface(SensoryMotorSystem::kInterface)
      .build();
}

std::unique_ptr<Task> make_control_task(const TaskArgs& a) {
  auto* sms = dynamic_cast<SensoryMotorSystem*>(&a.module);
  if (sms == nullptr)
    throw ConfigError("task lida.sms_control: module '" + a.module.name() + "' is not a lida::sms::SensoryMotorSystem");
  return std::make_unique<ControlTask>(*sms);
}

}  // namespace lida::sms

LIDA_PLUGIN(sensory_motor, registry) {
  registry.add_module(lida::sms::SensoryMotorSystem::manifest(),
                      [] { return std::make_unique<lida::sms::SensoryMotorSystem>(); });
  registry.add_task(lida::sms::control_task_manifest(), lida::sms::make_control_task);
}
