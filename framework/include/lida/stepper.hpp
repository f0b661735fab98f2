#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "lida/agent.hpp"

namespace lida {

// A stop on an event: its kind and, optionally, fields of its data that must have given
// values. A value is compared with the field's JSON scalar as printed (a string without its
// quotes: `codelet=notice-object`; true, false, null), a number with a number by value
// (`activation=0.4`, `content.object-wanted=1` matches 1.0). A key names a field of the data,
// or a dotted path into nested objects when no field has that name.
struct Breakpoint {
  int id = 0;
  std::string kind;
  std::vector<std::pair<std::string, std::string>> fields;  // key, value
  std::int64_t hits = 0;

  bool matches(const Event& e) const;
  // "broadcast codelet=notice-object"
  std::string text() const;
};

// The stepping logic that the step prompt (Stepper, from a terminal or a pipe) and the live
// view (`lida run --view`, from a browser page) both drive: it runs an agent by commands,
// stops on breakpoints and on an external stop (a signal, a page's pause), and keeps the
// events of the last run so that it can print a digest of the cycle it ran. One command per
// line:
//   (empty)        run to the end of the next cognitive cycle, then print a digest of it
//   t [N]          run one tick (or N ≥ 1)
//   c              continue to the end of the run
//   p [module]     print a module's summary ("p" alone: the agent; "p world": the world)
//   b KIND [k=v]…  set a breakpoint on events of KIND (whose data have these values)
//   b              list the breakpoints
//   d N            delete breakpoint N
//   q              quit cleanly
//   h              help
// Running (Enter, t, c) stops after the tick in which a breakpoint's event happened.
class StepControl final : public EventSink {
 public:
  enum class Result { kDone, kQuit, kError };

  // Runs the agent at most `max_ticks` more ticks. Adds itself as a sink of `agent` (and
  // removes itself when destroyed).
  StepControl(Agent& agent, std::int64_t max_ticks);
  ~StepControl() override;
  StepControl(const StepControl&) = delete;
  StepControl& operator=(const StepControl&) = delete;

  // Runs one command line and writes what it has to say to `out`.
  Result execute(const std::string& line, std::ostream& out);
  // Runs to the end of the run (end of input, every page closed): breakpoints no longer stop
  // it (nobody is left to resume it); the external stop still does.
  void run_to_end(std::ostream& out);
  // Checked after every tick of a run: true stops it (a signal, a page's pause).
  void set_stop(std::function<bool()> stop) { stop_ = std::move(stop); }

  std::int64_t remaining() const { return end_tick_ - agent_.current_tick(); }
  bool finished() const { return remaining() <= 0; }
  const std::vector<Breakpoint>& breakpoints() const { return breakpoints_; }
  Agent& agent() { return agent_; }
  const Agent& agent() const { return agent_; }

  void on_event(const Event& e) override;
  bool wants(const std::string& kind) const override;

  // The event kinds the digest of a cycle shows, with their labels, in the digest's order
  // (and, first, the agent's ticks.cycle_event when it is none of them).
  static const std::vector<std::pair<std::string, std::string>>& digest_kinds();
  // A one-line rendering of an event's data: `key=value` pairs, numbers to 4 significant
  // digits, objects as {key=value, …}, a list of objects as its length ([3 objects]), at most
  // `width` characters.
  static std::string format_data(const Json& data, std::size_t width = 100);

 private:
  // Runs until `until()` holds after a tick, a breakpoint hits, the stop says so or the run
  // ends; at most `max_ticks`. Writes the breakpoint's or the stop's message. Returns ticks run.
  std::int64_t run(const std::function<bool()>& until, std::int64_t max_ticks, std::ostream& out);
  void digest(std::int64_t from_tick, std::ostream& out) const;
  Result breakpoint_command(const std::vector<std::string>& words, std::ostream& out);
  Result delete_command(const std::vector<std::string>& words, std::ostream& out);
  void print_command(const std::vector<std::string>& words, std::ostream& out) const;

  Agent& agent_;
  std::int64_t end_tick_;
  std::function<bool()> stop_;
  std::vector<Breakpoint> breakpoints_;
  int next_breakpoint_ = 1;
  std::vector<std::pair<std::string, std::string>> kinds_;  // the digest's: digest_kinds() and the cycle event
  std::vector<Event> recent_;  // the digest kinds' events of the current run
  int hit_ = 0;                // the breakpoint that hit during the current run (0: none)
  Event hit_event_;
};

// Reads one command line after showing `prompt`; false at end of input.
using LineReader = std::function<bool(const std::string& prompt, std::string& line)>;

// The step prompt: reads commands (a terminal, a pipe, a string stream) and runs them through
// a StepControl until the run ends, `q`, or the stop. End of input acts as `c`, so a pipe that
// runs dry lets the run finish.
class Stepper {
 public:
  // Reads lines from `in`, writing the prompt to `out`; with `echo` (input that is not a
  // terminal) each line read is written after its prompt, so a piped session reads like a
  // typed one.
  Stepper(Agent& agent, std::istream& in, std::ostream& out, std::int64_t max_ticks, bool echo = true);
  // Reads lines with `read`, which shows the prompt itself (a line editor).
  Stepper(Agent& agent, LineReader read, std::ostream& out, std::int64_t max_ticks);
  void set_stop(std::function<bool()> stop);
  StepControl& control() { return control_; }
  // Runs until the run ends, `c` finishing it, `q` or the stop. Returns true when quit early.
  bool run();

 private:
  std::string prompt() const;
  LineReader read_;
  std::ostream& out_;
  StepControl control_;
  std::function<bool()> stop_;
};

}  // namespace lida
