#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lida/events.hpp"
#include "lida/params.hpp"
#include "lida/random.hpp"
#include "lida/world.hpp"

namespace lida {

class Agent;

// What a protocol may do while it runs one unit of work (a block, a sequence): set up and
// run trials on its own agent, and record rows. Provided by the experiment runner.
class UnitRunner {
 public:
  virtual ~UnitRunner() = default;
  // The unit's agent (one per unit; units may run on different threads).
  virtual Agent& agent() = 0;
  // This unit's random stream, derived from the experiment seed and the unit index.
  virtual Rng& rng() = 0;
  // The experiment's seed (`seed`, or --seed), the same for every unit and condition: for a
  // schedule that several conditions share (derive a stream from it; never draw from it raw).
  virtual std::uint64_t experiment_seed() const = 0;
  // The index of the condition (agent variant) this unit runs with, and its label.
  virtual std::size_t condition() const = 0;
  virtual const std::string& condition_label() const = 0;
  // Starts a trial: the world is reset with `settings`, the agent's short-term state too;
  // long-term memory is kept unless clear_long_term_memory is set.
  virtual void begin_trial(const TrialSettings& settings, bool clear_long_term_memory) = 0;
  // Appends a row to table `table` (e.g. "trials"); rows of all units are merged in unit
  // order, so the output does not depend on scheduling.
  virtual void record(const std::string& table, Json row) = 0;
  // True once the user asked to stop (Ctrl-C): finish the current trial and return.
  virtual bool interrupted() const = 0;
  // Reports one trial done, for the progress bar.
  virtual void trial_done() = 0;
};

// The tables every unit recorded, merged in unit order, handed to the protocol at the end.
struct ExperimentData {
  std::map<std::string, std::vector<Json>> tables;
  std::vector<std::string> condition_labels;
  bool interrupted = false;
  // Why the run ended early when that was not a stop request (Ctrl-C), e.g. "rank 1 sent
  // nothing for 300 s (stopped, hung or lost)"; "" otherwise. A summary states it as
  // `interrupted_reason`.
  std::string interrupted_reason;
  std::uint64_t seed = 0;  // the experiment's seed, for an analysis that draws random numbers
};

// Writes result files atomically (a temporary file renamed into place).
class OutputDir {
 public:
  virtual ~OutputDir() = default;
  virtual std::string path(const std::string& name) const = 0;
  virtual void write_text(const std::string& name, const std::string& text) = 0;
  // A CSV file: header, then one line per row; values from the rows by column name.
  virtual void write_csv(const std::string& name, const std::vector<std::string>& columns,
                         const std::vector<Json>& rows) = 0;
  virtual void write_json(const std::string& name, const Json& value) = 0;
};

// A protocol of an experiment (registered like modules and worlds, kind "protocol"): how many
// independent units it has, what each unit does, and how the recorded data become outputs.
class Protocol {
 public:
  virtual ~Protocol() = default;
  virtual void configure(const Params& params, Diagnostics& diag) = 0;
  // Agent variants: labels and --set-style overrides applied to the agent file for each
  // (e.g. η = 0.6 / 1 / 1.4). One condition with no overrides when not overridden.
  virtual std::vector<std::pair<std::string, std::vector<std::string>>> conditions() const {
    return {{"default", {}}};
  }
  // Units of work for condition `c`; units are independent and may run in parallel.
  virtual std::size_t units(std::size_t condition) const = 0;
  virtual std::size_t trials_per_unit(std::size_t condition) const = 0;
  virtual void run_unit(std::size_t unit, UnitRunner& runner) = 0;
  // The trials of unit `unit` of condition `condition` before it runs, in the order run_unit
  // begins them: for each, the values of the `trials` table's columns that identify it (the row
  // run_unit records for it holds the same). `rng` is the unit's stream as run_unit gets it
  // (UnitRunner::rng), `experiment_seed` UnitRunner::experiment_seed(). For choosing trials to
  // trace (`lida experiment --trace-trials`); none by default: the trials cannot be chosen.
  virtual std::vector<Json> trial_keys(std::size_t condition, std::size_t unit, Rng rng,
                                       std::uint64_t experiment_seed) const {
    (void)condition, (void)unit, (void)rng, (void)experiment_seed;
    return {};
  }
  // Short names a choice of trials may use for trial_keys' columns: {short, column}.
  virtual std::vector<std::pair<std::string, std::string>> trial_key_aliases() const { return {}; }
  // Turns the recorded tables into result files (CSV, JSON, report); returns a summary.
  virtual Json write_outputs(const ExperimentData& data, OutputDir& out) = 0;
  // Python script (path relative to the source tree's tools/plots) that draws the plots
  // from the output directory; "" for none.
  virtual std::string plot_script() const { return {}; }
  // The name of every file write_outputs and the plot script may write into the output
  // directory, whatever the parameters (it is asked of an instance that was not configured).
  // `lida experiment --overwrite` removes these files (and the runner's own) and nothing else:
  // a file of an earlier run that is not named here is not lida's. None by default.
  virtual std::vector<std::string> output_files() const { return {}; }
};

}  // namespace lida
