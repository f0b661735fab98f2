#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lida {

using Json = nlohmann::ordered_json;

// The version of the trace format (docs/trace_format.md), in the `trace` event that opens every
// trace: 2 added that line, `truth`, `summaries`, the broadcast's coalitions and the world's
// geometry and poses; 1 is the format before, with no such line.
inline constexpr int kTraceFormatVersion = 2;

// Something that happened in an agent: one line of a trace file.
struct Event {
  std::int64_t tick = 0;
  std::int64_t cycle = 0;
  std::string module;
  std::string kind;
  Json data;
};

// Receives events (a trace writer, a console stepper, a test). Observers, not print
// statements: the core never formats output itself.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void on_event(const Event& e) = 0;
  /// Whether this sink reads events of `kind`. The agent builds an event's data only
  /// when some sink wants its kind; the default takes every kind.
  virtual bool wants(const std::string& kind) const {
    (void)kind;
    return true;
  }
};

// Writes one JSON object per event: {"tick":…,"cycle":…,"module":…,"event":…,"data":{…}}.
class TraceWriter : public EventSink {
 public:
  // A file: a regular one (or a new one) is written under "<path>.part" and renamed onto the
  // path by close(); a symlink is followed to its target; an existing file of another kind (a
  // device, a FIFO, /dev/stdout) is written directly. Throws RuntimeError when it cannot open.
  explicit TraceWriter(const std::string& path);
  // A stream (`--trace -`: standard output), written as the events come.
  explicit TraceWriter(std::ostream& out);
  ~TraceWriter() override;
  void on_event(const Event& e) override;
  void close();

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string target_;  // the regular file renamed into place; empty when written directly
  std::ostream* stream_ = nullptr;
  std::string buffer_;
};

}  // namespace lida
