#pragma once

// The traces of chosen trials of an experiment (`lida experiment … --trace-trials SPEC`,
// docs/experiments.md): which trials the specs choose, before anything runs, and the sink
// that writes one trial's events to DIR/traces/.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "lida/events.hpp"
#include "lida/protocol.hpp"

namespace lida {

// One trial a spec chose.
struct TracedTrial {
  std::string spec;       // as given
  std::string file;       // its trace under DIR: "traces/<the spec, ':' as '-'>.jsonl"
  std::size_t slot = 0;   // its unit, numbered over all conditions as the runner numbers them
  std::size_t index = 0;  // its index among its unit's trials
  std::string condition;  // the condition's label
  std::size_t unit = 0;   // the unit within its condition
  Json keys;              // what identifies it: the trials table's columns (Protocol::trial_keys)
};

// Resolves every spec, CONDITION:KEY=VALUE[:KEY=VALUE…], against the protocol's trials:
// `units` lists the runner's units in its order, (condition, unit), each drawing from
// unit_seeds(seed, its index). A KEY is a column of Protocol::trial_keys or one of its
// trial_key_aliases; a number VALUE matches the same number. Throws ConfigError (one diagnostic
// per bad spec, "--trace-trials SPEC: …") for a spec that is malformed, names no condition or
// no key of its trials (with "did you mean"), matches no trial (naming the values the key
// takes) or several (naming the keys that tell them apart), or chooses the trial or the file of
// another spec; and when the protocol cannot say which trials it runs.
std::vector<TracedTrial> resolve_trace_trials(const std::vector<std::string>& specs, const Protocol& protocol,
                                              const std::string& protocol_type,
                                              const std::vector<std::string>& condition_labels,
                                              const std::vector<std::pair<std::size_t, std::size_t>>& units,
                                              std::uint64_t seed);

// One chosen trial's trace file: the trace line and a `trial` event, then the agent's events
// from the trial's reset (after the previous trial's `stop`, when the agent was running) up to
// and including the trial's own `stop`. Added to the agent before the trial's reset.
class TrialTrace final : public EventSink {
 public:
  // `running`: whether the agent is running now (its `stop` is then the previous trial's).
  TrialTrace(const std::string& path, const Event& trace_line, const Event& trial, bool running);
  bool wants(const std::string& kind) const override { return !closed_ && kind != "trace"; }
  void on_event(const Event& e) override;
  // Whether the trial's own `stop` came.
  bool ended() const { return closed_; }
  void close() { writer_.close(); }

 private:
  TraceWriter writer_;
  bool open_;
  bool closed_ = false;
};

// The `trial` event that opens a chosen trial's trace (after the trace line).
Event trial_event(const std::string& experiment, const TracedTrial& t);

}  // namespace lida
