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

// Whether this lida holds the page: a build configured without Node.js or the viewer's
// libraries (viewer/CMakeLists.txt, LIDA_VIEWER_PAGE) leaves it out.
bool viewer_page_available();

// What a build without the page says when it is asked for one.
inline constexpr const char* kViewerPageLeftOut =
    "this lida was built without the viewer page (Node.js or viewer/node_modules was missing when it was "
    "configured): run tools/setup.sh, which installs them, then tools/build.sh";

// The page's HTML (a RuntimeError when !viewer_page_available()). Every line of trace_lines must be a JSON value (read_trace_file checks
// it); the page refuses none, but one that is not JSON leaves it without a trace.
std::string viewer_page(const PageOptions& options);

}  // namespace lida::viewer
