#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/sinks/null_sink.h>

#include <lida/experiment/sweep.hpp>

#include <lida/experiment/distributed.hpp>
#include <lida/protocol.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace lida;
using namespace lida::test;

namespace {

const std::vector<std::string> kPointFiles{"bias_variance.csv", "bias_variance_by_eta.csv", "effective_config.yaml",
                                           "report.md", "summary.json", "trials.csv"};

constexpr const char* kMass = "agent.modules.sms.params.believed_mass";

// A tiny wolpert1995 experiment on the tests' agent (one η, a few short movements).
std::string tiny_experiment(const std::string& dir) {
  return write_experiment(dir, "movements: 8, units: 2, etas: [1.0], max_duration_s: 0.5");
}

SweepRequest request(const std::string& file, const std::string& out, unsigned threads = 1) {
  SweepRequest r;
  r.file = file;
  r.out_dir = out;
  r.threads = threads;
  r.progress = ProgressMode::kNone;
  r.log_sink = std::make_shared<spdlog::sinks::null_sink_mt>();
  return r;
}

Run run_sweep_in_process(const SweepRequest& req, Registry& reg) {
  std::ostringstream out, err;
  Run r;
  r.code = sweep_main(req, reg, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

Run run_sweep_in_process(const SweepRequest& req) {
  Registry reg = experiment_registry();
  return run_sweep_in_process(req, reg);
}

// A protocol whose summary's `checks` are its parameter: each entry "name status [margin]"
// becomes {"status": status, "margin": margin or null}; the status "true", "false" or "null"
// gives {"passed": …} instead (wolpert1995's form) and "word.<status>" the word alone. The
// summary's `checks` also holds "entries", a number, which is not a check. One unit, one
// trial that runs nothing.
class CheckFixture final : public Protocol {
 public:
  static Manifest manifest() {
    return ManifestBuilder("check_fixture", TypeKind::Protocol, "checks as its parameter says")
        .param_strings("checks", std::vector<std::string>{}, "name status [margin]");
  }
  void configure(const Params& params, Diagnostics&) override { checks_ = params.get_strings("checks"); }
  std::size_t units(std::size_t) const override { return 1; }
  std::size_t trials_per_unit(std::size_t) const override { return 1; }
  void run_unit(std::size_t, UnitRunner& runner) override { runner.trial_done(); }
  Json write_outputs(const ExperimentData& data, OutputDir& out) override {
    Json checks = Json::object();
    for (const auto& text : checks_) {
      std::istringstream in(text);
      std::string name, status, margin;
      in >> name >> status >> margin;
      if (status == "true" || status == "false")
        checks[name] = Json{{"passed", status == "true"}, {"detail", text}};
      else if (status == "null")
        checks[name] = Json{{"passed", nullptr}, {"detail", text}};
      else if (status.rfind("word.", 0) == 0)
        checks[name] = status.substr(5);
      else
        checks[name] = Json{{"status", status}, {"margin", margin.empty() ? Json() : Json(std::stod(margin))}};
    }
    checks["entries"] = checks_.size();
    const Json summary{{"protocol", "check_fixture"}, {"interrupted", data.interrupted}, {"checks", checks}};
    out.write_json("summary.json", summary);
    return summary;
  }

 private:
  std::vector<std::string> checks_;
};

Registry check_registry() {
  Registry reg = experiment_registry();
  reg.add_protocol(CheckFixture::manifest(), [] { return std::make_unique<CheckFixture>(); });
  return reg;
}

// DIR/agent.yaml and DIR/checks.yaml, an experiment of the check fixture.
std::string write_check_experiment(const std::string& dir) {
  write_file(dir + "/agent.yaml", agent_yaml());
  write_file(dir + "/checks.yaml", "name: checks\n"
                                   "agent: agent.yaml\n"
                                   "seed: 3\n"
                                   "plots: false\n"
                                   "protocol: {type: check_fixture, params: {checks: []}}\n");
  return dir + "/checks.yaml";
}

// `lida sweep ARGS` as a child process.
Run run_sweep_cli(const std::string& args, const std::string& env = "") {
  static int counter = 0;
  const std::string base = fresh_dir("sweep-cli") + "/run" + std::to_string(++counter);
  const std::string cmd = env + (env.empty() ? "" : " ") + "'" LIDA_EXPERIMENT_CLI "' sweep " + args + " < /dev/null > '" +
                          base + ".out' 2> '" + base + ".err'";
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  return r;
}

bool python_has_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0; }

// A CSV field as the JSON value it was written from.
void check_field(const std::string& field, const nlohmann::json& v) {
  INFO(field << " vs " << v.dump());
  if (v.is_null()) {
    CHECK(field.empty());
  } else if (v.is_boolean()) {
    CHECK(field == (v.get<bool>() ? "true" : "false"));
  } else if (v.is_number()) {
    CHECK(std::stod(field) == v.get<double>());
  } else {
    CHECK(field == v.get<std::string>());
  }
}

}  // namespace

TEST_CASE("a sweep grid is the cartesian product, first key outermost, points list explicit maps",
          "[experiment][sweep][config]") {
  const std::string dir = fresh_dir("sweep-grid");
  write_file(dir + "/exp.yaml", "x: 1\n");
  SweepSpec s = parse_sweep("experiment: exp.yaml\n"
                            "grid:\n"
                            "  agent.modules.sms.params.eta: [0.5, 1.0, 1.5]\n"
                            "  protocol.params.units: [1, 2]\n"
                            "  protocol.params.etas: [[1.0], [0.6, 1.4]]\n"
                            "  seed: 4\n",
                            dir + "/s.yaml");
  CHECK(s.name == "s");
  CHECK(s.experiment_file == dir + "/exp.yaml");
  CHECK(s.keys == std::vector<std::string>{"agent.modules.sms.params.eta", "protocol.params.units", "protocol.params.etas", "seed"});
  REQUIRE(s.points.size() == 12);
  CHECK(s.points[0].dir == "point-000");
  CHECK(s.points[11].dir == "point-011");
  CHECK(s.points[0].overrides() == std::vector<std::string>{"agent.modules.sms.params.eta=0.5", "protocol.params.units=1",
                                                            "protocol.params.etas=[1.0]", "seed=4"});
  CHECK(s.points[1].label() == "agent.modules.sms.params.eta=0.5, protocol.params.units=1, protocol.params.etas=[0.6, 1.4], seed=4");
  CHECK(s.points[2].overrides()[1] == "protocol.params.units=2");
  CHECK(s.points[4].overrides()[0] == "agent.modules.sms.params.eta=1.0");
  CHECK(s.points[11].overrides() == std::vector<std::string>{"agent.modules.sms.params.eta=1.5", "protocol.params.units=2",
                                                             "protocol.params.etas=[0.6, 1.4]", "seed=4"});
  // Each value knows where it was written.
  REQUIRE(s.points[5].marks.size() == 4);
  CHECK(s.points[5].marks[0].second.line == 3);
  CHECK(s.points[5].marks[0].second.path == "grid.agent.modules.sms.params.eta[1]");
  CHECK(s.points[5].marks[2].second.path == "grid.protocol.params.etas[1]");
  CHECK(s.summary_all);
  CHECK_FALSE(s.plot);  // nothing chosen to plot

  s = parse_sweep("experiment: exp.yaml\n"
                  "points:\n"
                  "  - {protocol.params.units: 2}\n"
                  "  - {agent.world.params.sensor_noise: 0.01, protocol.params.units: 4}\n"
                  "  - ~\n"
                  "summary: [peak_bias_m, 'conditions[eta=1].trials']\n",
                  dir + "/p.yaml");
  CHECK(s.keys == std::vector<std::string>{"protocol.params.units", "agent.world.params.sensor_noise"});
  REQUIRE(s.points.size() == 3);
  CHECK(s.points[1].overrides() == std::vector<std::string>{"protocol.params.units=4", "agent.world.params.sensor_noise=0.01"});
  CHECK(s.points[2].overrides().empty());
  CHECK(s.plot);
  CHECK(s.plot_x == "protocol.params.units");
  CHECK(s.plot_y == std::vector<std::string>{"peak_bias_m", "conditions[eta=1].trials"});
}

TEST_CASE("summary paths: keys, [i] and [label], flattening leaves out unlabelled lists", "[experiment][sweep]") {
  const auto summary = Json::parse(R"({"a": 1, "b": {"c": 2.5, "d": null, "e": "x, y"},
    "conditions": [{"label": "eta=1", "peak": 0.1, "bins": [{"n": 1}]}, {"label": "eta=0.6", "peak": 0.2}],
    "list": [3, 4], "flag": true})");
  CHECK(summary_value(summary, "a") == 1);
  CHECK(summary_value(summary, "b.c") == 2.5);
  CHECK(summary_value(summary, "conditions[eta=0.6].peak") == 0.2);
  CHECK(summary_value(summary, "conditions[0].bins[0].n") == 1);
  CHECK(summary_value(summary, "list[1]") == 4);
  CHECK(summary_value(summary, "b.zz").is_null());
  CHECK(summary_value(summary, "conditions[eta=2].peak").is_null());

  std::vector<SummaryStep> steps;
  std::string why;
  REQUIRE(parse_summary_path("fig3.curves[(a) 90 %].mean_error_m", steps, why));
  REQUIRE(steps.size() == 4);
  CHECK(steps[2].kind == SummaryStep::Kind::Label);
  CHECK(steps[2].text == "(a) 90 %");
  CHECK_FALSE(parse_summary_path("a..b", steps, why));
  CHECK_THAT(why, Contains("cannot read the summary path 'a..b': an empty key"));
  CHECK_FALSE(parse_summary_path("a[1", steps, why));
  CHECK_FALSE(parse_summary_path("a[1]b", steps, why));

  std::vector<std::string> names;
  for (const auto& [k, v] : flatten_summary(summary)) names.push_back(k);
  CHECK(names == std::vector<std::string>{"a", "b.c", "b.d", "b.e", "conditions[eta=1].peak", "conditions[eta=0.6].peak", "flag"});
}

TEST_CASE("lida sweep: one complete experiment per point, and sweep.csv holds their summary values",
          "[experiment][sweep]") {
  const std::string dir = fresh_dir("sweep-run");
  tiny_experiment(dir);
  const std::string file = dir + "/sweep.yaml";
  write_file(file, "name: mass\n"
                   "experiment: experiment.yaml\n"
                   "set: [protocol.params.movements=12]\n"
                   "grid:\n"
                   "  agent.modules.sms.params.believed_mass: [0.6, 0.9]\n"
                   "  protocol.params.units: [2, 3]\n"
                   "summary: [peak_bias_m, variance_plateau_m2, 'conditions[eta=1].trials', passed, checks.interior_peak_then_decline.detail]\n"
                   "plot: {x: agent.modules.sms.params.believed_mass, y: peak_bias_m}\n");
  SweepRequest req = request(file, dir + "/out");
  req.plots = false;
  const Run r = run_sweep_in_process(req);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(files_in(dir + "/out") == std::vector<std::string>{"checks.csv", "point-000", "point-001", "point-002", "point-003",
                                                           "sweep.csv", "sweep.yaml"});
  CHECK_THAT(r.out, Contains("point-001 (agent.modules.sms.params.believed_mass=0.6, protocol.params.units=3): 12/12 trials"));
  CHECK_THAT(r.out, Contains("sweep mass: 4/4 points\n"));

  const auto rows = parse_csv(read_file(dir + "/out/sweep.csv"));
  REQUIRE(rows.size() == 5);
  std::map<std::string, int> passes;  // wolpert1995's checks (each {passed, detail}): passes over the points
  CHECK(rows[0] == std::vector<std::string>{"point", "dir", kMass, "protocol.params.units", "peak_bias_m",
                                            "variance_plateau_m2", "conditions[eta=1].trials", "passed",
                                            "checks.interior_peak_then_decline.detail"});
  const std::vector<std::pair<std::string, std::string>> expected{{"0.6", "2"}, {"0.6", "3"}, {"0.9", "2"}, {"0.9", "3"}};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& row = rows[i + 1];
    INFO("point " << i);
    REQUIRE(row.size() >= 8);
    CHECK(row[0] == std::to_string(i));
    CHECK(row[1] == "point-00" + std::to_string(i));
    CHECK(row[2] == expected[i].first);
    CHECK(row[3] == expected[i].second);
    const std::string pdir = dir + "/out/" + row[1];
    CHECK(files_in(pdir) == kPointFiles);
    const auto summary = nlohmann::json::parse(read_file(pdir + "/summary.json"));
    check_field(row[4], summary["peak_bias_m"]);
    check_field(row[5], summary["variance_plateau_m2"]);
    check_field(row[6], summary["conditions"][0]["trials"]);
    check_field(row[7], summary["passed"]);
    CHECK(row[6] == "12");
    for (const auto& [name, c] : summary["checks"].items()) passes[name] += c["passed"].get<bool>() ? 1 : 0;
    // Each point is the experiment with the point's values.
    const std::string eff = read_file(pdir + "/effective_config.yaml");
    CHECK_THAT(eff, Contains("believed_mass: " + expected[i].first));
    CHECK_THAT(eff, Contains("units: " + expected[i].second));
    CHECK_THAT(eff, Contains("movements: 12"));
    CHECK_THAT(eff, Contains("seed: 3"));  // the experiment's seed at every point
  }
  // The detail text has commas: it is quoted, so the plain splitter sees more fields.
  CHECK_THAT(read_file(dir + "/out/sweep.csv"), Contains(",\"peak "));
  CHECK(rows[1][4] != rows[3][4]);  // the believed mass changes the bias

  // checks.csv: wolpert1995's three checks of the reference η, counted from the summaries.
  const auto checks = parse_csv(read_file(dir + "/out/checks.csv"));
  REQUIRE(checks.size() == 4);
  CHECK(checks[0] == std::vector<std::string>{"check", "points", "passed", "failed", "skipped", "pass_rate", "min_margin"});
  CHECK(passes.size() == 3);
  const std::vector<std::string> names{"overestimation", "interior_peak_then_decline", "variance_rises_then_levels_off"};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& row = checks[i + 1];
    INFO(names[i]);
    REQUIRE(row.size() == 7);
    CHECK(row[0] == names[i]);
    CHECK(row[1] == "4");
    CHECK(row[2] == std::to_string(passes[names[i]]));
    CHECK(row[3] == std::to_string(4 - passes[names[i]]));
    CHECK(row[4] == "0");
    CHECK(std::stod(row[5]) == passes[names[i]] / 4.0);
    CHECK(row[6].empty());  // no margins
    CHECK_THAT(r.out, Contains("checks: " + names[i] + " passed " + std::to_string(passes[names[i]]) + "/4\n"));
  }

  const std::string yaml = read_file(dir + "/out/sweep.yaml");
  CHECK_THAT(yaml, Contains("experiment: " + dir + "/experiment.yaml"));
  CHECK_THAT(yaml, Contains("dir: point-003"));
  CHECK_THAT(yaml, Contains("# sweep.png: python3 tools/plots/sweep.py <DIR> --x " + std::string(kMass) +
                            " --y peak_bias_m --by protocol.params.units"));
}

TEST_CASE("without a summary list sweep.csv has every scalar of summary.json", "[experiment][sweep]") {
  const std::string dir = fresh_dir("sweep-all");
  tiny_experiment(dir);
  write_file(dir + "/s.yaml", "experiment: experiment.yaml\n"
                              "points: [{agent.world.params.sensor_noise: 0.01}, {agent.world.params.sensor_noise: 0.04}]\n");
  const Run r = run_sweep_in_process(request(dir + "/s.yaml", dir + "/out"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto rows = parse_csv(read_file(dir + "/out/sweep.csv"));
  REQUIRE(rows.size() == 3);
  const auto& h = rows[0];
  auto has = [&](const std::string& c) { return std::find(h.begin(), h.end(), c) != h.end(); };
  CHECK(h[2] == "agent.world.params.sensor_noise");
  CHECK(h[3] == "protocol");
  CHECK(has("peak_bias_m"));
  CHECK(has("checks.overestimation.passed"));
  CHECK(has("conditions[eta=1].peak_bias_m"));
  CHECK(has("conditions[eta=1].checks.variance_rises_then_levels_off.passed"));
  CHECK_FALSE(has("conditions[eta=1].label"));
  for (const auto& c : h) CHECK(c.find("bins") == std::string::npos);
  CHECK(files_in(dir + "/out") == std::vector<std::string>{"checks.csv", "point-000", "point-001", "sweep.csv", "sweep.yaml"});
}

TEST_CASE("sweep checks.csv counts each check's passes, failures and skips over the points, with the smallest margin",
          "[experiment][sweep][checks]") {
  const std::string dir = fresh_dir("sweep-checks");
  write_check_experiment(dir);
  write_file(dir + "/s.yaml", "experiment: checks.yaml\n"
                              "points:\n"
                              "  - {protocol.params.checks: [a pass 0.5, b fail -0.25, c skipped]}\n"
                              "  - {protocol.params.checks: [a fail -0.125, c skipped, d true]}\n"
                              "  - {protocol.params.checks: [b pass 2, a pass, d word.fail, e null]}\n"
                              "  - {protocol.params.checks: []}\n");
  Registry reg = check_registry();
  const Run r = run_sweep_in_process(request(dir + "/s.yaml", dir + "/out"), reg);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(files_in(dir + "/out") ==
        std::vector<std::string>{"checks.csv", "point-000", "point-001", "point-002", "point-003", "sweep.csv", "sweep.yaml"});
  // By hand: a is in points 0-2 (pass 0.5, fail -0.125, pass without a margin); b in 0 and 2
  // (fail -0.25, pass 2); c skipped twice (no pass rate, no margin); d true and "fail"; e a
  // `passed: null` (skipped). Point 3 has no check; `entries` (a number) is not one.
  CHECK(read_file(dir + "/out/checks.csv") == "check,points,passed,failed,skipped,pass_rate,min_margin\n"
                                              "a,3,2,1,0,0.6666666666666666,-0.125\n"
                                              "b,2,1,1,0,0.5,-0.25\n"
                                              "c,2,0,0,2,,\n"
                                              "d,2,1,1,0,0.5,\n"
                                              "e,1,0,0,1,,\n");
  CHECK(std::stod("0.6666666666666666") == 2.0 / 3.0);
  CHECK_THAT(r.out, Contains("checks: a passed 2/3 (min margin -0.125)\n"
                             "checks: b passed 1/2 (min margin -0.25)\n"
                             "checks: c passed 0/0 (2 skipped)\n"
                             "checks: d passed 1/2\n"
                             "checks: e passed 0/0 (1 skipped)\n"));
  CHECK_THAT(r.out, Contains("  " + dir + "/out/checks.csv\n"));
  // The summaries' checks are also columns of sweep.csv, as any other summary value.
  CHECK_THAT(read_file(dir + "/out/sweep.csv"), Contains("checks.a.status"));

  // The same through the functions: the margin's three significant digits, a check that only
  // some points have.
  std::vector<CheckTally> tallies;
  CHECK(tally_checks(Json::parse(R"({"checks": {"x": {"status": "fail", "margin": -0.0041234}, "n": 2}})"), tallies));
  CHECK_FALSE(tally_checks(Json::parse(R"({"checks": {"n": 2, "s": "text"}, "passed": false})"), tallies));
  CHECK_FALSE(tally_checks(Json::parse(R"({"passed": true})"), tallies));
  CHECK(tally_checks(Json::parse(R"({"checks": {"y": "pass", "x": {"status": "pass", "margin": 1e-05}}})"), tallies));
  REQUIRE(tallies.size() == 2);
  CHECK(check_line(tallies[0]) == "x passed 1/2 (min margin -0.00412)");
  CHECK(check_line(tallies[1]) == "y passed 1/1");
  const std::vector<Json> rows = check_rows(tallies);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["points"] == 2);
  CHECK(rows[0]["pass_rate"] == 0.5);
  CHECK(rows[1]["min_margin"].is_null());

  // Without checks in any summary: no checks.csv and no checks line.
  write_file(dir + "/none.yaml", "experiment: checks.yaml\n"
                                 "grid: {seed: [1, 2]}\n");
  const Run r2 = run_sweep_in_process(request(dir + "/none.yaml", dir + "/none"), reg);
  INFO(r2.err);
  REQUIRE(r2.code == 0);
  CHECK(files_in(dir + "/none") == std::vector<std::string>{"point-000", "point-001", "sweep.csv", "sweep.yaml"});
  CHECK(r2.out.find("checks:") == std::string::npos);
}

TEST_CASE("a sweep gives the same bytes for any --threads", "[experiment][sweep][determinism]") {
  const std::string dir = fresh_dir("sweep-threads");
  write_experiment(dir, "movements: 12, units: 4, etas: [1.0, 0.6], max_duration_s: 0.5");
  write_file(dir + "/s.yaml", "experiment: experiment.yaml\n"
                              "grid: {agent.modules.sms.params.believed_mass: [0.5, 0.8, 1.0]}\n"
                              "summary: [peak_bias_m, 'conditions[eta=0.6].peak_bias_m']\n");
  for (unsigned t : {1u, 2u}) {
    SweepRequest req = request(dir + "/s.yaml", dir + "/t" + std::to_string(t), t);
    req.plots = false;
    const Run r = run_sweep_in_process(req);
    INFO(r.err);
    REQUIRE(r.code == 0);
  }
  for (const std::string f : {"sweep.csv", "checks.csv", "sweep.yaml", "point-000/trials.csv", "point-001/summary.json",
                              "point-002/bias_variance_by_eta.csv", "point-002/effective_config.yaml"}) {
    INFO(f);
    const std::string a = read_file(dir + "/t1/" + f);
    CHECK(a.size() > 20);
    CHECK(a == read_file(dir + "/t2/" + f));
  }
  CHECK(parse_csv(read_file(dir + "/t1/sweep.csv")).size() == 4);
}

TEST_CASE("sweep --overwrite: a user's file in a point directory is named as not lida's and nothing is removed",
          "[experiment][sweep][output_dir]") {
  const std::string dir = fresh_dir("sweep-foreign");
  tiny_experiment(dir);
  write_file(dir + "/s.yaml", "experiment: experiment.yaml\n"
                              "grid: {seed: [1, 2]}\n"
                              "summary: [peak_bias_m]\n");
  SweepRequest req = request(dir + "/s.yaml", dir + "/out");
  req.plots = false;
  REQUIRE(run_sweep_in_process(req).code == 0);
  const std::string notes = "point 1 is the odd one\n";
  write_file(dir + "/out/point-001/notes.md", notes);
  const std::string csv = read_file(dir + "/out/sweep.csv");

  req.overwrite = true;
  const Run r = run_sweep_in_process(req);
  CHECK(r.code == 2);
  CHECK(r.err == "lida: configuration error:\n  --out " + dir + "/out" +
                     ": --overwrite removes only lida's own files, and this directory also holds files that are not "
                     "lida's: point-001/notes.md; nothing was removed: move them away or choose another directory\n");
  CHECK(read_file(dir + "/out/point-001/notes.md") == notes);
  CHECK(read_file(dir + "/out/sweep.csv") == csv);
  CHECK(files_in(dir + "/out/point-001") == std::vector<std::string>{"bias_variance.csv", "bias_variance_by_eta.csv",
                                                                     "effective_config.yaml", "notes.md", "report.md",
                                                                     "summary.json", "trials.csv"});

  std::filesystem::remove(dir + "/out/point-001/notes.md");
  const Run again = run_sweep_in_process(req);
  INFO(again.err);
  CHECK(again.code == 0);
  CHECK(files_in(dir + "/out/point-001") == kPointFiles);
}

TEST_CASE("sweep file errors name the file, line and column, all at once", "[experiment][sweep][config]") {
  const std::string dir = fresh_dir("sweep-errors");
  tiny_experiment(dir);
  const std::string file = dir + "/bad.yaml";
  write_file(file, "experiment: experiment.yaml\n"
                   "sumary: [peak_bias_m]\n"
                   "set: [protocol.params.units=2, nonsense]\n"
                   "grid:\n"
                   "  protocol.params.units: [1, 2]\n"
                   "  agent.modules.sms.params.eta: []\n"
                   "plot: {x: protocol.params.unit, y: peak_bias_m, z: 1}\n");
  Run r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("lida: configuration errors:"));
  CHECK_THAT(r.err, Contains(file + ":2:1: sumary: unknown key 'sumary' (did you mean 'summary'?)"));
  CHECK_THAT(r.err, Contains(file + ":3:32: set[1]: expected key.path=value"));
  CHECK_THAT(r.err, Contains(file + ":6:33: grid.agent.modules.sms.params.eta: no values (an empty list)"));
  CHECK_THAT(r.err, Contains(file + ":3:7: set[0]: 'protocol.params.units' is also swept (grid)"));
  CHECK_THAT(r.err, Contains(file + ":7:49: plot.z: unknown key 'z'"));
  CHECK_FALSE(exists(dir + "/out"));

  // A missing experiment file, and grid and points together.
  write_file(file, "experiment: nowhere.yaml\ngrid: {seed: [1, 2]}\npoints: [{seed: 3}]\n");
  r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":1:13: experiment: cannot read the experiment file '" + dir + "/nowhere.yaml'"));
  CHECK_THAT(r.err, Contains(file + ":3:9: points: give either 'grid' (a cartesian product) or 'points' (a list), not both"));

  // The sweep file itself missing.
  r = run_sweep_in_process(request(dir + "/none.yaml", dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("none.yaml: cannot read the file"));
  CHECK_FALSE(exists(dir + "/out"));
}

TEST_CASE("a bad value in one point is reported before any point runs", "[experiment][sweep][config]") {
  const std::string dir = fresh_dir("sweep-badpoint");
  tiny_experiment(dir);
  const std::string file = dir + "/s.yaml";
  write_file(file, "experiment: experiment.yaml\n"
                   "grid:\n"
                   "  agent.modules.sms.params.believed_mass: [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, -2]\n");
  Run r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":3:79: grid.agent.modules.sms.params.believed_mass[7]: modules[0].params.believed_mass: "
                             "expected a number in [0.001, 1000], got -2 (point 7: agent.modules.sms.params.believed_mass=-2)"));
  CHECK_FALSE(exists(dir + "/out"));

  // A combination that only fails together (units must divide movements).
  write_file(file, "experiment: experiment.yaml\n"
                   "grid:\n"
                   "  protocol.params.movements: [8, 9]\n"
                   "  protocol.params.units: [2, 4]\n");
  r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":4:27: grid.protocol.params.units[0]: protocol.params.units: movements (9) must be a "
                             "multiple of units (2) (point 2: protocol.params.movements=9, protocol.params.units=2)"));
  CHECK_THAT(r.err, Contains("movements (9) must be a multiple of units (4) (point 3: "));
  CHECK(r.err.find("point 0") == std::string::npos);
  CHECK_FALSE(exists(dir + "/out"));

  // Problems every point shares are said once; one value's problem names the points it is in.
  write_file(file, "experiment: experiment.yaml\n"
                   "set: [protocol.params.max_duration_s=abc]\n"
                   "grid:\n"
                   "  seed: [1, 2]\n"
                   "  protocol.params.movments: [1]\n");
  r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":5:30: grid.protocol.params.movments[0]: protocol.params.movments: unknown key 'movments' "
                             "(did you mean 'movements'?)\n"));
  CHECK_THAT(r.err, Contains(file + ":2:7: set[0]: protocol.params.max_duration_s: expected a number"));
  const std::size_t first = r.err.find("max_duration_s: expected a number");
  CHECK(r.err.find("max_duration_s: expected a number", first + 1) == std::string::npos);
  write_file(file, "experiment: experiment.yaml\n"
                   "grid:\n"
                   "  agent.modules.sms.params.believed_mass: [0.5, -1]\n"
                   "  seed: [1, 2]\n");
  r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("expected a number in [0.001, 1000], got -1 (points 2, 3)"));
  CHECK_FALSE(exists(dir + "/out"));

  // A misspelt key of the experiment or the agent file points at the sweep file too.
  write_file(file, "experiment: experiment.yaml\n"
                   "grid: {protocl.params.movements: [8], agent.modulez.sms.params.eta: [1]}\n");
  r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":2:35: grid.protocl.params.movements[0]: protocl: unknown key 'protocl' "
                             "(did you mean 'protocol'?)"));
  write_file(file, "experiment: experiment.yaml\ngrid: {agent.modulez.sms.params.eta: [1]}\n");
  r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":2:39: grid.agent.modulez.sms.params.eta[0]: modulez: unknown key 'modulez' "
                             "(did you mean 'modules'?)"));
  CHECK_FALSE(exists(dir + "/out"));

  // The command line's overrides must not fight the grid.
  write_file(file, "experiment: experiment.yaml\ngrid: {seed: [1, 2]}\n");
  SweepRequest req = request(file, dir + "/out");
  req.sets = {"seed=5"};
  r = run_sweep_in_process(req);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--set[0] seed=5: seed: 'seed' is swept by " + file));
  CHECK_FALSE(exists(dir + "/out"));
}

TEST_CASE("an unknown summary path is an error before anything runs", "[experiment][sweep][config]") {
  const std::string dir = fresh_dir("sweep-summary");
  tiny_experiment(dir);
  const std::string file = dir + "/s.yaml";
  write_file(file, "experiment: experiment.yaml\n"
                   "grid: {seed: [1, 2]}\n"
                   "summary: [peak_bias_mm, checks.overestimation, 'conditions[eta=1].peak_bias_m', 'conditions[eta=1].peek']\n"
                   "plot: {y: checks.nothing.passed}\n");
  const Run r = run_sweep_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":3:11: summary[0]: unknown summary path 'peak_bias_mm': summary.json has no key "
                             "'peak_bias_mm' (did you mean 'peak_bias_m'?)"));
  CHECK_THAT(r.err, Contains(file + ":3:25: summary[1]: 'checks.overestimation' is a map in summary.json, not a value: "
                             "name one of its keys (passed, detail)"));
  CHECK_THAT(r.err, Contains("summary[3]: unknown summary path 'conditions[eta=1].peek': 'conditions[eta=1]' has no key 'peek'"));
  CHECK(r.err.find("summary[2]") == std::string::npos);
  CHECK_THAT(r.err, Contains(file + ":4:11: plot.y: unknown summary path 'checks.nothing.passed'"));
  CHECK_FALSE(exists(dir + "/out"));
}

TEST_CASE("a stopped sweep keeps the completed points and exits 130", "[experiment][sweep][interrupt]") {
  const std::string dir = fresh_dir("sweep-stop");
  write_experiment(dir, "movements: 16, units: 1, etas: [1.0], max_duration_s: 0.5");
  const std::string file = dir + "/s.yaml";
  write_file(file, "experiment: experiment.yaml\n"
                   "grid: {agent.modules.sms.params.slow_us: [0, 4000, 0]}\n"
                   "summary: [peak_bias_m]\n");
  std::atomic<bool> stop{false};
  SweepRequest req = request(file, dir + "/out");
  req.stop = &stop;
  req.plots = false;
  // Stop once the first point is in sweep.csv, while the slow second one runs.
  std::thread watcher([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (read_file(dir + "/out/sweep.csv").find("point-000") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  const Run r = run_sweep_in_process(req);
  watcher.join();
  INFO(r.err);
  CHECK(r.code == 130);
  CHECK_THAT(r.out, Contains("point-001 (agent.modules.sms.params.slow_us=4000): interrupted after "));
  CHECK_THAT(r.out, Contains("sweep s: 1/3 points (interrupted: the completed points are kept)"));
  const auto rows = parse_csv(read_file(dir + "/out/sweep.csv"));
  REQUIRE(rows.size() == 2);
  CHECK(rows[1][1] == "point-000");
  CHECK(files_in(dir + "/out") == std::vector<std::string>{"checks.csv", "point-000", "point-001", "sweep.csv", "sweep.yaml"});
  CHECK_THAT(read_file(dir + "/out/point-001/summary.json"), Contains("\"interrupted\": true"));
  // checks.csv counts the completed point only.
  const auto checks = parse_csv(read_file(dir + "/out/checks.csv"));
  REQUIRE(checks.size() == 4);
  for (std::size_t i = 1; i < checks.size(); ++i) CHECK(checks[i][1] == "1");

  // Stopped before the first point: the header alone.
  stop = true;
  SweepRequest req2 = request(file, dir + "/out3");
  req2.stop = &stop;
  const Run r3 = run_sweep_in_process(req2);
  CHECK(r3.code == 130);
  CHECK(read_file(dir + "/out3/sweep.csv") == "point,dir,agent.modules.sms.params.slow_us,peak_bias_m\n");
  CHECK(files_in(dir + "/out3") == std::vector<std::string>{"sweep.csv", "sweep.yaml"});
}

TEST_CASE("a point that fails while running exits 1 and names the point, sweep.csv keeps the points before it",
          "[experiment][sweep][errors]") {
  const std::string dir = fresh_dir("sweep-fail");
  tiny_experiment(dir);
  write_file(dir + "/s.yaml", "experiment: experiment.yaml\n"
                              "grid: {agent.modules.sms.params.nan_at_tick: [0, 3]}\n"
                              "summary: [peak_bias_m]\n");
  const Run r = run_sweep_in_process(request(dir + "/s.yaml", dir + "/out"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("lida: error: point-001 (agent.modules.sms.params.nan_at_tick=3): condition 'eta=1', unit "));
  CHECK_THAT(r.err, Contains("the force command is not finite"));
  const auto rows = parse_csv(read_file(dir + "/out/sweep.csv"));
  REQUIRE(rows.size() == 2);
  CHECK(rows[1][1] == "point-000");
}

TEST_CASE("lida sweep on the command line: exit codes, plots and their warnings", "[experiment][sweep][cli]") {
  const std::string dir = fresh_dir("sweep-cli");
  tiny_experiment(dir);
  write_file(dir + "/s.yaml", "name: cli\n"
                              "experiment: experiment.yaml\n"
                              "grid: {agent.modules.sms.params.believed_mass: [0.6, 0.9]}\n"
                              "summary: [peak_bias_m, passed]\n");
  write_file(dir + "/bad.yaml", "experiment: experiment.yaml\ngrid: {agent.modules.sms.params.believed_mas: [0.6]}\n");

  Run r = run_sweep_cli("'" + dir + "/bad.yaml' --out '" + dir + "/bad'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("unknown key 'believed_mas' (did you mean 'believed_mass'?)"));
  CHECK_FALSE(exists(dir + "/bad"));
  r = run_sweep_cli("'" + dir + "/s.yaml'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--out is required"));
  r = run_sweep_cli("'" + dir + "/s.yaml' --out x --threads 0");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, StartsWith("--threads: expected an integer from 1 to 1024, got 0\n"));
  r = run_sweep_cli("'" + dir + "/s.yaml' --out ''");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, StartsWith("--out: expected a path, got an empty string\n"));
  r = run_sweep_cli("'" + dir + "/s.yaml' --out x --seed 99999999999999999999");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, StartsWith("--seed: expected an integer from 0 to 9223372036854775807, got 99999999999999999999\n"));
  if (!lida::mpi_built()) {  // with MPI, --mpi is a run of one rank (tests/mpi)
    r = run_sweep_cli("'" + dir + "/s.yaml' --out '" + dir + "/mpi' --mpi");
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("--mpi: this lida was built without MPI"));
    CHECK_FALSE(exists(dir + "/mpi"));
  }

  // No Python: a warning, the data kept, exit 0.
  r = run_sweep_cli("'" + dir + "/s.yaml' --out '" + dir + "/nopy' --threads 2 --progress lines",
                    "LIDA_PYTHON=/nonexistent/python3");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Contains("sweep cli: 2 points of " + dir + "/experiment.yaml, output in " + dir + "/nopy"));
  CHECK_THAT(r.err, Contains("sweep cli: point 2/2: point-001 (agent.modules.sms.params.believed_mass=0.9)"));
  CHECK_THAT(r.err, Contains("finished: 8/8 trials"));
  CHECK_THAT(r.err, Contains("lida: warning: no Python interpreter at /nonexistent/python3, so sweep.png was not drawn"));
  CHECK(files_in(dir + "/nopy") == std::vector<std::string>{"checks.csv", "point-000", "point-001", "sweep.csv", "sweep.yaml"});
  CHECK_THAT(r.out, Contains("sweep cli: 2/2 points\n"));
  CHECK_THAT(r.out, Contains("\nchecks: overestimation passed "));

  if (!python_has_matplotlib()) {
    WARN("/usr/bin/python3 cannot import matplotlib: sweep.png is not checked");
    return;
  }
  r = run_sweep_cli("'" + dir + "/s.yaml' --out '" + dir + "/plots' --set protocol.params.max_duration_s=0.4");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("warning") == std::string::npos);
  const std::string png = read_file(dir + "/plots/sweep.png");
  REQUIRE(png.size() > 1000);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  CHECK_THAT(r.out, Contains(dir + "/plots/sweep.png"));
  for (const auto& f : files_in(dir + "/plots")) CHECK(f.find(".part") == std::string::npos);
  CHECK_THAT(read_file(dir + "/plots/point-000/effective_config.yaml"), Contains("max_duration_s: 0.4"));
}
