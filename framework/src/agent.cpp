#include "lida/agent.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

#include "lida/cognition.hpp"
#include "lida/plugin.hpp"

namespace lida {

namespace {
// A problem of one entry of the agent file, at the entry.
Diagnostic located(const SourceMark& m, const std::string& message) {
  return Diagnostic{m.file, m.line, m.column, m.path, message};
}

double wall_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

std::size_t WorldTape::advances() const {
  return static_cast<std::size_t>(
      std::count_if(entries.begin(), entries.end(), [](const Entry& e) { return e.op == Op::kAdvance; }));
}

void WorldTape::replay(World& world) const {
  for (const Entry& e : entries) {
    switch (e.op) {
      case Op::kReset:
        world.reset(resets.at(e.index));
        break;
      case Op::kCommand:
        world.command(e.index, e.value);
        break;
      case Op::kAdvance:
        world.advance();
        break;
    }
  }
}

void Agent::Body::command(std::size_t index, double value) {
  if (tape != nullptr) tape->entries.push_back({WorldTape::Op::kCommand, static_cast<std::uint32_t>(index), value});
  world->command(index, value);
}

Agent::Agent(const AgentConfig& config, Registry& registry, spdlog::sink_ptr log_sink)
    : config_(config), rng_(config.seed), tasks_(Rng(config.seed).derive("tasks").next_u64()) {
  // Modules reach the registry while they are configured, and only then.
  struct Building {
    const Registry*& slot;
    ~Building() { slot = nullptr; }
  } building{building_registry_};
  building_registry_ = &registry;
  logs_ = std::make_unique<LogHub>(&clock_, std::move(log_sink));
  logs_->set_levels(config_.logging.levels);
  log_ = logs_->get("lida.agent");
  real_time_factor_ = config_.ticks.real_time_factor;
  Diagnostics diag;

  auto keep = [&](const RegisteredType* rt) {
    if (rt != nullptr && rt->library) libraries_.push_back(rt->library);
  };

  if (config_.world.present) {
    keep(config_.world.registered);
    try {
      world_ = config_.world.registered->make_world();
      body_.world = world_.get();
      world_->configure(config_.world.params, diag);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      diag.add(located(config_.world.mark, "building world type '" + config_.world.type + "' failed: " + e.what()));
      diag.throw_if_any();
    }
  }

  bool made_every_module = true;
  for (const auto& spec : config_.modules) {
    keep(spec.registered);
    std::unique_ptr<Module> m;
    try {
      m = spec.registered->make_module();
    } catch (const std::exception& e) {
      diag.add(located(spec.mark, "building module '" + spec.name + "' (type " + spec.type + ") failed: " + e.what()));
      made_every_module = false;
      continue;
    }
    m->attach(std::make_unique<ModuleContext>(*this, spec.name, spec.type));
    by_name_[spec.name] = m.get();
    module_order_.push_back(m.get());
    modules_.push_back(std::move(m));
  }
  if (!made_every_module) diag.throw_if_any();
  for (std::size_t i = 0; i < config_.modules.size(); ++i) {
    std::map<std::string, std::vector<Module*>> conns;
    for (const auto& b : config_.modules[i].connections)
      for (const auto& t : b.targets) conns[b.name].push_back(by_name_.at(t));
    modules_[i]->ctx().set_connections(std::move(conns));
  }
  for (std::size_t i = 0; i < modules_.size(); ++i) {
    const ModuleSpec& spec = config_.modules[i];
    try {
      modules_[i]->configure(spec.params, diag);
    } catch (const ConfigError& e) {
      diag.add(located(spec.mark, e.what()));
    } catch (const std::exception& e) {
      diag.add(located(spec.mark, "configuring module '" + spec.name + "' (type " + spec.type + ") failed: " + e.what()));
    }
  }
  for (const auto& spec : config_.tasks) {
    keep(spec.registered);
    task_factories_.push_back(spec.registered->make_task);
  }
  if (world_) world_->reset(TrialSettings{config_.seed, {}});
  create_tasks(diag);
  diag.throw_if_any();

  if (config_.logging.trace_tasks) {
    tasks_.on_task_run([this](const Task& t) {
      emit("agent", "task_run", [&](Json& d) {
        d["task"] = t.name();
        d["id"] = t.id();
        d["run"] = t.runs() + 1;
      });
    });
  }
}

Agent::~Agent() {
  // Sinks are not owned and may already be gone: nothing is emitted while tearing down.
  sinks_.clear();
  if (started_) {
    try {
      stop();
    } catch (...) {
    }
  }
  tasks_.clear();
}

void Agent::create_tasks(Diagnostics& diag) {
  for (std::size_t i = 0; i < config_.tasks.size(); ++i) {
    const TaskSpec& spec = config_.tasks[i];
    Module* m = by_name_.at(spec.module);
    std::unique_ptr<Task> t;
    try {
      t = task_factories_[i](TaskArgs{*m, spec.params, diag});
    } catch (const ConfigError& e) {
      diag.add(located(spec.mark, e.what()));
      continue;
    } catch (const std::exception& e) {
      diag.add(located(spec.mark, "building task '" + spec.name + "' (type " + spec.type + ") on module '" + spec.module +
                                      "' failed: " + e.what()));
      continue;
    }
    if (!t) continue;
    t->set_ticks_per_run(spec.ticks_per_run);
    t->set_jitter(spec.jitter);
    t->set_name(spec.name);
    t->set_phase(spec.phase);
    tasks_.add(std::move(t), spec.delay);
  }
}

void Agent::start() {
  if (started_) return;
  started_ = true;
  for (Module* m : module_order_) m->start();
  emit("agent", "start", [&](Json& d) {
    d["agent"] = config_.name;
    d["seed"] = config_.seed;
    d["modules"] = config_.modules.size();
    d["tasks"] = tasks_.live_tasks();
  });
  scene_names_.clear();
  if (!world_ || !trace_world_ || sinks_.empty()) return;
  const std::vector<SceneBody> bodies = world_->scene();
  for (const SceneBody& b : bodies) scene_names_.push_back(b.name);
  if (bodies.empty()) return;
  emit("world", "world_geometry", [&](Json& d) {
    d["units"] = "m";
    d["up"] = "z";
    Json& list = d["bodies"] = Json::array();
    for (const SceneBody& b : bodies) {
      Json body;
      body["name"] = b.name;
      body["kind"] = b.kind;
      body["color"] = b.color;
      Json& boxes = body["boxes"] = Json::array();
      for (const SceneBox& box : b.boxes) {
        Json j;
        j["size"] = box.size;
        j["p"] = box.p;
        j["q"] = box.q;
        boxes.push_back(std::move(j));
      }
      list.push_back(std::move(body));
    }
  });
  emit_world_pose();
}

void Agent::stop() {
  if (!started_) return;
  started_ = false;
  for (Module* m : module_order_) m->stop();
  emit("agent", "stop", [&](Json& d) { d["ticks"] = clock_.tick; });
}

void Agent::reset_trial(const TrialSettings& trial) {
  const bool was_started = started_;
  if (started_) stop();
  tasks_.clear();
  clock_ = Clock{};
  if (world_) {
    if (body_.tape != nullptr) {
      body_.tape->entries.push_back({WorldTape::Op::kReset, static_cast<std::uint32_t>(body_.tape->resets.size()), 0.0});
      body_.tape->resets.push_back(trial);
    }
    world_->reset(trial);
  }
  for (Module* m : module_order_) m->reset();
  Diagnostics diag;
  create_tasks(diag);
  diag.throw_if_any();
  if (was_started) start();
}

void Agent::tick() {
  if (!started_) start();
  clock_.tick = tasks_.current_tick() + 1;
  for (Module* m : module_order_) m->decay(1);
  tasks_.tick();
  if (world_) {
    if (body_.tape != nullptr) body_.tape->entries.push_back({WorldTape::Op::kAdvance, 0, 0.0});
    world_->advance();
    if (!sinks_.empty()) emit_world_state();
  }
  for (auto& obs : observers_) obs(*this);
  if (real_time_factor_ > 0.0) pace();
}

// Ground truth for the experimenter's sinks, never for modules: the world's truth channels and,
// with the scene on, every body's pose.
void Agent::emit_world_state() {
  const std::vector<Channel>& channels = world_->truths();
  if (!channels.empty()) {
    emit("world", "truth", [&](Json& d) {
      truth_scratch_.resize(channels.size());
      world_->truth(truth_scratch_);
      for (std::size_t i = 0; i < channels.size(); ++i) d[channels[i].name] = truth_scratch_[i];
    });
  }
  emit_world_pose();
}

void Agent::emit_world_pose() {
  if (scene_names_.empty()) return;
  emit("world", "world_pose", [&](Json& d) {
    world_->scene_poses(pose_scratch_);
    Json& bodies = d["bodies"] = Json::object();
    for (std::size_t i = 0; i < scene_names_.size() && i < pose_scratch_.size(); ++i) {
      const ScenePose& p = pose_scratch_[i];
      bodies[scene_names_[i]] = Json::array({p.p[0], p.p[1], p.p[2], p.q[0], p.q[1], p.q[2], p.q[3]});
    }
  });
}

void Agent::set_real_time_factor(double factor) {
  real_time_factor_ = factor;
  pace_origin_tick_ = clock_.tick;
  pace_origin_s_ = wall_seconds();
}

void Agent::pace() {
  if (pace_origin_s_ == 0.0) {
    pace_origin_tick_ = clock_.tick - 1;
    pace_origin_s_ = wall_seconds();
  }
  const double target = pace_origin_s_ + static_cast<double>(clock_.tick - pace_origin_tick_) *
                                             config_.ticks.duration_s / real_time_factor_;
  const double now = wall_seconds();
  if (target > now) std::this_thread::sleep_for(std::chrono::duration<double>(target - now));
}

std::int64_t Agent::run_ticks(std::int64_t n) {
  for (std::int64_t i = 0; i < n; ++i) tick();
  return n;
}

std::int64_t Agent::run_until(const std::function<bool()>& done, std::int64_t max_ticks) {
  std::int64_t i = 0;
  while (i < max_ticks) {
    tick();
    ++i;
    if (done()) break;
  }
  return i;
}

bool Agent::run_until_event(const std::string& kind, std::int64_t max_ticks) {
  waiting_for_ = kind;
  event_hit_ = false;
  std::int64_t i = 0;
  while (i < max_ticks && !event_hit_) {
    tick();
    ++i;
  }
  waiting_for_.clear();
  return event_hit_;
}

Module* Agent::module(const std::string& name) const {
  auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second;
}

void Agent::add_sink(EventSink* sink) {
  sinks_.push_back(sink);
  if (!sink->wants("trace")) return;
  Event e{0, 0, "agent", "trace", Json::object()};
  e.data["format"] = "lida-trace";
  e.data["version"] = kTraceFormatVersion;
  e.data["agent"] = config_.name;
  e.data["seed"] = config_.seed;
  sink->on_event(e);
}

void Agent::remove_sink(EventSink* sink) { std::erase(sinks_, sink); }

void Agent::emit(const std::string& module, const std::string& kind, const std::function<void(Json&)>& fill) {
  const bool cycle = kind == config_.ticks.cycle_event;
  if (cycle) ++clock_.cycle;
  if (!waiting_for_.empty() && kind == waiting_for_) event_hit_ = true;
  if (sinks_.empty()) return;
  dispatch(module, kind, fill);
  if (!cycle) return;
  dispatch("agent", "summaries", [this](Json& d) {
    Json& summaries = d["modules"] = Json::object();
    for (const Module* m : module_order_) summaries[m->name()] = m->summary();
    if (world_) summaries["world"] = world_->summary();
  });
}

void Agent::dispatch(const std::string& module, const std::string& kind, const std::function<void(Json&)>& fill) {
  bool wanted = false;
  for (const EventSink* s : sinks_) wanted = wanted || s->wants(kind);
  if (!wanted) return;
  Event e{clock_.tick, clock_.cycle, module, kind, Json::object()};
  if (fill) fill(e.data);
  for (EventSink* s : sinks_) {
    if (s->wants(kind)) s->on_event(e);
  }
}

std::string Agent::summary() const {
  std::ostringstream os;
  os << "agent '" << config_.name << "' tick " << clock_.tick << " cycle " << clock_.cycle << ", "
     << tasks_.live_tasks() << " tasks\n";
  for (const Module* m : module_order_) os << "  " << m->name() << " (" << m->type() << ")\n";
  if (world_) os << "  world: " << world_->summary() << "\n";
  return os.str();
}

std::string Agent::module_summary(const std::string& name) const {
  if (name == "world" && world_) return world_->summary();
  const Module* m = module(name);
  return m ? m->summary() : std::string();
}

std::size_t clear_long_term_memory(Agent& agent) {
  std::size_t n = 0;
  for (Module* m : agent.modules()) {
    if (auto* ltm = dynamic_cast<LongTermMemory*>(m)) {
      ltm->clear();
      ++n;
    }
  }
  return n;
}

}  // namespace lida
