#include <lida/viewer/trace_file.hpp>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include <lida/error.hpp>

namespace lida::viewer {
namespace {

constexpr std::size_t kMaxDiagnostics = 20;

// What is wrong with one line's event, or "" when it is one.
std::string check_event(const nlohmann::json& e) {
  if (!e.is_object()) return std::string("expected an event (a JSON object), found ") + e.type_name();
  for (const char* key : {"tick", "cycle"}) {
    const auto it = e.find(key);
    if (it == e.end()) return std::string("missing \"") + key + "\" (an integer)";
    if (!it->is_number_integer()) return std::string("\"") + key + "\": expected an integer, found " + it->type_name();
  }
  for (const char* key : {"module", "event"}) {
    const auto it = e.find(key);
    if (it == e.end()) return std::string("missing \"") + key + "\" (a string)";
    if (!it->is_string()) return std::string("\"") + key + "\": expected a string, found " + it->type_name();
  }
  const auto data = e.find("data");
  if (data == e.end()) return "missing \"data\" (an object)";
  if (!data->is_object()) return std::string("\"data\": expected an object, found ") + data->type_name();
  return "";
}

}  // namespace

TraceFile read_trace_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(std::vector<Diagnostic>{{path, 0, 0, "", std::string("cannot read the trace: ") + std::strerror(errno)}});
  TraceFile trace;
  std::vector<Diagnostic> problems;
  std::string line;
  int number = 0;
  bool first = true;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    nlohmann::json e;
    std::string problem;
    int column = 1;
    try {
      e = nlohmann::json::parse(line);
      problem = check_event(e);
    } catch (const nlohmann::json::parse_error& err) {
      // nlohmann's message: "[json.exception.parse_error.101] parse error at line 1, column 5: …"
      std::string what = err.what();
      const auto colon = what.find(": ");
      problem = "not JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2));
      column = static_cast<int>(err.byte == 0 ? 1 : err.byte);
    }
    if (!problem.empty()) {
      if (problems.size() < kMaxDiagnostics) problems.push_back({path, number, column, "", problem});
      first = false;
      continue;
    }
    const std::string& kind = e["event"].get_ref<const std::string&>();
    const std::string& module = e["module"].get_ref<const std::string&>();
    const auto& data = e["data"];
    if (first && kind == "trace" && module == "agent") {
      const auto v = data.find("version");
      if (v == data.end() || !v->is_number_integer() || v->get<std::int64_t>() < 1) {
        problems.push_back({path, number, 1, "data.version", "expected the trace format version (an integer from 1)"});
      } else if (v->get<std::int64_t>() > kTraceVersion) {
        problems.push_back({path, number, 1, "data.version",
                            "trace format version " + std::to_string(v->get<std::int64_t>()) +
                                " is newer than this lida reads (" + std::to_string(kTraceVersion) + ")"});
      } else {
        trace.version = static_cast<int>(v->get<std::int64_t>());
      }
      if (data.contains("agent") && data["agent"].is_string()) trace.agent = data["agent"].get<std::string>();
    }
    first = false;
    if (kind == "start" && module == "agent" && trace.agent.empty() && data.contains("agent") && data["agent"].is_string())
      trace.agent = data["agent"].get<std::string>();
    if (kind == "broadcast") ++trace.broadcasts;
    if (kind == "world_geometry") trace.world = true;
    trace.last_tick = std::max(trace.last_tick, e["tick"].get<std::int64_t>());
    trace.lines.push_back(std::move(line));
  }
  if (in.bad()) throw ConfigError(std::vector<Diagnostic>{{path, 0, 0, "", std::string("cannot read the trace: ") + std::strerror(errno)}});
  if (!problems.empty()) {
    if (problems.size() == kMaxDiagnostics)
      problems.push_back({path, 0, 0, "", "more lines may be wrong: only the first " + std::to_string(kMaxDiagnostics) + " are reported"});
    throw ConfigError(std::move(problems));
  }
  if (trace.lines.empty()) throw ConfigError(std::vector<Diagnostic>{{path, 0, 0, "", "no events: the trace is empty"}});
  return trace;
}

}  // namespace lida::viewer
