#pragma once

// Internal to the experiment library: the units of a run as the runner (runner.cpp) and the
// distribution over MPI ranks (mpi_runner.cpp) share them.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lida/agent.hpp"
#include "lida/events.hpp"
#include "lida/experiment/experiment_file.hpp"
#include "lida/experiment/progress.hpp"
#include "lida/experiment/trial_traces.hpp"
#include "lida/protocol.hpp"
#include "lida/random.hpp"

namespace lida::detail {

// Thrown out of begin_trial once the run must stop, so that a unit ends after its current
// trial even if its protocol does not look at interrupted().
struct UnitStopped {};

struct UnitSlot {
  std::size_t condition = 0;
  std::size_t unit = 0;
  std::map<std::string, std::vector<Json>> tables;
  std::exception_ptr error;
  std::string fault;  // a runtime failure that ended the unit under on_fault: continue
  std::size_t trials_begun = 0;
  std::size_t trials_done = 0;
  int rank = 0;  // the MPI rank that ran it
  bool stopped = false;  // the run's stop reached the unit: it may not have run to its end
  bool saved = false;    // read from DIR/.units (--resume): not run again
};

// Whether the unit ran to its end, so that its result is final and may be kept for --resume: not
// stopped and not failed (a failure under on_fault: continue is its final result).
inline bool unit_finished(const UnitSlot& s) { return !s.error && (!s.fault.empty() || !s.stopped); }

class UnitRunnerImpl final : public UnitRunner {
 public:
  UnitRunnerImpl(Agent& agent, Rng rng, std::uint64_t seed, std::size_t condition, const std::string& label,
                 UnitSlot& slot, std::function<bool()> stop, Progress& progress)
      : agent_(agent), rng_(rng), seed_(seed), condition_(condition), label_(label), slot_(slot), stop_(std::move(stop)),
        progress_(progress) {}
  ~UnitRunnerImpl() override {
    try {
      end_trace();
    } catch (const std::exception&) {
    }
  }
  UnitRunnerImpl(const UnitRunnerImpl&) = delete;
  UnitRunnerImpl& operator=(const UnitRunnerImpl&) = delete;

  // The unit's trials to trace (--trace-trials), into `dir`/t.file, with the world's scene if
  // `world`. The traces change nothing the unit does: each is a sink that only reads.
  void trace_trials(std::vector<const TracedTrial*> trials, std::string dir, std::string experiment, bool world) {
    traced_ = std::move(trials);
    trace_dir_ = std::move(dir);
    experiment_ = std::move(experiment);
    trace_world_ = world;
  }
  // Ends the open trace once the trial's `stop` came (or the unit ended: call after agent.stop()).
  void end_trace() {
    if (!trace_) return;
    agent_.remove_sink(trace_.get());
    agent_.set_trace_world(false);
    std::unique_ptr<TrialTrace> t = std::move(trace_);
    t->close();
  }

  Agent& agent() override { return agent_; }
  Rng& rng() override { return rng_; }
  std::uint64_t experiment_seed() const override { return seed_; }
  std::size_t condition() const override { return condition_; }
  const std::string& condition_label() const override { return label_; }
  void begin_trial(const TrialSettings& settings, bool clear_ltm) override {
    if (stop_()) {
      slot_.stopped = true;
      throw UnitStopped{};
    }
    // A chosen trial's trace is added before the events of its start, and the previous one
    // (which takes the previous trial's `stop`) is closed once the reset is through.
    const TracedTrial* chosen = nullptr;
    for (const TracedTrial* t : traced_)
      if (t->index == slot_.trials_begun) chosen = t;
    std::unique_ptr<TrialTrace> previous = std::move(trace_);
    if (chosen != nullptr) {
      trace_ = std::make_unique<TrialTrace>(trace_dir_ + "/" + chosen->file, agent_.trace_event(),
                                            trial_event(experiment_, *chosen), agent_.started());
      agent_.add_sink(trace_.get());
    }
    if (clear_ltm) clear_long_term_memory(agent_);
    ++slot_.trials_begun;
    agent_.set_trace_world(chosen != nullptr && trace_world_);
    agent_.reset_trial(settings);
    if (previous) {
      agent_.remove_sink(previous.get());
      previous->close();
    }
  }
  void record(const std::string& table, Json row) override { slot_.tables[table].push_back(std::move(row)); }
  bool interrupted() const override {
    if (!stop_()) return false;
    slot_.stopped = true;
    return true;
  }
  void trial_done() override {
    ++slot_.trials_done;
    progress_.add();
  }

 private:
  Agent& agent_;
  Rng rng_;
  std::uint64_t seed_;
  std::size_t condition_;
  const std::string& label_;
  UnitSlot& slot_;
  std::function<bool()> stop_;
  Progress& progress_;
  std::vector<const TracedTrial*> traced_;
  std::string trace_dir_, experiment_;
  bool trace_world_ = false;
  std::unique_ptr<TrialTrace> trace_;
};

// Everything a run needs before its first unit starts; every rank of a distributed run builds
// it the same way from the same files.
struct Prepared {
  ExperimentSpec spec;
  std::unique_ptr<Protocol> protocol;
  std::vector<ConditionConfig> conditions;
  std::vector<UnitSlot> slots;  // the units, numbered globally in condition order
  std::size_t trials_total = 0;
  std::string effective_config;  // the text of effective_config.yaml
  std::vector<TracedTrial> traced;  // --trace-trials
};

// What the units of one run share, whichever process runs them.
struct UnitPool {
  std::vector<UnitSlot>& slots;
  unsigned threads;
  std::function<void(std::size_t)> run_slot;
  std::function<bool()> stop;
  std::atomic<bool>& failed;
  // Rank 0: another rank was interrupted. Other ranks: rank 0 said stop.
  std::atomic<bool>& stop_elsewhere;
  // Rank 0: the signal that interrupted the first other rank that reported one (0: none).
  int& stop_signal_elsewhere;
  Progress& progress;
  // Rank 0: called with a unit's index once its result is in (another rank's too).
  std::function<void(std::size_t)> keep;
  // Rank 0: how long a rank may stay silent before it is taken for lost (--rank-timeout).
  std::chrono::seconds rank_timeout;
};

}  // namespace lida::detail
