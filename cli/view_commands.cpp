#include "view_commands.hpp"
#include "option_checks.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <stdlib.h>
#include <unistd.h>

#include <lida/error.hpp>
#include <lida/experiment/process.hpp>
#include <lida/viewer/page.hpp>
#include <lida/viewer/trace_file.hpp>

namespace lida::cli {
namespace {

struct ViewOptions {
  std::string trace;
  std::string out;
  std::string screenshot;
  std::string size = "1200x900";
  std::int64_t tick = -1;
};

// The flags headless Chromium needs here: as root (no sandbox), without a GPU (WebGL drawn
// by SwiftShader) and without the background requests that hang it on a closed network.
const std::vector<std::string> kChromiumFlags = {
    "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
    "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--hide-scrollbars", "--virtual-time-budget=10000"};

// Written as "<path>.part" and renamed into place: a reader never sees half a page.
void write_atomically(const std::string& path, const std::string& text) {
  const std::string part = path + ".part";
  {
    std::ofstream f(part, std::ios::binary | std::ios::trunc);
    if (!f) throw RuntimeError("cannot write " + part + ": " + std::strerror(errno));
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.close();
    if (!f) {
      std::remove(part.c_str());
      throw RuntimeError("cannot write " + part + ": " + std::strerror(errno));
    }
  }
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(part.c_str());
    throw RuntimeError("cannot rename " + part + " to " + path + ": " + why);
  }
}

std::string trace_summary(const viewer::TraceFile& trace) {
  return std::to_string(trace.lines.size()) + " events, " + std::to_string(trace.broadcasts) + " cognitive cycles, ticks 0-" +
         std::to_string(trace.last_tick) + ", trace format version " + std::to_string(trace.version) +
         (trace.world ? ", with the world" : "");
}

viewer::PageOptions page_options(const viewer::TraceFile& trace, const std::string& path) {
  viewer::PageOptions page;
  const std::string name = std::filesystem::path(path).filename().string();
  page.title = "lida view: " + (trace.agent.empty() ? name : trace.agent + " (" + name + ")");
  page.trace_lines = trace.lines;
  return page;
}

std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 16 || h < 16 || w > 8192 || h > 8192)
    throw ConfigError("--size " + text + ": expected WIDTHxHEIGHT in pixels, each from 16 to 8192 (e.g. 1200x900)");
  return {w, h};
}

// LIDA_CHROMIUM, else Debian's /usr/bin/chromium.
std::string chromium_path() {
  const char* env = std::getenv("LIDA_CHROMIUM");
  const std::string path = env && *env ? env : "/usr/bin/chromium";
  if (::access(path.c_str(), X_OK) != 0)
    throw RuntimeError("--screenshot draws the page with headless Chromium, and " + path + " is not an executable (" +
                       std::strerror(errno) + "): install Debian's chromium, or set LIDA_CHROMIUM to its path");
  return path;
}

// The 3-D replay at one tick (#panel=scene), drawn by headless Chromium from the page written
// to a temporary folder; the picture is renamed into place.
void write_screenshot(const ViewOptions& o, const viewer::TraceFile& trace, const std::string& page) {
  namespace fs = std::filesystem;
  const auto [width, height] = parse_size(o.size);
  if (o.tick > trace.last_tick)
    throw ConfigError("--tick " + std::to_string(o.tick) + ": the trace's ticks are 0-" + std::to_string(trace.last_tick));
  if (!trace.world)
    throw ConfigError(std::vector<Diagnostic>{{o.trace, 0, 0, "",
        "no world geometry to draw (world_geometry events): record the trace with `lida run AGENT.yaml --trace-world --trace FILE`"}});
  const std::string chromium = chromium_path();
  std::string dir_template = (fs::temp_directory_path() / "lida-view-XXXXXX").string();
  if (::mkdtemp(dir_template.data()) == nullptr)
    throw RuntimeError("cannot make a temporary folder for the screenshot: " + std::string(std::strerror(errno)));
  const fs::path dir = dir_template;
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};
  write_atomically((dir / "page.html").string(), page);
  const fs::path png = dir / "screenshot.png";
  const std::int64_t tick = o.tick >= 0 ? o.tick : trace.last_tick;
  std::vector<std::string> argv = {chromium};
  argv.insert(argv.end(), kChromiumFlags.begin(), kChromiumFlags.end());
  argv.push_back("--user-data-dir=" + (dir / "profile").string());
  argv.push_back("--window-size=" + std::to_string(width) + "," + std::to_string(height));
  argv.push_back("--screenshot=" + png.string());
  argv.push_back("file://" + (dir / "page.html").string() + "#panel=scene&tick=" + std::to_string(tick));
  const ProcessResult r = run_process(argv, true);
  std::error_code ec;
  if (!r.started || r.exit_code != 0 || !fs::is_regular_file(png, ec) || fs::file_size(png, ec) == 0) {
    std::string why = !r.started ? r.error : "it exited with " + std::to_string(r.exit_code);
    if (r.started && r.exit_code == 0) why = "it wrote no picture";
    throw RuntimeError(chromium + " could not draw the screenshot: " + why + (r.output.empty() ? "" : ":\n" + r.output));
  }
  const std::string part = o.screenshot + ".part";
  fs::copy_file(png, part, fs::copy_options::overwrite_existing, ec);
  if (ec) throw RuntimeError("cannot write " + part + ": " + ec.message());
  fs::rename(part, o.screenshot, ec);
  if (ec) {
    fs::remove(part);
    throw RuntimeError("cannot rename " + part + " to " + o.screenshot + ": " + ec.message());
  }
}

int run_view(const ViewOptions& o, std::ostream& out) {
  if (o.out.empty() && o.screenshot.empty()) throw ConfigError("lida view: give --out PAGE.html, --screenshot PICTURE.png or both");
  if (!viewer::viewer_page_available()) throw RuntimeError(std::string("lida view: ") + viewer::kViewerPageLeftOut);
  const viewer::TraceFile trace = viewer::read_trace_file(o.trace);
  const std::string page = viewer::viewer_page(page_options(trace, o.trace));
  if (!o.screenshot.empty()) write_screenshot(o, trace, page);
  if (!o.out.empty()) write_atomically(o.out, page);
  const std::string what = trace_summary(trace);
  if (!o.out.empty()) out << "wrote " << o.out << ": " << what << "\n";
  if (!o.screenshot.empty())
    out << "wrote " << o.screenshot << ": the world at tick " << (o.tick >= 0 ? o.tick : trace.last_tick) << ", " << o.size
        << " pixels\n";
  return 0;
}

}  // namespace

void add_view_commands(CLI::App& app, CommandSet& set) {
  auto o = std::make_shared<ViewOptions>();
  auto* sub = app.add_subcommand("view", "Write a trace's viewer page: one HTML file that opens with no server and no network "
                                         "(docs/viewer.md)");
  sub->add_option("trace", o->trace, "trace file (lida run --trace FILE; --trace-world adds the 3-D replay)")->required();
  sub->add_option("--out", o->out, "the page to write (HTML)");
  sub->add_option("--screenshot", o->screenshot,
                  "draw the 3-D replay at --tick into this PNG with headless Chromium (LIDA_CHROMIUM, default /usr/bin/chromium)");
  sub->add_option("--size", o->size, "the screenshot's size in pixels (default 1200x900)");
  sub->add_option("--tick", o->tick, "the screenshot's tick (default the trace's last)")->check(integer_in(0));
  set.add(sub, [o](std::istream&, std::ostream& out, std::ostream&) { return run_view(*o, out); });
}

}  // namespace lida::cli
