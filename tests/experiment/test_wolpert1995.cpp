#include <catch2/catch.hpp>

#include <lida/config.hpp>
#include <lida/protocols/wolpert1995.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace lida;
using namespace lida::test;
using namespace lida::wolpert1995;

namespace {

class MemoryDir final : public OutputDir {
 public:
  std::string path(const std::string& name) const override { return "mem/" + name; }
  void write_text(const std::string& name, const std::string& text) override { files[name] = text; }
  void write_csv(const std::string& name, const std::vector<std::string>& columns, const std::vector<Json>& rows) override {
    files[name] = csv_text(name, columns, rows);
  }
  void write_json(const std::string& name, const Json& value) override { files[name] = value.dump(2) + "\n"; }
  std::map<std::string, std::string> files;
};

Wolpert1995Protocol configured(const std::string& yaml) {
  Diagnostics diag;
  const Params p = validate_params(YAML::Load(yaml), Wolpert1995Protocol::manifest(), "e.yaml", "protocol.params", diag);
  Wolpert1995Protocol proto;
  proto.configure(p, diag);
  INFO(diag.format());
  REQUIRE(diag.empty());
  return proto;
}

Json trial(const std::string& label, double eta, double duration, double error) {
  return Json{{"condition", label}, {"eta", eta},      {"unit", 0},           {"trial", 0},
              {"ticks", 1},        {"duration_s", duration}, {"estimate_tick", 1}, {"estimated_m", error},
              {"actual_m", 0.0},   {"error_m", error}, {"eta_reported", nullptr}};
}

constexpr double kU = 1.0 / 1024.0;  // errors in binary-exact steps, so the statistics are exact

}  // namespace

TEST_CASE("bin_errors: bins closed on the right, mean and unbiased variance", "[experiment][wolpert]") {
  const auto bins = bin_errors({{0.2, 1 * kU}, {0.5, 3 * kU}, {0.7, 2 * kU}, {1.0, 4 * kU}, {0.9, 6 * kU}, {1.3, 1.0}},
                               1.25, 0.5);
  REQUIRE(bins.size() == 3);
  CHECK(bins[0].start_s == 0.0);
  CHECK(bins[0].end_s == 0.5);
  CHECK(bins[2].end_s == 1.25);  // the last bin ends at the maximum
  CHECK(bins[0].n == 2);         // 0.2 and 0.5 (the upper edge belongs to the bin)
  CHECK(bins[0].mean_bias_m == 2 * kU);
  CHECK(bins[0].var_m2 == 2 * kU * kU);  // ((−1)² + 1²) / (2 − 1)
  CHECK(bins[1].n == 3);
  CHECK(bins[1].mean_bias_m == 4 * kU);
  CHECK(bins[1].var_m2 == 4 * kU * kU);  // (2² + 0 + 2²) / (3 − 1)
  CHECK(bins[2].n == 1);                 // 1.3 s lies beyond the maximum: the last bin
  CHECK(bins[2].mean_bias_m == 1.0);
  CHECK(bins[2].var_m2 == 0.0);          // n < 2
  CHECK(bins[1].centre_s() == 0.75);
}

TEST_CASE("write_outputs: bias_variance.csv for η = 1, all η in bias_variance_by_eta.csv, summary", "[experiment][wolpert]") {
  Wolpert1995Protocol p = configured("{max_duration_s: 1.0, bin_width_s: 0.5, etas: [1.0, 0.5], movements: 5, units: 1}");
  const auto conds = p.conditions();
  REQUIRE(conds.size() == 2);
  CHECK(conds[0].first == "eta=1");
  CHECK(conds[0].second == std::vector<std::string>{"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1"});
  CHECK(conds[1].second.back() == "modules.sms.params.eta=0.5");

  ExperimentData data;
  data.condition_labels = {"eta=1", "eta=0.5"};
  data.tables["trials"] = {trial("eta=1", 1.0, 0.2, 1 * kU), trial("eta=1", 1.0, 0.5, 3 * kU),
                           trial("eta=1", 1.0, 0.7, 2 * kU), trial("eta=1", 1.0, 1.0, 4 * kU),
                           trial("eta=1", 1.0, 0.9, 6 * kU), trial("eta=0.5", 0.5, 0.3, -kU)};
  MemoryDir out;
  const Json brief = p.write_outputs(data, out);
  CHECK(out.files.at("bias_variance.csv") ==
        "duration_s,mean_bias_m,var_m2,n\n"
        "0.25,0.001953125," + format_number(2 * kU * kU) + ",2\n"
        "0.75,0.00390625," + format_number(4 * kU * kU) + ",3\n");
  CHECK(out.files.at("bias_variance_by_eta.csv") ==
        "eta,duration_s,mean_bias_m,var_m2,n\n"
        "1,0.25,0.001953125," + format_number(2 * kU * kU) + ",2\n"
        "1,0.75,0.00390625," + format_number(4 * kU * kU) + ",3\n"
        "0.5,0.25,-0.0009765625,0,1\n");
  CHECK(parse_csv(out.files.at("trials.csv")).size() == 7);

  const Json summary = Json::parse(out.files.at("summary.json"));
  CHECK(summary["trials"] == 6);
  CHECK(summary["peak_bias_m"] == 4 * kU);
  CHECK(summary["peak_bias_duration_s"] == 0.75);
  CHECK(summary["checks"]["overestimation"]["passed"] == true);
  CHECK(summary["checks"]["interior_peak_then_decline"]["passed"] == false);  // the peak is the last bin
  CHECK(summary["conditions"][1]["checks"]["overestimation"]["passed"] == false);
  // A smaller η should give the larger bias; here η = 0.5 has −1 unit against 4 at η = 1.
  CHECK(summary["peak_bias_decreases_with_eta"]["passed"] == false);
  CHECK(brief["checks"]["overestimation"] == "pass");
  CHECK(brief["passed"] == false);

  const std::string report = out.files.at("report.md");
  CHECK_THAT(report, StartsWith("# Wolpert, Ghahramani & Jordan (1995): position estimates after movements in the dark\n\n"
                                "6 movements (eta=1: 5, eta=0.5: 1), 1 unit per η.\n\n"
                                "**Result: not passed** (the three checks of η = 1; `peak_bias_decreases_with_eta`: fail)."
                                "\n\n**Reduced counts** (5 movements per η; the full protocol: 2400): the bins hold fewer "
                                "movements, so the bias and variance curves and their checks are noisier.\n\n"));
  CHECK_THAT(report, Contains("\n| `overestimation` | 1 | mean bias > 0 in all 2 bins | 1.95 mm | pass |\n"));
  CHECK_THAT(report, Contains("\n| `peak_bias_decreases_with_eta` | all | peak bias by η: 0.5 → -0.98 mm; 1 → 3.91 mm | "
                              "-4.88 mm smallest drop | fail |\n"));
  CHECK_THAT(report, Contains("\n| 0.5 | 1 | -0.98 mm | 0.25 s | -0.98 mm | - | not passed |\n"));
}

TEST_CASE("peak_bias_decreases_with_eta: strictly falling peaks in η order, two conditions needed",
          "[experiment][wolpert]") {
  const Check falls = peak_bias_decreases_with_eta({{1.4, 2 * kU}, {0.6, 5 * kU}, {1.0, 4 * kU}});
  CHECK(falls.passed);
  CHECK(falls.detail == "peak bias by η: 0.6 → 4.88 mm; 1 → 3.91 mm; 1.4 → 1.95 mm");
  CHECK(falls.margin == "0.98 mm smallest drop");
  const Check equal = peak_bias_decreases_with_eta({{0.6, 4 * kU}, {1.0, 4 * kU}});
  CHECK_FALSE(equal.passed);
  CHECK(equal.margin == "0.00 mm smallest drop");
  const Check one = peak_bias_decreases_with_eta({{1.0, 4 * kU}});
  CHECK_FALSE(one.passed);
  CHECK(one.detail == "needs two conditions with data");
  CHECK(one.margin == "-");
}

TEST_CASE("configure: an η listed many times gives one line, not one per pair", "[experiment][wolpert]") {
  std::string etas = "1.0";
  for (int i = 1; i < 1000; ++i) etas += ", 1.0";
  Diagnostics diag;
  const Params p = validate_params(YAML::Load("{etas: [" + etas + ", 0.6, 0.6]}"), Wolpert1995Protocol::manifest(),
                                   "e.yaml", "protocol.params", diag);
  REQUIRE(diag.empty());
  Wolpert1995Protocol proto;
  proto.configure(p, diag);
  CHECK(diag.format() == "e.yaml:1:8: protocol.params.etas: η = 1 is listed twice\n"
                         "e.yaml:1:8: protocol.params.etas: η = 0.6 is listed twice\n");
}

TEST_CASE("analyse: the three shape checks pass and fail as specified", "[experiment][wolpert]") {
  // A hump peaking at 1 s that declines to a third; a variance that rises and levels off.
  const std::vector<double> bias{1, 5, 9, 11, 12, 10, 8, 7, 6, 5, 4.5, 4};
  const std::vector<double> var{0.5, 2, 2.5, 3, 3.5, 3.8, 4, 4.1, 4, 4.2, 3.9, 4.1};
  std::vector<Bin> bins;
  for (std::size_t i = 0; i < bias.size(); ++i)
    bins.push_back(Bin{0.25 * static_cast<double>(i), 0.25 * static_cast<double>(i + 1), 100, bias[i] * 1e-3, var[i] * 1e-6});
  Shape s = analyse(bins, CheckSettings{});
  CHECK(s.overestimation.passed);
  CHECK(s.interior_peak.passed);
  CHECK(s.variance_levels_off.passed);
  CHECK(s.peak == 4u);
  CHECK(s.peak_duration_s == 1.125);
  CHECK(s.plateau_var_m2.value() == Approx((4 + 4.1 + 4 + 4.2 + 3.9 + 4.1) / 6 * 1e-6));
  CHECK(s.passed());

  auto modified = bins;
  modified[11].mean_bias_m = 9e-3;  // no decline below 0.6 × peak
  CHECK_FALSE(analyse(modified, CheckSettings{}).interior_peak.passed);
  modified = bins;
  modified[0].mean_bias_m = -1e-3;
  CHECK_FALSE(analyse(modified, CheckSettings{}).overestimation.passed);
  modified = bins;
  modified[10].var_m2 = 8e-6;  // no plateau
  CHECK_FALSE(analyse(modified, CheckSettings{}).variance_levels_off.passed);
  modified = bins;
  modified[0].var_m2 = 3.5e-6;  // no rise
  CHECK_FALSE(analyse(modified, CheckSettings{}).variance_levels_off.passed);
  CHECK_FALSE(analyse({}, CheckSettings{}).passed());
}

TEST_CASE("the Wolpert experiment with a wrong-mass estimator: overestimation, a peak near 1 s, a variance plateau",
          "[experiment][wolpert][slow]") {
  const std::string dir = fresh_dir("wolpert");
  const std::string file = write_experiment(dir, "");
  ExperimentRequest req;
  req.file = file;
  req.out_dir = dir + "/out";
  req.threads = 2;
  req.progress = ProgressMode::kNone;
  const Run r = run_in_process(req);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const Json summary = Json::parse(read_file(dir + "/out/summary.json"));
  INFO(summary.dump(2));
  CHECK(summary["trials"] == 7200);
  CHECK(summary["checks"]["overestimation"]["passed"] == true);
  CHECK(summary["checks"]["interior_peak_then_decline"]["passed"] == true);
  CHECK(summary["checks"]["variance_rises_then_levels_off"]["passed"] == true);
  CHECK(summary["peak_bias_decreases_with_eta"]["passed"] == true);
  CHECK(summary["passed"] == true);
  CHECK(summary["peak_bias_m"].get<double>() > 0.005);
  CHECK(summary["peak_bias_m"].get<double>() < 0.02);
  CHECK_THAT(r.out, Contains("passed: true"));
  const auto bv = parse_csv(read_file(dir + "/out/bias_variance.csv"));
  CHECK(bv.size() == 13);  // header + 12 bins of 0.25 s
}
