#pragma once

// A trace file (`lida run --trace FILE`) read and checked for the viewer.

#include <cstdint>
#include <string>
#include <vector>

namespace lida::viewer {

struct TraceFile {
  std::vector<std::string> lines;  // the events' lines, blank lines left out
  int version = 1;                 // the first line's `trace` event's version; 1 without one
  std::string agent;               // from the `trace` or `start` event; "" when neither
  std::int64_t broadcasts = 0;     // cognitive cycles
  std::int64_t last_tick = 0;
  bool world = false;              // whether it has world geometry (`lida run --trace-world`)
};

// The newest trace format version this viewer reads.
inline constexpr int kTraceVersion = 2;

// Reads a trace. Throws ConfigError naming FILE:LINE:COLUMN for each line that is not an
// event ({"tick":int,"cycle":int,"module":string,"event":string,"data":object}), at most 20,
// for a file with no event, and for a version newer than kTraceVersion; and naming the file
// when it cannot be read.
TraceFile read_trace_file(const std::string& path);

}  // namespace lida::viewer
