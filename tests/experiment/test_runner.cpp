#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <lida/agent.hpp>
#include <lida/cognition.hpp>
#include <spdlog/sinks/null_sink.h>

#include "support.hpp"

using Catch::Matchers::Contains;
using namespace lida;
using namespace lida::test;

namespace {

ExperimentRequest request(const std::string& file, const std::string& out, unsigned threads = 1) {
  ExperimentRequest r;
  r.file = file;
  r.out_dir = out;
  r.threads = threads;
  r.progress = ProgressMode::kNone;
  return r;
}

const std::vector<std::string> kResultFiles{"bias_variance.csv", "bias_variance_by_eta.csv", "effective_config.yaml",
                                            "report.md", "summary.json", "trials.csv"};

// Records, for each of five trials, the long-term value the trial counter holds after
// begin_trial; the fourth trial asks for the long-term memory to be cleared.
class LtmProbe final : public Protocol {
 public:
  static Manifest manifest() {
    return ManifestBuilder("test.ltm_probe", TypeKind::Protocol, "Five trials; clears long-term memory before the fourth.")
        .build();
  }
  void configure(const Params&, Diagnostics&) override {}
  std::size_t units(std::size_t) const override { return 2; }
  std::size_t trials_per_unit(std::size_t) const override { return 5; }
  void run_unit(std::size_t unit, UnitRunner& runner) override {
    auto* ltm = dynamic_cast<LongTermMemory*>(runner.agent().module("memory"));
    REQUIRE(ltm != nullptr);
    for (std::uint64_t t = 0; t < 5; ++t) {
      runner.begin_trial(TrialSettings{t, {}}, t == 3);
      runner.record("rows", Json{{"unit", unit}, {"trial", t}, {"trials_seen", ltm->get("trials")}});
      runner.trial_done();
    }
  }
  Json write_outputs(const ExperimentData& data, OutputDir& out) override {
    out.write_csv("rows.csv", {"unit", "trial", "trials_seen"}, data.tables.at("rows"));
    return Json{{"rows", data.tables.at("rows").size()}};
  }
};

}  // namespace

TEST_CASE("a small experiment writes its files, and the same seed gives the same bytes for any --threads",
          "[experiment][determinism]") {
  const std::string dir = fresh_dir("determinism");
  const std::string file = write_experiment(dir, "movements: 24, units: 4, etas: [1.0, 0.6], max_duration_s: 1.0");
  auto run = [&](const std::string& out, unsigned threads, std::optional<std::uint64_t> seed = std::nullopt) {
    ExperimentRequest req = request(file, dir + "/" + out, threads);
    req.seed = seed;
    const Run r = run_in_process(req);
    INFO(r.err);
    REQUIRE(r.code == 0);
    return r;
  };
  const Run a = run("a", 1);
  run("b", 1);
  run("c", 2);
  run("d", 3);
  run("e", 1, 4);
  CHECK(files_in(dir + "/a") == kResultFiles);
  for (const auto& f : kResultFiles) {
    INFO(f);
    const std::string text = read_file(dir + "/a/" + f);
    CHECK(text.size() > 20);
    CHECK(text == read_file(dir + "/b/" + f));
    CHECK(text == read_file(dir + "/c/" + f));
    CHECK(text == read_file(dir + "/d/" + f));
  }
  CHECK(read_file(dir + "/a/trials.csv") != read_file(dir + "/e/trials.csv"));

  const auto trials = parse_csv(read_file(dir + "/a/trials.csv"));
  REQUIRE(trials.size() == 49);  // header + 2 conditions × 24 movements
  CHECK(trials[0] == std::vector<std::string>{"condition", "eta", "unit", "trial", "ticks", "duration_s", "estimate_tick",
                                              "estimated_m", "actual_m", "error_m", "eta_reported"});
  CHECK(trials[1][0] == "eta=1");
  CHECK(trials[25][0] == "eta=0.6");
  for (std::size_t i = 1; i < trials.size(); ++i) {
    REQUIRE(trials[i].size() == 11);
    const int ticks = std::stoi(trials[i][4]);
    CHECK(ticks >= 1);
    CHECK(ticks <= 100);
    CHECK(trials[i][6] == trials[i][4]);  // the last estimate is emitted on the last tick
    CHECK(trials[i][10] == trials[i][1]);
  }
  CHECK(read_file(dir + "/a/bias_variance.csv").rfind("duration_s,mean_bias_m,var_m2,n\n", 0) == 0);
  CHECK_THAT(a.out, Contains("experiment tiny: 48/48 trials, 2 conditions, 8 units"));
  CHECK_THAT(a.out, Contains(dir + "/a/summary.json"));
  CHECK_THAT(a.out, Contains("checks:"));
}

TEST_CASE("progress without a terminal: a start line, a line every 10 %, a final line", "[experiment][progress]") {
  const std::string dir = fresh_dir("progress");
  const std::string file = write_experiment(dir, "movements: 20, units: 2, etas: [1.0, 1.4], max_duration_s: 0.5");
  ExperimentRequest req = request(file, dir + "/out", 2);
  req.progress = ProgressMode::kLines;
  const Run r = run_in_process(req);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Contains("experiment tiny: 40 trials in 4 units (2 conditions) on 2 threads, output in " + dir + "/out\n"));
  for (int p = 10; p <= 100; p += 10) {
    const std::string line = "progress: " + std::to_string(p) + "% (" + std::to_string(p * 40 / 100) + "/40 trials), ";
    CHECK_THAT(r.err, Contains(line));
  }
  CHECK_THAT(r.err, Contains("finished: 40/40 trials in "));
  std::size_t lines = 0;
  for (std::size_t pos = 0; (pos = r.err.find("progress: ", pos)) != std::string::npos; ++pos) ++lines;
  CHECK(lines == 10);
  CHECK(r.err.find('\r') == std::string::npos);
}

TEST_CASE("begin_trial keeps long-term memory across trials and clears it when asked", "[experiment][ltm]") {
  const std::string dir = fresh_dir("ltm");
  write_file(dir + "/agent.yaml", agent_yaml());
  write_file(dir + "/exp.yaml", "agent: agent.yaml\nprotocol: {type: test.ltm_probe}\n");
  Registry reg = experiment_registry();
  reg.add_protocol(LtmProbe::manifest(), [] { return std::make_unique<LtmProbe>(); });
  const Run r = run_in_process(request(dir + "/exp.yaml", dir + "/out", 2), reg);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(read_file(dir + "/out/rows.csv") ==
        "unit,trial,trials_seen\n"
        "0,0,1\n0,1,2\n0,2,3\n0,3,1\n0,4,2\n"
        "1,0,1\n1,1,2\n1,2,3\n1,3,1\n1,4,2\n");
  CHECK_THAT(r.out, Contains("rows: 10"));
}

TEST_CASE("a stop request keeps what was done and exits 130", "[experiment][interrupt]") {
  const std::string dir = fresh_dir("stop");
  const std::string file = write_experiment(dir, "movements: 8, units: 2");
  std::atomic<bool> stop{true};
  ExperimentRequest req = request(file, dir + "/out");
  req.stop = &stop;
  const Run r = run_in_process(req);
  CHECK(r.code == 130);
  CHECK_THAT(r.out, Contains("0/24 trials"));
  CHECK_THAT(r.out, Contains("interrupted"));
  CHECK(files_in(dir + "/out") == kResultFiles);
  CHECK(read_file(dir + "/out/trials.csv") ==
        "condition,eta,unit,trial,ticks,duration_s,estimate_tick,estimated_m,actual_m,error_m,eta_reported\n");
  CHECK_THAT(read_file(dir + "/out/summary.json"), Contains("\"interrupted\": true"));
}

TEST_CASE("with on_fault: continue a failing unit ends, its completed trials are kept and the failure is listed",
          "[experiment][errors]") {
  const std::string dir = fresh_dir("fault-continue");
  const std::string file = write_experiment(dir, "movements: 16, units: 4", "nan_at_tick: 250");
  write_file(file, read_file(file) + "on_fault: continue\n");
  Run r = run_in_process(request(file, dir + "/out", 2));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Contains("stopped on a runtime failure (on_fault: continue)"));
  const auto faults = nlohmann::json::parse(read_file(dir + "/out/faults.json"));
  REQUIRE(faults.size() >= 1);
  CHECK_THAT(faults[0]["error"].get<std::string>(), Contains("hand1d: the force command is not finite (nan N) at step 250"));
  // Every row written is a whole trial: no trial that failed appears.
  const auto rows = parse_csv(read_file(dir + "/out/trials.csv"));
  REQUIRE(rows.size() >= 2);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    CHECK(std::stoi(rows[i][4]) < 250);  // ticks: trials that reached tick 250 failed
    CHECK_FALSE(rows[i][9].empty());
  }
  CHECK(rows.size() - 1 < 48);  // 16 movements × 3 η conditions, some lost to the faults
}

TEST_CASE("a failure while running exits 1 and writes no result file", "[experiment][errors]") {
  const std::string dir = fresh_dir("fail");
  const std::string file = write_experiment(dir, "movements: 8, units: 2", "nan_at_tick: 3");
  Run r = run_in_process(request(file, dir + "/out", 2));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("lida: error: condition 'eta=1', unit "));
  CHECK_THAT(r.err, Contains(", trial 1: hand1d: the force command is not finite (nan N) at step 3"));
  // .units stays for --resume; no unit finished, so it is empty (and no note is printed).
  CHECK(files_in(dir + "/out") == std::vector<std::string>{".units", "effective_config.yaml"});
  CHECK(files_in(dir + "/out/.units").empty());
  CHECK(r.err.find("lida: note:") == std::string::npos);

  // An agent that never reports an estimate.
  const std::string file2 = write_experiment(dir, "movements: 8, units: 2, estimate_event: guess");
  r = run_in_process(request(file2, dir + "/out2"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("the agent emitted no 'guess' event in"));
  CHECK(files_in(dir + "/out2") == std::vector<std::string>{".units", "effective_config.yaml"});

  // A truth channel the world does not have: a configuration error.
  const std::string file3 = write_experiment(dir, "movements: 8, units: 2, truth: place");
  r = run_in_process(request(file3, dir + "/out3"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("the world has no ground-truth channel 'place' (it has: position, velocity)"));
  // A misspelt one gets a suggestion.
  const std::string file3b = write_experiment(dir, "movements: 8, units: 2, truth: positon");
  r = run_in_process(request(file3b, dir + "/out3b"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("channel 'positon' (it has: position, velocity); did you mean 'position'?"));

  // The output directory cannot be made.
  write_file(dir + "/plain", "x");
  r = run_in_process(request(file, dir + "/plain/out"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("cannot create the output directory"));
}

TEST_CASE("clear_long_term_memory clears every module that is a LongTermMemory", "[experiment][ltm]") {
  Registry reg = experiment_registry();
  const std::string dir = fresh_dir("clear");
  write_file(dir + "/agent.yaml", agent_yaml());
  AgentConfig cfg = load_agent_config(dir + "/agent.yaml", {}, reg);
  Agent agent(cfg, reg, std::make_shared<spdlog::sinks::null_sink_mt>());
  auto* ltm = dynamic_cast<LongTermMemory*>(agent.module("memory"));
  REQUIRE(ltm != nullptr);
  ltm->set("trials", 7);
  agent.reset_trial(TrialSettings{1, {}});
  CHECK(ltm->get("trials") == 8);
  CHECK(clear_long_term_memory(agent) == 1);
  CHECK(ltm->get("trials") == 0);
}
