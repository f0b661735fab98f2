// `lida experiment … --trace-trials SPEC` (docs/experiments.md): the traces of chosen trials of a
// reduced paper experiment, every other output byte-identical to a run without them, and the
// usage errors of specs that choose no trial, checked before anything runs.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct Run {
  int exit_code = -1;
  std::string output;  // standard output and error
};

Run lida(const std::string& args) {
  Run r;
  const std::string cmd = std::string("'") + LIDA_BINARY + "' " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lida-trace-trials-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir.string();
}

// Every file under `dir`, by relative path, with its bytes; traces/ left out.
std::map<std::string, std::string> files_of(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_regular_file() && rel.rfind("traces/", 0) != 0) out[rel] = read_text(e.path());
  }
  return out;
}

std::vector<Json> lines_of(const std::string& path) {
  std::vector<Json> out;
  std::istringstream in(read_text(path));
  for (std::string line; std::getline(in, line);) out.push_back(Json::parse(line));
  return out;
}

// trials.csv's rows as column → text.
std::vector<std::map<std::string, std::string>> trial_rows(const std::string& dir) {
  std::istringstream in(read_text(dir + "/trials.csv"));
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (line.back() == ',') fields.emplace_back();
    if (header.empty()) {
      header = fields;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

std::string text_of(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    std::ostringstream os;
    os << v.get<double>();
    return os.str();
  }
  return v.dump();
}

const std::string kPaper = std::string("'") + LIDA_SOURCE_DIR + "/config/experiments/paper.yaml'";
// exp1: one block of 6 durations; exp2 and its control: 2 rates × 1 sequence × (3 training + probe).
const std::string kReduced =
    " --no-plots --progress none --set protocol.params.blocks=1 --set protocol.params.min_duration=20"
    " --set protocol.params.max_duration=25 --set protocol.params.sequences=1 --set protocol.params.training_trials=3"
    " --set 'protocol.params.switch_rates=[0.1, 0.5]'";

}  // namespace

TEST_CASE("lida experiment --trace-trials writes the chosen trials' traces and changes no other output byte", "[trace][experiment]") {
  const std::string plain = fresh_dir("plain"), traced = fresh_dir("traced"), single = fresh_dir("single");
  const std::string specs =
      " --trace-trials exp2:rate=0.1:sequence=0:trial=2 --trace-trials exp1:block=0:duration=23"
      " --trace-trials exp2_control:switch_rate=0.5:trial=3";
  const Run a = lida("experiment " + kPaper + " --out '" + plain + "' --threads 2" + kReduced);
  INFO(a.output);
  REQUIRE(a.exit_code == 0);
  const Run b = lida("experiment " + kPaper + " --out '" + traced + "' --threads 2" + kReduced + specs + " --trace-world");
  INFO(b.output);
  REQUIRE(b.exit_code == 0);

  // Every other file, byte for byte (the printed listing names the directory, so it differs).
  const auto files = files_of(plain);
  CHECK(files.size() >= 8);
  CHECK(files_of(traced) == files);

  std::vector<std::string> traces;
  for (const auto& e : fs::directory_iterator(traced + "/traces")) traces.push_back(e.path().filename().string());
  std::sort(traces.begin(), traces.end());
  CHECK(traces == std::vector<std::string>{"exp1-block=0-duration=23.jsonl", "exp2-rate=0.1-sequence=0-trial=2.jsonl",
                                           "exp2_control-switch_rate=0.5-trial=3.jsonl"});

  const auto rows = trial_rows(traced);
  for (const std::string& name : traces) {
    INFO(name);
    const std::vector<Json> t = lines_of(traced + "/traces/" + name);
    REQUIRE(t.size() > 20);
    CHECK(t[0]["event"] == "trace");
    CHECK(t[0]["data"]["format"] == "lida-trace");
    CHECK(t[1]["event"] == "trial");
    CHECK(t[1]["module"] == "experiment");
    CHECK(t.back()["event"] == "stop");
    std::map<std::string, std::size_t> kinds;
    std::int64_t last_lift = -1;
    for (const Json& e : t) {
      ++kinds[e["event"].get<std::string>()];
      if (e["event"] == "estimate") last_lift = std::max(last_lift, e["data"]["lift_ticks"].get<std::int64_t>());
    }
    CHECK(kinds["trace"] == 1);
    CHECK(kinds["trial"] == 1);
    CHECK(kinds["start"] == 1);
    CHECK(kinds["stop"] == 1);
    CHECK(kinds["trial_eta"] == 1);
    CHECK(kinds["world_geometry"] == 1);
    CHECK(kinds["truth"] == kinds["world_pose"] - 1);
    // The trial is the one trials.csv has for the keys: its row has every key's value, and the
    // lift ran to the row's duration (the tone's lift tick).
    const Json& keys = t[1]["data"]["trial"];
    std::size_t found = 0;
    for (const auto& row : rows) {
      bool same = true;
      for (const auto& [k, v] : keys.items()) same = same && row.at(k) == text_of(v);
      if (!same) continue;
      ++found;
      CHECK(last_lift >= std::stoll(row.at("duration_ticks")));
      CHECK(last_lift <= std::stoll(row.at("duration_ticks")) + 4);
    }
    CHECK(found == 1);
  }
  const std::vector<Json> exp1 = lines_of(traced + "/traces/exp1-block=0-duration=23.jsonl");
  CHECK(exp1[1]["data"]["trial"]["duration_ticks"] == 23);
  CHECK(exp1[1]["data"]["spec"] == "exp1:block=0:duration=23");
  CHECK(exp1[1]["data"]["condition"] == "exp1");

  // The same traces from one thread and without the other specs.
  const Run c = lida("experiment " + kPaper + " --out '" + single + "' --threads 1" + kReduced +
                     " --trace-trials exp1:block=0:duration=23 --trace-world");
  REQUIRE(c.exit_code == 0);
  CHECK(read_text(single + "/traces/exp1-block=0-duration=23.jsonl") ==
        read_text(traced + "/traces/exp1-block=0-duration=23.jsonl"));

  // traces/ is lida's: --overwrite replaces it, --resume of the complete run keeps it, and a
  // trace the complete run does not hold cannot be resumed into it.
  const Run again = lida("experiment " + kPaper + " --out '" + single + "'" + kReduced + " --trace-trials exp1:block=0:duration=23");
  CHECK(again.exit_code == 2);
  const Run over = lida("experiment " + kPaper + " --out '" + single + "' --overwrite" + kReduced +
                        " --trace-trials exp1:block=0:duration=21");
  CHECK(over.exit_code == 0);
  CHECK(!fs::exists(single + "/traces/exp1-block=0-duration=23.jsonl"));
  CHECK(fs::exists(single + "/traces/exp1-block=0-duration=21.jsonl"));
  const Run resumed = lida("experiment " + kPaper + " --out '" + single + "' --resume" + kReduced +
                           " --trace-trials exp1:block=0:duration=21");
  CHECK(resumed.exit_code == 0);
  CHECK(resumed.output.find("already complete") != std::string::npos);
  const Run missing = lida("experiment " + kPaper + " --out '" + single + "' --resume" + kReduced +
                           " --trace-trials exp1:block=0:duration=22");
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("--trace-trials exp1:block=0:duration=22: the run in " + single +
                            " is complete and --resume runs nothing") != std::string::npos);
}

TEST_CASE("a --trace-trials spec that chooses no single trial is a usage error before anything runs", "[trace][experiment]") {
  const std::string out = fresh_dir("bad");
  auto error_of = [&](const std::string& spec) {
    const Run r = lida("experiment " + kPaper + " --out '" + out + "'" + kReduced + " --trace-trials '" + spec + "'");
    CHECK(r.exit_code == 2);
    CHECK(!fs::exists(out));
    return r.output;
  };
  CHECK(error_of("exp3:trial=1") ==
        "lida: configuration error:\n  --trace-trials exp3:trial=1: no condition 'exp3' in this experiment (did you mean "
        "'exp1'? the conditions: exp1, exp2, exp2_control)\n");
  CHECK(error_of("exp2:rat=0.1:trial=1") ==
        "lida: configuration error:\n  --trace-trials exp2:rat=0.1:trial=1: no key 'rat' identifies the trials of exp2 (did "
        "you mean 'rate'? the keys: experiment, switch_rate (rate), sequence (block), trial, object_mass_kg (mass), "
        "duration_ticks (duration))\n");
  CHECK(error_of("exp2:rate=0.3") ==
        "lida: configuration error:\n  --trace-trials exp2:rate=0.3: no trial of exp2 has switch_rate=0.3 (switch_rate "
        "takes the values 0.1, 0.5)\n");
  CHECK(error_of("exp2:rate=0.1:trial=9") ==
        "lida: configuration error:\n  --trace-trials exp2:rate=0.1:trial=9: no trial of exp2 with the keys before it has "
        "trial=9 (trial takes the values 0, 1, 2, 3)\n");
  CHECK_THAT(error_of("exp2:rate=0.1"),
             Catch::StartsWith("lida: configuration error:\n  --trace-trials exp2:rate=0.1: matches 4 trials; add a key "
                               "to choose one: trial (0, 1, 2, 3)"));
  CHECK(error_of("exp1") ==
        "lida: configuration error:\n  --trace-trials exp1: expected CONDITION:KEY=VALUE[:KEY=VALUE…] (the conditions: "
        "exp1, exp2, exp2_control)\n");
  CHECK(error_of("exp1:duration") ==
        "lida: configuration error:\n  --trace-trials exp1:duration: 'duration' is not KEY=VALUE (the keys: experiment, "
        "switch_rate (rate), sequence (block), trial, object_mass_kg (mass), duration_ticks (duration))\n");
  // Two specs of one trial.
  const Run twice = lida("experiment " + kPaper + " --out '" + out + "'" + kReduced +
                         " --trace-trials exp1:duration=21 --trace-trials exp1:block=0:duration=21");
  CHECK(twice.exit_code == 2);
  CHECK(twice.output.find("--trace-trials exp1:block=0:duration=21: chooses the trial of --trace-trials exp1:duration=21") !=
        std::string::npos);
  // --trace-world needs --trace-trials.
  const Run world = lida("experiment " + kPaper + " --out '" + out + "'" + kReduced + " --trace-world");
  CHECK(world.exit_code == 2);
  CHECK(world.output.find("--trace-world requires --trace-trials") != std::string::npos);
  // A protocol that does not say which trials it runs.
  const Run wolpert = lida("experiment '" LIDA_SOURCE_DIR "/config/experiments/wolpert1995.yaml' --out '" + out +
                           "' --no-plots --trace-trials 'eta=1:trial=0'");
  CHECK(wolpert.exit_code == 2);
  CHECK(wolpert.output.find("protocol wolpert1995 does not say which trials it runs before it runs them") != std::string::npos);
}
