#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/common.h>

#include <lida/registry.hpp>

namespace lida::cli {

struct PaperBenchRequest {
  std::string experiment;             // "": config/experiments/paper.yaml
  std::size_t trials = 300;           // split over the conditions as the experiment splits them
  int repeats = 3;                    // timed passes; the medians are printed
  std::vector<std::string> sets;      // --set, as for `lida experiment`
  std::optional<std::uint64_t> seed;  // --seed
  spdlog::sink_ptr log_sink;          // the agents' logs (nullptr: stderr)
};

struct PaperBenchResult {
  std::string experiment;
  std::size_t trials = 0;
  std::size_t ticks = 0;
  std::vector<double> agent_s;    // per timed pass: the trials through the full agent
  std::vector<double> physics_s;  // per timed pass: the same trials as bare physics
  // The replay reached the agent's final world states exactly, and every agent pass sent the
  // same commands: the two timings are of the same trials.
  bool identical = false;
};

// Runs the trials untimed once (recording every unit's world tape), then `repeats` times:
// the tapes replayed on bare worlds, and the trials through the agent again. Throws
// ConfigError for a bad experiment, RuntimeError from the run.
PaperBenchResult bench_paper(const PaperBenchRequest& request, Registry& registry);

// agent_s=… physics_s=… overhead_ratio=… (medians) and the counts, one line.
std::string format_paper_bench(const PaperBenchResult& result);

}  // namespace lida::cli
