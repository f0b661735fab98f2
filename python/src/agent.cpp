// lida._lida.Agent: one agent built from an agent file, stepped from Python. Its events are
// kept in memory (the data of `lida run --trace`); runs release the GIL and stop on Ctrl-C.

#include <algorithm>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include <lida/agent.hpp>
#include <lida/config.hpp>
#include <lida/error.hpp>
#include <lida/messages.hpp>

#include "binding.hpp"

namespace lida::python {
namespace {

// Keeps the agent's events: every kind, or only the kinds asked for.
class MemorySink final : public EventSink {
 public:
  explicit MemorySink(std::optional<std::set<std::string>> kinds) : kinds_(std::move(kinds)) {}
  void on_event(const Event& e) override {
    if (wants(e.kind)) events.push_back(e);
  }
  bool wants(const std::string& kind) const override { return !kinds_ || kinds_->count(kind) > 0; }
  std::vector<Event> events;

 private:
  std::optional<std::set<std::string>> kinds_;
};

// Notes whether an event of one kind was emitted (run_until).
class KindWatch final : public EventSink {
 public:
  explicit KindWatch(std::string kind) : kind_(std::move(kind)) {}
  void on_event(const Event& e) override {
    if (e.kind == kind_) hit = true;
  }
  bool wants(const std::string& kind) const override { return kind == kind_; }
  bool hit = false;

 private:
  std::string kind_;
};

std::vector<Override> overrides_of(const std::vector<std::string>& sets, std::optional<std::uint64_t> seed) {
  std::vector<Override> out;
  if (seed) out.push_back(Override{"seed", std::to_string(*seed), "--seed " + std::to_string(*seed)});
  for (std::size_t i = 0; i < sets.size(); ++i) out.push_back(parse_override(sets[i], static_cast<int>(i)));
  return out;
}

py::dict event_dict(const Event& e) {
  py::dict d;
  d["tick"] = e.tick;
  d["cycle"] = e.cycle;
  d["module"] = e.module;
  d["event"] = e.kind;
  d["data"] = e.data.is_null() ? py::dict() : to_python(e.data);
  return d;
}

py::dict channel_values(const std::vector<Channel>& channels, const std::vector<double>& values) {
  py::dict out;
  for (std::size_t i = 0; i < channels.size() && i < values.size(); ++i) out[py::str(channels[i].name)] = values[i];
  return out;
}

class PyAgent {
 public:
  PyAgent(const std::string& path, const std::vector<std::string>& sets, std::optional<std::uint64_t> seed,
          std::optional<std::vector<std::string>> record)
      : registry_(make_registry()) {
    // Overrides first, so that a malformed one is reported before the file is read.
    const std::vector<Override> overrides = overrides_of(sets, seed);
    config_ = load_agent_config(path, overrides, registry_);
    agent_ = std::make_unique<Agent>(config_, registry_);
    std::optional<std::set<std::string>> kinds;
    if (record) kinds = std::set<std::string>(record->begin(), record->end());
    if (!record || !record->empty()) {
      sink_ = std::make_unique<MemorySink>(std::move(kinds));
      agent_->add_sink(sink_.get());
    }
  }
  ~PyAgent() {
    if (sink_) agent_->remove_sink(sink_.get());
  }

  std::int64_t run(std::optional<std::int64_t> ticks) {
    const std::int64_t n = ticks.value_or(config_.ticks.count);
    if (n < 0) throw py::value_error("ticks must be 0 or more, not " + std::to_string(n));
    return steps([&](Interruptible& in) { return agent_->run_until([&] { return in.poll(); }, n); });
  }

  std::int64_t run_cycle(std::int64_t max_ticks) {
    return steps([&](Interruptible& in) {
      const std::int64_t cycle = agent_->current_cycle();
      return agent_->run_until([&] { return agent_->current_cycle() != cycle || in.poll(); }, max_ticks);
    });
  }

  void tick() {
    steps([&](Interruptible&) {
      agent_->tick();
      return std::int64_t{1};
    });
  }

  bool run_until(const std::string& kind, std::int64_t max_ticks) {
    KindWatch watch(kind);
    agent_->add_sink(&watch);
    try {
      steps([&](Interruptible& in) { return agent_->run_until([&] { return watch.hit || in.poll(); }, max_ticks); });
    } catch (...) {
      agent_->remove_sink(&watch);
      throw;
    }
    agent_->remove_sink(&watch);
    return watch.hit;
  }

  void reset_trial(const std::map<std::string, double>& values, std::uint64_t seed) {
    TrialSettings trial;
    trial.seed = seed;
    trial.values.assign(values.begin(), values.end());
    steps([&](Interruptible&) {
      agent_->reset_trial(trial);
      return std::int64_t{0};
    });
  }

  void stop() {
    steps([&](Interruptible&) {
      agent_->stop();
      return std::int64_t{0};
    }, false);
  }

  std::int64_t tick_count() const { return agent_->current_tick(); }
  std::int64_t cycle() const { return agent_->current_cycle(); }
  std::string name() const { return config_.name; }
  std::string summary() const { return agent_->summary(); }

  py::list modules() const {
    py::list out;
    for (const Module* m : agent_->modules()) out.append(py::make_tuple(m->name(), m->type()));
    return out;
  }

  std::string module_summary(const std::string& name) const {
    if (agent_->module(name) == nullptr) {
      std::vector<std::string> names;
      for (const Module* m : agent_->modules()) names.push_back(m->name());
      const std::string hint = did_you_mean(name, names);
      throw py::key_error("no module '" + name + "' in agent '" + config_.name + "'" + (hint.empty() ? "" : " (" + hint + ")"));
    }
    return agent_->module_summary(name);
  }

  py::list events(const std::optional<std::vector<std::string>>& kinds, bool clear) {
    if (!sink_) throw py::value_error("this agent records no events (it was made with record=[])");
    py::list out;
    const std::set<std::string> wanted = kinds ? std::set<std::string>(kinds->begin(), kinds->end()) : std::set<std::string>{};
    for (const Event& e : sink_->events)
      if (!kinds || wanted.count(e.kind) > 0) out.append(event_dict(e));
    if (clear) sink_->events.clear();
    return out;
  }

  World& world() const {
    if (agent_->world() == nullptr) throw py::value_error("agent '" + config_.name + "' has no world");
    return *agent_->world();
  }
  bool has_world() const { return agent_->world() != nullptr; }

 private:
  // One step of Python's at a time on this agent: a second thread calling in while it runs
  // (the GIL is released) is refused rather than raced.
  template <class F>
  std::int64_t steps(F&& f, bool start = true) {
    std::unique_lock<std::mutex> lock(busy_, std::try_to_lock);
    if (!lock.owns_lock()) throw py::value_error("the agent is already running in another thread");
    std::int64_t result = 0;
    Interruptible in;
    in.run([&] {
      if (start) agent_->start();
      result = f(in);
    });
    return result;
  }

  Registry registry_;
  AgentConfig config_;
  std::unique_ptr<Agent> agent_;
  std::unique_ptr<MemorySink> sink_;
  std::mutex busy_;
};

}  // namespace

void bind_agent(py::module_& m) {
  constexpr std::int64_t kForever = std::numeric_limits<std::int64_t>::max();
  py::class_<PyAgent>(m, "Agent", "The compiled agent; use lida.Agent.")
      .def(py::init<const std::string&, const std::vector<std::string>&, std::optional<std::uint64_t>,
                    std::optional<std::vector<std::string>>>(),
           py::arg("path"), py::arg("sets"), py::arg("seed"), py::arg("record"))
      .def("run", &PyAgent::run, py::arg("ticks"))
      .def("run_cycle", &PyAgent::run_cycle, py::arg("max_ticks") = kForever)
      .def("tick", &PyAgent::tick)
      .def("stop", &PyAgent::stop)
      .def("run_until", &PyAgent::run_until, py::arg("kind"), py::arg("max_ticks") = kForever)
      .def("reset_trial", &PyAgent::reset_trial, py::arg("values"), py::arg("seed"))
      .def_property_readonly("tick_count", &PyAgent::tick_count)
      .def_property_readonly("cycle", &PyAgent::cycle)
      .def_property_readonly("name", &PyAgent::name)
      .def_property_readonly("has_world", &PyAgent::has_world)
      .def("summary", &PyAgent::summary)
      .def("modules", &PyAgent::modules)
      .def("module_summary", &PyAgent::module_summary, py::arg("name"))
      .def("events", &PyAgent::events, py::arg("kinds"), py::arg("clear"))
      .def("world_summary", [](const PyAgent& a) { return a.world().summary(); })
      .def("sensors",
           [](const PyAgent& a) {
             std::vector<double> v(a.world().sensors().size());
             a.world().sense(v);
             return channel_values(a.world().sensors(), v);
           })
      .def("ground_truth",
           [](const PyAgent& a) {
             std::vector<double> v(a.world().truths().size());
             a.world().truth(v);
             return channel_values(a.world().truths(), v);
           })
      .def("channels", [](const PyAgent& a, const std::string& which) {
        const World& w = a.world();
        const std::vector<Channel>& cs = which == "sensors" ? w.sensors() : which == "actuators" ? w.actuators() : w.truths();
        py::list out;
        for (const Channel& c : cs) out.append(py::make_tuple(c.name, c.unit, c.doc));
        return out;
      });
}

}  // namespace lida::python
