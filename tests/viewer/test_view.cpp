#include <catch2/catch.hpp>

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <lida/error.hpp>
#include <lida/viewer/page.hpp>
#include <lida/viewer/trace_file.hpp>

#include "commands.hpp"

using Catch::Matchers::Contains;

namespace {

namespace fs = std::filesystem;

std::string temp_dir() {
  std::string dir = (fs::temp_directory_path() / "lida-viewer-test-XXXXXX").string();
  REQUIRE(::mkdtemp(dir.data()) != nullptr);
  return dir;
}

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Cli {
  int code = -1;
  std::string out, err;
};

Cli run_view(const std::vector<std::string>& args) {
  std::istringstream in;
  std::ostringstream out, err;
  Cli r;
  r.code = lida::cli::run_cli(args, in, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// A trace of version 2: the `trace` line, two broadcasts, a world with one body.
const std::string kTrace =
    R"({"tick":0,"cycle":0,"module":"agent","event":"trace","data":{"format":"lida-trace","version":2,"agent":"tiny","seed":3}})" "\n"
    R"({"tick":0,"cycle":0,"module":"world","event":"world_geometry","data":{"units":"m","up":"z","bodies":[{"name":"cube","kind":"object","color":"#3366ff","boxes":[{"size":[0.1,0.1,0.1],"p":[0,0,0],"q":[1,0,0,0]}]}]}})" "\n"
    R"({"tick":1,"cycle":1,"module":"global_workspace","event":"broadcast","data":{"codelet":"notice </script><b>","activation":0.5,"content":{}}})" "\n"
    "\n"
    R"({"tick":1,"cycle":1,"module":"world","event":"world_pose","data":{"bodies":{"cube":[0,0,0.05,1,0,0,0]}}})" "\n"
    R"({"tick":4,"cycle":2,"module":"global_workspace","event":"broadcast","data":{"codelet":"b","activation":0.7,"content":{}}})" "\n";

}  // namespace

TEST_CASE("read_trace_file reads the events, the version, the agent, the cycles and the world", "[viewer]") {
  const std::string dir = temp_dir();
  const auto t = lida::viewer::read_trace_file(write(dir, "t.jsonl", kTrace));
  CHECK(t.lines.size() == 5);
  CHECK(t.version == 2);
  CHECK(t.agent == "tiny");
  CHECK(t.broadcasts == 2);
  CHECK(t.last_tick == 4);
  CHECK(t.world);
  // Version 1: no `trace` first line; the agent from `start`.
  const auto v1 = lida::viewer::read_trace_file(write(dir, "v1.jsonl",
      R"({"tick":0,"cycle":0,"module":"agent","event":"start","data":{"agent":"old","seed":1}})" "\n"
      R"({"tick":2,"cycle":1,"module":"global_workspace","event":"broadcast","data":{"codelet":"a","activation":0.4,"content":{}}})"));
  CHECK(v1.version == 1);
  CHECK(v1.agent == "old");
  CHECK(v1.broadcasts == 1);
  CHECK_FALSE(v1.world);
}

TEST_CASE("read_trace_file names the file, line and column of every line that is not an event", "[viewer]") {
  const std::string dir = temp_dir();
  const std::string path = write(dir, "bad.jsonl",
      R"({"tick":0,"cycle":0,"module":"agent","event":"start","data":{}})" "\n"
      R"({"tick":1,"cycle":0,"module":"pam",)" "\n"
      R"({"tick":"2","cycle":0,"module":"pam","event":"percept","data":{}})" "\n"
      R"({"tick":3,"cycle":0,"event":"percept","data":{}})" "\n"
      R"({"tick":3,"cycle":0,"module":"pam","event":"percept","data":[]})" "\n"
      "[1,2]\n");
  try {
    lida::viewer::read_trace_file(path);
    FAIL("no error");
  } catch (const lida::ConfigError& e) {
    std::vector<std::string> lines;
    for (const auto& d : e.diagnostics()) lines.push_back(d.format());
    CHECK(lines == std::vector<std::string>{
        path + ":2:36: not JSON: syntax error while parsing object key - unexpected end of input; expected string literal",
        path + ":3:1: \"tick\": expected an integer, found string",
        path + ":4:1: missing \"module\" (a string)",
        path + ":5:1: \"data\": expected an object, found array",
        path + ":6:1: expected an event (a JSON object), found array"});
  }
}

TEST_CASE("read_trace_file refuses an empty trace, a newer version and a file it cannot read", "[viewer]") {
  const std::string dir = temp_dir();
  const auto message = [](const std::string& path) {
    try {
      lida::viewer::read_trace_file(path);
    } catch (const lida::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string empty = write(dir, "empty.jsonl", "\n\n");
  CHECK(message(empty) == empty + ": no events: the trace is empty");
  const std::string v3 = write(dir, "v3.jsonl",
      R"({"tick":0,"cycle":0,"module":"agent","event":"trace","data":{"format":"lida-trace","version":3}})" "\n");
  CHECK(message(v3) == v3 + ":1:1: data.version: trace format version 3 is newer than this lida reads (2)");
  CHECK(message(dir + "/none.jsonl") == dir + "/none.jsonl: cannot read the trace: No such file or directory");
}

TEST_CASE("viewer_page embeds the trace so that no event can end its script element", "[viewer]") {
  lida::viewer::PageOptions o;
  o.title = "a <b> & \"c\"";
  o.trace_lines = {R"({"tick":1,"cycle":1,"module":"m","event":"e","data":{"s":"</script><!--"}})"};
  const std::string page = lida::viewer::viewer_page(o);
  CHECK_THAT(page, Contains("<title>a &lt;b&gt; &amp; &quot;c&quot;</title>"));
  CHECK_THAT(page, Contains(R"(<script type="application/json" id="lida-trace">[{"tick":1,"cycle":1,"module":"m","event":"e","data":{"s":"\u003c/script>\u003c!--"}}]</script>)"));
  CHECK_THAT(page, Contains(R"(<script type="application/json" id="lida-config">{"live":false,"title":"a \u003cb> & \"c\""}</script>)"));
  for (const char* placeholder : {"@TITLE@", "@CONFIG@", "@TRACE@", "@CSS@", "@JS@"}) CHECK(page.find(placeholder) == std::string::npos);
  // Nothing is fetched: no script, style sheet or icon from a file or the network.
  CHECK(page.find("<script src") == std::string::npos);
  CHECK(page.find("<link rel=\"stylesheet") == std::string::npos);
  CHECK_THAT(page, Contains("<link rel=\"icon\" href=\"data:,\">"));
  CHECK(page.find("href=\"http") == std::string::npos);
  o.live = true;
  const std::string live = lida::viewer::viewer_page(o);
  CHECK_THAT(live, Contains(R"(<script type="application/json" id="lida-trace">[]</script>)"));
  CHECK_THAT(live, Contains(R"({"live":true,)"));
}

TEST_CASE("lida view writes the page atomically and says what it holds", "[viewer][cli]") {
  const std::string dir = temp_dir();
  const std::string trace = write(dir, "t.jsonl", kTrace);
  const auto r = run_view({"view", trace, "--out", dir + "/view.html"});
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  CHECK(r.out == "wrote " + dir + "/view.html: 5 events, 2 cognitive cycles, ticks 0-4, trace format version 2, with the world\n");
  CHECK_FALSE(fs::exists(dir + "/view.html.part"));
  const std::string page = slurp(dir + "/view.html");
  CHECK_THAT(page, Contains("<title>lida view: tiny (t.jsonl)</title>"));
  CHECK_THAT(page, Contains(R"("codelet":"notice \u003c/script>\u003cb>")"));
}

TEST_CASE("lida view refuses bad traces and options with exit 2, and a missing Chromium with exit 1", "[viewer][cli]") {
  const std::string dir = temp_dir();
  const std::string trace = write(dir, "t.jsonl", kTrace);
  const std::string bad = write(dir, "bad.jsonl", kTrace + "{\"tick\":5}\n");
  const auto refused = [](const std::vector<std::string>& args, int code, const std::string& err) {
    INFO(args.back());
    const auto r = run_view(args);
    CHECK(r.code == code);
    CHECK(r.err == err);
    CHECK(r.out.empty());
  };
  refused({"view", bad, "--out", dir + "/v.html"}, 2, "lida: configuration error:\n  " + bad + ":7:1: missing \"cycle\" (an integer)\n");
  CHECK_FALSE(fs::exists(dir + "/v.html"));
  refused({"view", dir + "/none.jsonl", "--out", dir + "/v.html"}, 2,
          "lida: configuration error:\n  " + dir + "/none.jsonl: cannot read the trace: No such file or directory\n");
  refused({"view", trace}, 2, "lida: configuration error:\n  lida view: give --out PAGE.html, --screenshot PICTURE.png or both\n");
  refused({"view", trace, "--screenshot", dir + "/s.png", "--size", "100x"}, 2,
          "lida: configuration error:\n  --size 100x: expected WIDTHxHEIGHT in pixels, each from 16 to 8192 (e.g. 1200x900)\n");
  refused({"view", trace, "--screenshot", dir + "/s.png", "--tick", "5"}, 2,
          "lida: configuration error:\n  --tick 5: the trace's ticks are 0-4\n");
  const std::string v1 = write(dir, "v1.jsonl",
      R"({"tick":2,"cycle":1,"module":"global_workspace","event":"broadcast","data":{"codelet":"a","activation":0.4,"content":{}}})" "\n");
  refused({"view", v1, "--screenshot", dir + "/s.png"}, 2,
          "lida: configuration error:\n  " + v1 + ": no world geometry to draw (world_geometry events): record the trace with "
          "`lida run AGENT.yaml --trace-world --trace FILE`\n");
  ::setenv("LIDA_CHROMIUM", (dir + "/no-chromium").c_str(), 1);
  refused({"view", trace, "--screenshot", dir + "/s.png"}, 1,
          "lida: error: --screenshot draws the page with headless Chromium, and " + dir +
              "/no-chromium is not an executable (No such file or directory): install Debian's chromium, or set "
              "LIDA_CHROMIUM to its path\n");
  ::unsetenv("LIDA_CHROMIUM");
  CHECK_FALSE(fs::exists(dir + "/s.png"));
}
