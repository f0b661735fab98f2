#pragma once

// The viewer page (docs/viewer.md): one self-contained HTML file, its scripts (three.js,
// uPlot) and styles inlined at build time, that opens from file:// with no server and no
// network. The same page serves `lida view` (a trace embedded) and `lida run --view` (live).

#include <string>
#include <vector>

namespace lida::viewer {

struct PageOptions {
  // The page's title (HTML-escaped here).
  std::string title = "lida viewer";
  // The trace's lines, one JSON object each ({"tick":…,"cycle":…,"module":…,"event":…,
  // "data":{…}}, docs/trace_format.md), embedded as they are. Ignored when live.
  std::vector<std::string> trace_lines;
  // Live mode: no embedded trace; the page reads the events from `events` (server-sent
  // events, relative to its own URL) and posts the step commands to `control`.
  bool live = false;
};

// The page's HTML. Every line of trace_lines must be a JSON value (read_trace_file checks
// it); the page refuses none, but one that is not JSON leaves it without a trace.
std::string viewer_page(const PageOptions& options);

}  // namespace lida::viewer
