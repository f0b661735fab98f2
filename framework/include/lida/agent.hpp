#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lida/config.hpp"
#include "lida/events.hpp"
#include "lida/logging.hpp"
#include "lida/module.hpp"
#include "lida/registry.hpp"
#include "lida/task_manager.hpp"
#include "lida/world.hpp"

namespace lida {

// What an agent did to its world, in order: trial resets, actuator commands and advances
// (Agent::record_world). Replayed on another world of the same configuration, the tape drives
// it through the same motor plant inputs without any cognition (`lida bench paper`). The
// experimenter's signals (a tone, feedback) are not on it: they reach sensors, not physics.
struct WorldTape {
  enum class Op : std::uint8_t { kReset, kCommand, kAdvance };
  struct Entry {
    Op op;
    std::uint32_t index;  // kReset: into resets; kCommand: the actuator
    double value;         // kCommand: the value
    bool operator==(const Entry& o) const { return op == o.op && index == o.index && value == o.value; }
  };
  std::vector<TrialSettings> resets;
  std::vector<Entry> entries;

  std::size_t advances() const;
  void clear() { resets.clear(), entries.clear(); }
  // Repeats every call on `world` (already configured).
  void replay(World& world) const;
};

// One LIDA-style agent: its modules, its tasks, its world and its clock. Nothing is
// process-wide: several agents can live and run in one process independently.
//
// A tick: the clock advances; every module decays by one tick; the tasks due on the tick run
// in (phase, creation) order; the world advances one tick under the motor commands; the
// tick observers (an experimenter, a recorder) run.
class Agent {
 public:
  // Builds every module, connection and task of the configuration. Throws ConfigError with
  // all the problems found; nothing runs before the constructor returns.
  Agent(const AgentConfig& config, Registry& registry, spdlog::sink_ptr log_sink = nullptr);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // Starts the modules (once; run_* call it when needed).
  void start();
  void stop();
  // Returns the short-term state to the start of a trial: world reset, modules reset, the
  // configured tasks recreated, tick and cycle back to 0. Long-term memory survives.
  void reset_trial(const TrialSettings& trial);

  void tick();
  std::int64_t run_ticks(std::int64_t n);
  // Runs until `done()` holds after a tick, or max_ticks pass. Returns ticks run.
  std::int64_t run_until(const std::function<bool()>& done, std::int64_t max_ticks);
  // Runs until an event of `kind` is emitted (true) or max_ticks pass (false).
  bool run_until_event(const std::string& kind, std::int64_t max_ticks);
  // Paces ticks to wall time: factor × real time per tick of ticks.duration_s (0 = off).
  void set_real_time_factor(double factor);

  std::int64_t current_tick() const { return clock_.tick; }
  std::int64_t current_cycle() const { return clock_.cycle; }
  const Clock& clock() const { return clock_; }
  const AgentConfig& config() const { return config_; }
  TaskManager& tasks() { return tasks_; }
  World* world() const { return world_.get(); }
  // The world as the modules reach it: the body's senses and motor plant (ModuleContext).
  Environment* environment() { return world_ ? &body_ : nullptr; }
  // Appends every later reset, actuator command and advance of the world to `tape`
  // (nullptr: stop recording). The tape must outlive the recording.
  void record_world(WorldTape* tape) { body_.tape = tape; }
  Module* module(const std::string& name) const;
  const std::vector<Module*>& modules() const { return module_order_; }
  LogHub& logs() { return *logs_; }
  Logger& log() { return log_; }
  Rng& rng() { return rng_; }

  // Adds a sink. One that wants kind "trace" gets the trace's first line at once, the `trace`
  // event (tick 0, cycle 0: {"format":"lida-trace","version":kTraceFormatVersion,"agent","seed"}).
  void add_sink(EventSink* sink);
  void remove_sink(EventSink* sink);
  bool listening() const { return !sinks_.empty(); }
  // Sends an event to the sinks that want its kind; `fill` builds its data only when one does.
  // After the event that starts a cognitive cycle (ticks.cycle_event) comes `summaries`, every
  // module's summary() and the world's.
  void emit(const std::string& module, const std::string& kind, const std::function<void(Json&)>& fill);
  // With the world's 3-D scene on (`--trace-world`), start() emits `world_geometry` and a
  // `world_pose`, and every tick a `world_pose` after `truth`, for the sinks that want them.
  void set_trace_world(bool on) { trace_world_ = on; }
  bool trace_world() const { return trace_world_; }
  void add_tick_observer(std::function<void(Agent&)> f) { observers_.push_back(std::move(f)); }

  // A printable summary of the agent, or of one module; "" when there is no such module.
  std::string summary() const;
  std::string module_summary(const std::string& name) const;

  // The registry while the constructor builds the agent, else nullptr (ModuleContext::registry).
  const Registry* building_registry() const { return building_registry_; }

 private:
  void create_tasks(Diagnostics& diag);
  void pace();
  void dispatch(const std::string& module, const std::string& kind, const std::function<void(Json&)>& fill);
  void emit_world_state();
  void emit_world_pose();

  AgentConfig config_;
  Clock clock_;
  std::unique_ptr<LogHub> logs_;
  Logger log_;
  Rng rng_;
  std::vector<std::shared_ptr<PluginLibrary>> libraries_;  // outlive the objects below
  std::vector<TaskFactory> task_factories_;  // copies: the agent may outlive the registry
  const Registry* building_registry_ = nullptr;
  std::unique_ptr<World> world_;
  // Forwards to world_, writing the commands on the tape while one is recording.
  struct Body final : Environment {
    World* world = nullptr;
    WorldTape* tape = nullptr;
    const std::vector<Channel>& sensors() const override { return world->sensors(); }
    const std::vector<Channel>& actuators() const override { return world->actuators(); }
    void sense(std::vector<double>& out) const override { world->sense(out); }
    void command(std::size_t index, double value) override;
  } body_;
  std::vector<std::unique_ptr<Module>> modules_;
  std::vector<Module*> module_order_;
  std::map<std::string, Module*> by_name_;
  TaskManager tasks_;
  std::vector<EventSink*> sinks_;
  std::vector<std::function<void(Agent&)>> observers_;
  std::string waiting_for_;
  bool event_hit_ = false;
  bool started_ = false;
  bool trace_world_ = false;
  std::vector<double> truth_scratch_;
  std::vector<ScenePose> pose_scratch_;
  std::vector<std::string> scene_names_;  // the world's scene() bodies, as of the last start()
  double real_time_factor_ = 0.0;
  std::int64_t pace_origin_tick_ = 0;
  double pace_origin_s_ = 0.0;
};

// Clears every module of `agent` that implements LongTermMemory (cognition.hpp); returns how many.
// An experiment's trial that starts from a naive agent calls it.
std::size_t clear_long_term_memory(Agent& agent);

}  // namespace lida
