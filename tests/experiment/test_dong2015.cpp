#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include <lida/config.hpp>
#include <lida/protocols/dong2015.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;
using namespace lida;
using namespace lida::test;
using namespace lida::dong2015;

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

// Validates and configures; the diagnostics of both steps end up in `diag`.
Dong2015Protocol configure_with(const std::string& yaml, Diagnostics& diag) {
  const Params p = validate_params(YAML::Load(yaml), Dong2015Protocol::manifest(), "e.yaml", "protocol.params", diag);
  Dong2015Protocol proto;
  if (diag.empty()) proto.configure(p, diag);
  return proto;
}

Dong2015Protocol configured(const std::string& yaml = "{}") {
  Diagnostics diag;
  Dong2015Protocol proto = configure_with(yaml, diag);
  INFO(diag.format());
  REQUIRE(diag.empty());
  return proto;
}

std::string errors_of(const std::string& yaml) {
  Diagnostics diag;
  configure_with(yaml, diag);
  return diag.format();
}

Json exp1_trial(std::int64_t duration, double error, std::size_t block = 0) {
  return Json{{"experiment", "exp1"}, {"switch_rate", nullptr}, {"sequence", block}, {"trial", 0},
              {"object_mass_kg", 0.3}, {"duration_ticks", duration}, {"eta", 1.0}, {"n", nullptr},
              {"s", nullptr},          {"estimated_m", error},       {"actual_m", 0.0}, {"error_m", error}};
}

Json exp2_trial(double rate, std::size_t sequence, std::size_t trial, double error) {
  return Json{{"experiment", "exp2"}, {"switch_rate", rate}, {"sequence", sequence}, {"trial", trial},
              {"object_mass_kg", 0.3},  {"duration_ticks", 65}, {"eta", 1.0},       {"n", 3},
              {"s", 1},                 {"estimated_m", error}, {"actual_m", 0.0},  {"error_m", error}};
}

Json probe_row(double rate, std::size_t sequence, std::int64_t tick, double error, Json eta) {
  return Json{{"experiment", "exp2"}, {"switch_rate", rate}, {"sequence", sequence}, {"tick", tick},
              {"estimated_m", error},  {"actual_m", 0.0},     {"error_m", error},       {"eta", eta}};
}

constexpr double kU = 1.0 / 1024.0;  // binary-exact steps, so means are exact

// A Fig. 2-like hump: rises to 10 mm at t = 23, then falls to 4 mm at t = 65.
double hump2(std::int64_t d) {
  return d <= 23 ? 0.01 * static_cast<double>(d) / 23.0 : 0.01 * (1.0 - 0.6 * static_cast<double>(d - 23) / 42.0);
}

std::vector<Fig2Row> fig2_rows(double (*f)(std::int64_t)) {
  std::vector<Fig2Row> rows;
  for (std::int64_t d = 6; d <= 65; ++d) rows.push_back(Fig2Row{d, Stat{40, f(d), 0.001}});
  return rows;
}

// The probe curves of the five default rates as in Fig. 3: (a) rises to 8 mm, the others peak at
// t = 20 with peaks 4, 3, 2, 1 mm and fall to half of it; η from 0.55 to 1.45.
std::vector<Json> fig3_probe() {
  const std::vector<double> rates{0.9, 0.7, 0.5, 0.3, 0.1};
  std::vector<Json> rows;
  for (std::size_t k = 0; k < rates.size(); ++k) {
    const double eta = 0.55 + 0.225 * static_cast<double>(k);
    for (std::size_t seq = 0; seq < 2; ++seq)
      for (std::int64_t t = 6; t <= 65; ++t) {
        const double x = static_cast<double>(t);
        double e = 0.0;
        if (k == 0) {
          e = 0.008 * x / 65.0;
        } else {
          const double peak = 0.001 * static_cast<double>(5 - k);
          e = t <= 20 ? peak * x / 20.0 : peak * (1.0 - 0.5 * (x - 20.0) / 45.0);
        }
        rows.push_back(probe_row(rates[k], seq, t, e + (seq == 0 ? -1e-4 : 1e-4), eta));
      }
  }
  return rows;
}

Curve curve(double rate, const std::string& label, double peak, double mean, double final_error, std::int64_t peak_tick,
            std::optional<double> eta) {
  Curve c;
  c.switch_rate = rate;
  c.label = label;
  c.trials = 25;
  c.mean_eta = eta;
  c.peak_tick = peak_tick;
  c.peak_error_m = peak;
  c.mean_error_m = mean;
  c.final_tick = 65;
  c.final_error_m = final_error;
  c.final_to_peak = final_error / peak;
  return c;
}

std::vector<Curve> good_curves() {
  return {curve(0.9, "(a) 90 %", 8e-3, 4.4e-3, 8e-3, 65, 0.55), curve(0.7, "(b) 70 %", 4e-3, 3e-3, 2e-3, 20, 0.8),
          curve(0.5, "(c) 50 %", 3e-3, 2e-3, 1.5e-3, 20, 1.0), curve(0.3, "(d) 30 %", 2e-3, 1.5e-3, 1e-3, 20, 1.2),
          curve(0.1, "(e) 10 %", 1e-3, 0.7e-3, 0.5e-3, 20, 1.45)};
}

const Check& by_name(const std::vector<Check>& checks, const std::string& name) {
  auto it = std::find_if(checks.begin(), checks.end(), [&](const Check& c) { return c.name == name; });
  REQUIRE(it != checks.end());
  return *it;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST_CASE("dong2015: conditions, units and trials per unit", "[experiment][dong2015]") {
  Dong2015Protocol p = configured();
  const auto conds = p.conditions();
  const std::vector<std::string> eta1{"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1.0"};
  REQUIRE(conds.size() == 3);
  CHECK(conds[0].first == "exp1");
  CHECK(conds[0].second == eta1);
  CHECK(conds[1].first == "exp2");
  CHECK(conds[1].second.empty());
  CHECK(conds[2].first == "exp2_control");
  CHECK(conds[2].second == eta1);
  CHECK(p.units(0) == 40);
  CHECK(p.trials_per_unit(0) == 60);
  CHECK(p.units(1) == 5 * 25);
  CHECK(p.trials_per_unit(1) == 31);
  CHECK(p.units(2) == 5 * 25);
  CHECK(p.trials_per_unit(2) == 31);

  // The control: exp2's overrides, then its own.
  Dong2015Protocol control = configured("{experiments: [exp2_control], exp2_overrides: [world.params.tone_tick=0]}");
  REQUIRE(control.conditions().size() == 1);
  CHECK(control.conditions()[0].first == "exp2_control");
  CHECK(control.conditions()[0].second ==
        std::vector<std::string>{"world.params.tone_tick=0", "modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1.0"});
  CHECK(p.plot_script() == "dong2015.py");

  CHECK(configured("{washout_trials: 10}").trials_per_unit(1) == 41);

  Dong2015Protocol only2 = configured("{experiments: [exp2], exp2_overrides: [modules.sms.params.theta=4]}");
  REQUIRE(only2.conditions().size() == 1);
  CHECK(only2.conditions()[0].first == "exp2");
  CHECK(only2.conditions()[0].second == std::vector<std::string>{"modules.sms.params.theta=4"});
  CHECK(only2.units(0) == 125);
  CHECK(only2.trials_per_unit(0) == 31);

  // Listed in any order, the conditions come as exp1, exp2, exp2_control.
  CHECK(configured("{experiments: [exp2, exp1]}").conditions()[0].first == "exp1");
  const auto three = configured("{experiments: [exp2_control, exp2, exp1]}").conditions();
  REQUIRE(three.size() == 3);
  CHECK(three[1].first == "exp2");
  CHECK(three[2].first == "exp2_control");
  Dong2015Protocol small = configured("{experiments: [exp1], blocks: 3, min_duration: 2, max_duration: 4}");
  CHECK(small.units(0) == 3);
  CHECK(small.trials_per_unit(0) == 3);
}

TEST_CASE("dong2015: configure names the parameter and the problem", "[experiment][dong2015]") {
  CHECK_THAT(errors_of("{min_duration: 70}"),
             Contains("protocol.params.min_duration: must not exceed max_duration (70 > 65)"));
  CHECK_THAT(errors_of("{switch_rates: [0.9, 1.5]}"),
             Contains("protocol.params.switch_rates: switching rate 1.5 (item 1) is not in [0, 1]"));
  CHECK_THAT(errors_of("{switch_rates: [-0.1]}"), Contains("switching rate -0.1 (item 0) is not in [0, 1]"));
  CHECK_THAT(errors_of("{switch_rates: []}"), Contains("protocol.params.switch_rates: needs at least one switching rate"));
  CHECK_THAT(errors_of("{switch_rates: [0.5, 0.5]}"), Contains("switching rate 0.5 is listed twice"));
  std::string rates = "0.5";
  for (int i = 1; i < 1000; ++i) rates += ", 0.5";
  CHECK(errors_of("{switch_rates: [" + rates + "]}") ==
        "e.yaml:1:16: protocol.params.switch_rates: switching rate 0.5 is listed twice\n");
  CHECK_THAT(errors_of("{experiments: [exp1, exp3]}"),
             Contains("protocol.params.experiments: unknown experiment \"exp3\" (expected exp1, exp2 or exp2_control)"));
  CHECK_THAT(errors_of("{experiments: []}"),
             Contains("protocol.params.experiments: needs at least one of exp1, exp2, exp2_control"));
  CHECK_THAT(errors_of("{experiments: [exp2_control, exp2_control]}"), Contains("\"exp2_control\" is listed twice"));
  CHECK_THAT(errors_of("{exp2_control_overrides: [x]}"),
             Contains("protocol.params.exp2_control_overrides: expected key.path=value, got \"x\""));
  CHECK_THAT(errors_of("{separation_confidence: 1.0}"),
             Contains("protocol.params.separation_confidence: must lie strictly between 0 and 1"));
  CHECK_THAT(errors_of("{experiments: [exp1, exp1]}"), Contains("\"exp1\" is listed twice"));
  CHECK_THAT(errors_of("{probe_duration: 5}"), Contains("protocol.params.probe_duration: must be at least min_duration (5 < 6)"));
  CHECK_THAT(errors_of("{peak_window: [40, 10]}"), Contains("protocol.params.peak_window: expected [min, max] with min <= max"));
  CHECK_THAT(errors_of("{exp1_overrides: [nonsense]}"),
             Contains("protocol.params.exp1_overrides: expected key.path=value, got \"nonsense\""));
  CHECK_THAT(errors_of("{eta_low_max: 2.0}"), Contains("protocol.params.eta_low_max: must not exceed eta_high_min (1.35)"));
  CHECK_THAT(errors_of("{blocks: 0}"), Contains("protocol.params.blocks"));  // the manifest's range
  // Every problem is reported, not just the first.
  Diagnostics diag;
  configure_with("{min_duration: 70, switch_rates: [2], experiments: [x]}", diag);
  CHECK(diag.size() == 4);  // min > max, min > probe_duration, the rate, the name
}

TEST_CASE("dong2015: an exp1 block holds every duration exactly once, shuffled", "[experiment][dong2015]") {
  Rng rng(7);
  std::vector<std::int64_t> expected(60);
  std::iota(expected.begin(), expected.end(), 6);
  const auto a = shuffled_block(6, 65, rng);
  const auto b = shuffled_block(6, 65, rng);
  REQUIRE(a.size() == 60);
  CHECK(a != expected);  // shuffled (the chance of the identity is 1 / 60!)
  CHECK(a != b);
  auto sorted = a;
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == expected);
  sorted = b;
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == expected);
  Rng same(7);
  CHECK(shuffled_block(6, 65, same) == a);  // deterministic for a seed
  CHECK(shuffled_block(3, 3, rng) == std::vector<std::int64_t>{3});

  // Every position takes every duration about equally often.
  Rng r(11);
  std::size_t first_is_six = 0;
  for (int i = 0; i < 6000; ++i)
    if (shuffled_block(6, 65, r).front() == 6) ++first_is_six;
  CHECK(first_is_six > 60);
  CHECK(first_is_six < 150);  // expected 100
}

TEST_CASE("dong2015: the training objects switch at the switching rate", "[experiment][dong2015]") {
  for (double rate : {0.9, 0.7, 0.5, 0.3, 0.1, 0.0, 1.0}) {
    Rng rng(42);
    std::size_t switches = 0, pairs = 0, heavy_first = 0;
    for (int seq = 0; seq < 1000; ++seq) {
      const auto objects = object_sequence(30, rate, rng);
      REQUIRE(objects.size() == 30);
      if (objects.front()) ++heavy_first;
      for (std::size_t i = 1; i < objects.size(); ++i, ++pairs)
        if (objects[i] != objects[i - 1]) ++switches;
    }
    INFO("rate " << rate);
    CHECK(static_cast<double>(switches) / static_cast<double>(pairs) == Approx(rate).margin(0.01));
    CHECK(heavy_first > 440);  // the first object is drawn at random: expected 500
    CHECK(heavy_first < 560);
  }
  Rng rng(1);
  CHECK(object_sequence(0, 0.5, rng).empty());
  CHECK(exp2_unit(0, 25) == std::pair<std::size_t, std::size_t>{0, 0});
  CHECK(exp2_unit(26, 25) == std::pair<std::size_t, std::size_t>{1, 1});
  CHECK(exp2_unit(124, 25) == std::pair<std::size_t, std::size_t>{4, 24});
  CHECK(rate_label(0, 0.9) == "(a) 90 %");
  CHECK(rate_label(1, 0.7) == "(b) 70 %");
  CHECK(rate_label(4, 0.1) == "(e) 10 %");
}

TEST_CASE("dong2015: fig2 aggregation: mean, sample SD and n per duration", "[experiment][dong2015]") {
  const std::vector<Json> trials{exp1_trial(7, 2 * kU), exp1_trial(6, 1 * kU), exp1_trial(7, 4 * kU),
                                 exp1_trial(6, 3 * kU), exp1_trial(7, 6 * kU), exp1_trial(8, 5 * kU),
                                 exp2_trial(0.5, 0, 0, 1.0)};  // exp2 rows are not Fig. 2
  const auto rows = aggregate_fig2(trials);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].duration_ticks == 6);
  CHECK(rows[0].error_m.n == 2);
  CHECK(rows[0].error_m.mean == 2 * kU);
  CHECK(rows[0].error_m.sd.value() == Approx(std::sqrt(2.0) * kU));  // ((−1)² + 1²) / 1
  CHECK(rows[1].duration_ticks == 7);
  CHECK(rows[1].error_m.n == 3);
  CHECK(rows[1].error_m.mean == 4 * kU);
  CHECK(rows[1].error_m.sd.value() == Approx(2 * kU));  // (2² + 0 + 2²) / 2 = 4
  CHECK(rows[2].error_m.n == 1);
  CHECK_FALSE(rows[2].error_m.sd.has_value());  // n < 2

  Dong2015Protocol p = configured("{min_duration: 6, max_duration: 8}");
  ExperimentData data;
  data.tables["trials"] = trials;
  MemoryDir out;
  p.write_outputs(data, out);
  CHECK(out.files.at("fig2_within_trial.csv") ==
        "duration_ticks,mean_error_m,sd_error_m,n\n"
        "6,0.001953125," + format_number(std::sqrt(2 * kU * kU)) + ",2\n"
        "7,0.00390625," + format_number(std::sqrt(4 * kU * kU)) + ",3\n"
        "8,0.0048828125,,1\n");
  const Json summary = Json::parse(out.files.at("summary.json"));
  CHECK(summary["fig2"]["peak_duration_ticks"] == 8);
  CHECK(summary["fig2"]["peak_error_m"] == 5 * kU);
  CHECK(summary["exp1_trials"] == 6);
  CHECK(summary["exp2_trials"] == 1);
}

TEST_CASE("dong2015: fig3 aggregation per rate and tick, with the mean η", "[experiment][dong2015]") {
  const std::vector<double> rates{0.9, 0.1};
  const std::vector<Json> probe{probe_row(0.1, 0, 6, 1 * kU, 1.5),  probe_row(0.1, 0, 7, 2 * kU, 1.5),
                                probe_row(0.9, 0, 6, 4 * kU, 0.5),  probe_row(0.9, 0, 7, 8 * kU, 0.5),
                                probe_row(0.1, 1, 6, 3 * kU, 1.25), probe_row(0.1, 1, 7, 2 * kU, 1.25),
                                probe_row(0.9, 1, 6, 6 * kU, nullptr), probe_row(0.3, 0, 6, 1.0, 1.0)};
  const auto rows = aggregate_fig3(probe, rates);
  REQUIRE(rows.size() == 4);  // rate 0.3 is not among the rates
  CHECK(rows[0].switch_rate == 0.9);  // in the order of the rates, then by tick
  CHECK(rows[0].tick == 6);
  CHECK(rows[0].error_m.n == 2);
  CHECK(rows[0].error_m.mean == 5 * kU);
  CHECK(rows[0].error_m.sd.value() == Approx(std::sqrt(2.0) * kU));
  CHECK(rows[0].mean_eta.value() == 0.5);  // the row without η does not count
  CHECK(rows[1].tick == 7);
  CHECK(rows[1].error_m.n == 1);
  CHECK_FALSE(rows[1].error_m.sd.has_value());
  CHECK(rows[2].switch_rate == 0.1);
  CHECK(rows[2].error_m.mean == 2 * kU);
  CHECK(rows[2].mean_eta.value() == 1.375);
  CHECK(rows[3].error_m.mean == 2 * kU);
  CHECK(rows[3].error_m.sd.value() == 0.0);

  const auto curves = summarise_fig3(rows, rates);
  REQUIRE(curves.size() == 2);
  CHECK(curves[0].label == "(a) 90 %");
  CHECK(curves[0].trials == 2);
  CHECK(curves[0].peak_tick == 7);
  CHECK(curves[0].peak_error_m == 8 * kU);
  CHECK(curves[0].mean_error_m == 6.5 * kU);
  CHECK(curves[0].final_to_peak.value() == 1.0);
  CHECK(curves[0].mean_eta.value() == 0.5);
  CHECK(curves[1].label == "(b) 10 %");  // letters follow the list of rates
  CHECK(curves[1].peak_tick == 6);       // the first of equal maxima
  CHECK(curves[1].mean_eta.value() == 1.375);

  Dong2015Protocol p = configured("{switch_rates: [0.9, 0.1], min_duration: 6, probe_duration: 7}");
  ExperimentData data;
  data.tables["probe"] = probe;
  MemoryDir out;
  p.write_outputs(data, out);
  CHECK(out.files.at("fig3_memory_of_errors.csv") ==
        "switch_rate,tick,mean_error_m,sd_error_m,n,mean_eta\n"
        "0.9,6,0.0048828125," + format_number(std::sqrt(2 * kU * kU)) + ",2,0.5\n"
        "0.9,7,0.0078125,,1,0.5\n"
        "0.1,6,0.001953125," + format_number(std::sqrt(2 * kU * kU)) + ",2,1.375\n"
        "0.1,7,0.001953125,0,2,1.375\n");
}

TEST_CASE("dong2015: the fig2 checks pass on a Fig. 2-like curve and fail when its shape is off", "[experiment][dong2015]") {
  const CheckSettings s;
  auto run = [&](const std::vector<Fig2Row>& rows) { return fig2_checks(summarise_fig2(rows, 65), s); };
  const auto good = run(fig2_rows(hump2));
  for (const auto& c : good) {
    INFO(c.name << ": " << c.detail);
    CHECK(c.status == Status::kPass);
  }
  const Fig2Summary f = summarise_fig2(fig2_rows(hump2), 65);
  CHECK(f.peak_duration_ticks == 23);
  CHECK(f.peak_error_m == Approx(0.01));
  CHECK(f.share_overestimated == 1.0);
  CHECK(f.max_to_peak.value() == Approx(0.4));
  CHECK_THAT(by_name(good, "fig2_peak_window").detail, Contains("at t = 23"));

  // 10 of 60 durations underestimated: 83 % < 90 %.
  auto rows = fig2_rows(hump2);
  for (std::size_t i = 50; i < 60; ++i) rows[i].error_m.mean = -1e-3;
  CHECK(by_name(run(rows), "fig2_overestimation").status == Status::kFail);
  // 5 of 60: 91.7 % is enough.
  rows = fig2_rows(hump2);
  for (std::size_t i = 55; i < 60; ++i) rows[i].error_m.mean = -1e-3;
  CHECK(by_name(run(rows), "fig2_overestimation").status == Status::kPass);

  // A peak late in the lift.
  rows = fig2_rows(hump2);
  rows[44].error_m.mean = 0.02;  // t = 50
  CHECK(by_name(run(rows), "fig2_peak_window").status == Status::kFail);
  CHECK(by_name(run(rows), "fig2_decline").status == Status::kPass);  // 4 mm ≤ 0.7 × 20 mm

  // No decline: the error stays at the peak.
  rows = fig2_rows(hump2);
  for (auto& r : rows)
    if (r.duration_ticks > 23) r.error_m.mean = 0.0095;
  CHECK(by_name(run(rows), "fig2_decline").status == Status::kFail);
  CHECK(by_name(run(rows), "fig2_peak_window").status == Status::kPass);

  // No exp1 data: skipped; no trials of the longest duration: the decline is skipped.
  for (const auto& c : run({})) CHECK(c.status == Status::kSkipped);
  rows = fig2_rows(hump2);
  rows.pop_back();
  CHECK(by_name(run(rows), "fig2_decline").status == Status::kSkipped);
}

TEST_CASE("dong2015: the fig3 checks pass on Fig. 3-like curves and fail when one is off", "[experiment][dong2015]") {
  const CheckSettings s;
  for (const auto& c : fig3_checks(good_curves(), s)) {
    INFO(c.name << ": " << c.detail);
    CHECK(c.status == Status::kPass);
  }

  auto curves = good_curves();
  curves[2].peak_error_m = 4.5e-3;  // (c) peaks above (b)
  CHECK(by_name(fig3_checks(curves, s), "fig3_peak_order").status == Status::kFail);
  CHECK(by_name(fig3_checks(curves, s), "fig3_mean_order").status == Status::kPass);

  curves = good_curves();
  curves[4].mean_error_m = 1.5e-3;  // (e) equals (d): not strictly decreasing
  CHECK(by_name(fig3_checks(curves, s), "fig3_mean_order").status == Status::kFail);

  curves = good_curves();
  curves[0].mean_eta = 0.7;  // η at 90 % not near its minimum
  CHECK(by_name(fig3_checks(curves, s), "fig3_eta_extremes").status == Status::kFail);
  curves = good_curves();
  curves[4].mean_eta = 1.3;  // η at 10 % not near its maximum
  CHECK(by_name(fig3_checks(curves, s), "fig3_eta_extremes").status == Status::kFail);
  curves = good_curves();
  curves[0].mean_eta.reset();
  CHECK(by_name(fig3_checks(curves, s), "fig3_eta_extremes").status == Status::kSkipped);

  curves = good_curves();
  curves[3].mean_error_m = -1e-4;
  CHECK(by_name(fig3_checks(curves, s), "fig3_overestimation").status == Status::kFail);

  curves = good_curves();
  curves[2] = curve(0.5, "(c) 50 %", 3e-3, 2e-3, 3e-3, 65, 1.0);  // (c) rises to the end
  const Check d = by_name(fig3_checks(curves, s), "fig3_decline");  // a copy: the checks are a temporary
  CHECK(d.status == Status::kFail);
  CHECK_THAT(d.detail, Contains("(c) 50 %: peak 3.00 mm at t = 65"));
  curves = good_curves();
  curves[1].final_error_m = 3.8e-3;  // (b) ends at 0.95 × peak
  CHECK(by_name(fig3_checks(curves, s), "fig3_decline").status == Status::kFail);

  // The order is by rate, whatever the order of the list.
  curves = good_curves();
  std::reverse(curves.begin(), curves.end());
  for (const auto& c : fig3_checks(curves, s)) CHECK(c.status == Status::kPass);

  // One rate: the comparisons are skipped, the overestimation is checked.
  const auto one = fig3_checks({good_curves()[1]}, s);
  CHECK(by_name(one, "fig3_peak_order").status == Status::kSkipped);
  CHECK(by_name(one, "fig3_eta_extremes").status == Status::kSkipped);
  CHECK(by_name(one, "fig3_decline").status == Status::kSkipped);
  CHECK(by_name(one, "fig3_overestimation").status == Status::kPass);
  for (const auto& c : fig3_checks({}, s)) CHECK(c.status == Status::kSkipped);
}

TEST_CASE("dong2015: grasp_slip passes up to max_slip_m, fails beyond, is skipped without slips", "[experiment][dong2015]") {
  CheckSettings s;
  s.max_slip_m = 0.002;
  std::vector<Json> rows{Json{{"slip_m", 0.0005}}, Json{{"slip_m", 0.002}}, Json{{"slip_m", nullptr}}};
  Check c = slip_check(rows, s);
  CHECK(c.name == "grasp_slip");
  CHECK(c.status == Status::kPass);
  CHECK(c.detail == "largest slip 2.000 mm over 2 trials");
  rows.push_back(Json{{"slip_m", 0.0021}});
  CHECK(slip_check(rows, s).status == Status::kFail);
  CHECK(slip_check({Json{{"slip_m", nullptr}}}, s).status == Status::kSkipped);
}

TEST_CASE("dong2015: analyse on Fig. 3-like probe rows, and missing tables are skipped", "[experiment][dong2015]") {
  const std::vector<double> rates{0.9, 0.7, 0.5, 0.3, 0.1};
  std::vector<Json> trials;
  for (std::int64_t d = 6; d <= 65; ++d) trials.push_back(exp1_trial(d, hump2(d)));
  const Analysis a = analyse(trials, fig3_probe(), rates, 65, CheckSettings{});
  for (const auto& c : a.checks) {
    INFO(c.name << ": " << c.detail);
    // The rows have no slip_m, and there is no control.
    CHECK(c.status == (c.name == "grasp_slip" || c.name == "fig3_control_flat" ? Status::kSkipped : Status::kPass));
    CHECK(c.margin.has_value() == (c.status != Status::kSkipped));
  }
  CHECK(a.checks.size() == 14);
  CHECK(a.passed);
  CHECK(a.passed_checks == 12);  // all but grasp_slip and fig3_control_flat (no control rows)
  REQUIRE(a.curves.size() == 5);
  CHECK(a.curves[0].peak_tick == 65);
  CHECK(a.curves[1].peak_tick == 20);
  CHECK(a.curves[4].mean_eta.value() == Approx(1.45));
  CHECK(a.fig3.size() == 5 * 60);

  // Only exp1: the fig3 checks are skipped, not failed.
  Dong2015Protocol p = configured();
  ExperimentData data;
  data.tables["trials"] = trials;
  MemoryDir out;
  Json brief = p.write_outputs(data, out);
  CHECK(brief["checks"]["fig2_peak_window"] == "pass");
  CHECK(brief["checks"]["fig3_peak_order"] == "skipped");
  CHECK(brief["checks"]["fig3_overestimation"] == "skipped");
  CHECK(brief["passed"] == true);
  Json summary = Json::parse(out.files.at("summary.json"));
  CHECK(summary["checks"]["fig3_decline"]["status"] == "skipped");
  CHECK(summary["checks"]["fig3_decline"]["passed"].is_null());
  CHECK(summary["checks_skipped"] == 9);
  CHECK(summary["checks_passed"] == 5);
  CHECK(summary["checks"]["fig3_decline"]["margin"].is_null());
  CHECK(summary["checks"]["fig2_decline"]["margin"].get<double>() == Approx(0.7 * 0.01 - 0.004));
  CHECK(summary["checks"]["fig2_decline"]["margin_unit"] == "m");
  CHECK(out.files.at("fig3_memory_of_errors.csv") == "switch_rate,tick,mean_error_m,sd_error_m,n,mean_eta\n");

  // Only the probe: the fig2 checks are skipped.
  ExperimentData probe_only;
  probe_only.tables["probe"] = fig3_probe();
  brief = p.write_outputs(probe_only, out);
  CHECK(brief["checks"]["fig2_overestimation"] == "skipped");
  CHECK(brief["checks"]["fig3_eta_extremes"] == "pass");
  CHECK(brief["passed"] == true);

  // Nothing at all: everything skipped, and that is not a pass.
  brief = p.write_outputs(ExperimentData{}, out);
  for (const auto& [k, v] : brief["checks"].items()) CHECK(v == "skipped");
  CHECK(brief["passed"] == false);
  CHECK(brief["trials"] == 0);

  // A failing check fails the run.
  data.tables["trials"].back()["error_m"] = 0.0099;  // no decline at t = 65
  brief = p.write_outputs(data, out);
  CHECK(brief["checks"]["fig2_decline"] == "fail");
  CHECK(brief["passed"] == false);
}

TEST_CASE("dong2015: the files and their headers, written to a directory", "[experiment][dong2015]") {
  const std::string dir = fresh_dir("dong2015_outputs");
  Dong2015Protocol p = configured();
  ExperimentData data;
  for (std::int64_t d = 6; d <= 65; ++d) data.tables["trials"].push_back(exp1_trial(d, hump2(d), 3));
  data.tables["trials"].push_back(exp2_trial(0.9, 2, 30, 0.004));
  data.tables["probe"] = fig3_probe();
  data.interrupted = true;
  data.interrupted_reason = "rank 1 sent nothing for 5 s (stopped, hung or lost)";
  {
    FileOutputDir out(dir);
    const Json brief = p.write_outputs(data, out);
    CHECK(brief["interrupted"] == true);
    CHECK(brief["trials"] == 61);
  }
  const std::string trials = read_file(dir + "/trials.csv");
  CHECK(first_line(trials) ==
        "experiment,switch_rate,sequence,trial,object_mass_kg,duration_ticks,eta,n,s,estimated_m,actual_m,error_m");
  const auto rows = parse_csv(trials);
  REQUIRE(rows.size() == 62);
  CHECK(rows[1][0] == "exp1");
  CHECK(rows[1][1].empty());  // no switching rate in exp1
  CHECK(rows[1][2] == "3");   // the block
  CHECK(rows[61][0] == "exp2");
  CHECK(rows[61][1] == "0.9");
  const std::string fig2 = read_file(dir + "/fig2_within_trial.csv");
  CHECK(first_line(fig2) == "duration_ticks,mean_error_m,sd_error_m,n");
  CHECK(parse_csv(fig2).size() == 61);  // 60 durations
  const std::string fig3 = read_file(dir + "/fig3_memory_of_errors.csv");
  CHECK(first_line(fig3) == "switch_rate,tick,mean_error_m,sd_error_m,n,mean_eta");
  CHECK(parse_csv(fig3).size() == 1 + 5 * 60);
  CHECK(first_line(read_file(dir + "/probe.csv")) == "experiment,switch_rate,sequence,tick,estimated_m,actual_m,error_m,eta");
  CHECK(read_file(dir + "/fig3_control.csv") == "switch_rate,tick,mean_error_m,sd_error_m,n,mean_eta\n");

  const Json summary = Json::parse(read_file(dir + "/summary.json"));
  CHECK(summary["protocol"] == "dong2015");
  CHECK(summary["interrupted"] == true);
  CHECK(summary["interrupted_reason"] == "rank 1 sent nothing for 5 s (stopped, hung or lost)");
  CHECK(summary["passed"] == true);
  CHECK(summary["fig2"]["peak_duration_ticks"] == 23);
  CHECK(summary["fig3"]["curves"].size() == 5);
  CHECK(summary["fig3"]["curves"][0]["label"] == "(a) 90 %");
  for (const char* name : {"fig2_overestimation", "fig2_peak_window", "fig2_decline", "fig2_decline_monotone",
                           "fig2_overestimation_all", "fig3_peak_order", "fig3_mean_order", "fig3_eta_extremes",
                           "fig3_overestimation", "fig3_decline", "fig3_overestimation_all", "fig3_separation"}) {
    INFO(name);
    CHECK(summary["checks"][name]["status"] == "pass");
    CHECK(summary["checks"][name]["paper"].get<std::string>().size() > 10);
    CHECK(summary["checks"][name]["margin"].get<double>() >= 0.0);
  }
  CHECK(summary["checks"]["fig3_control_flat"]["status"] == "skipped");
  CHECK(summary["checks"]["fig3_control_flat"]["margin"].is_null());
  CHECK(summary["fig3_separation"]["pairs"].size() == 4);
  CHECK(summary["fig3_separation"]["resamples"] == 2000);
  CHECK(summary["reduced_counts"] == false);
  const std::string report = read_file(dir + "/report.md");
  CHECK_THAT(report, Contains("| check | ours | paper | margin | result |"));
  CHECK_THAT(report, Contains("| `fig2_peak_window` | peak 10.00 mm at t = 23 (window [10, 40]) | Fig. 2: the error peaks at t = 23 | 13 ticks | pass |"));
  CHECK_THAT(report, Contains("| (a) 90 % − (b) 70 % | 2, 2 |"));
  CHECK(report.find("not meaningful") == std::string::npos);
  CHECK_THAT(report, Contains("| `fig2_peak_window` | peak 10.00 mm at t = 23"));
  CHECK_THAT(report, Contains("fig2.png"));
  CHECK_THAT(report, Contains("fig3.png"));
  CHECK_THAT(report, Contains("interrupted"));
  CHECK_THAT(report, Contains("| (e) 10 % | 2 | 1.450 |"));
  CHECK(files_in(dir) == std::vector<std::string>{"fig2_within_trial.csv", "fig3_control.csv", "fig3_memory_of_errors.csv",
                                                  "probe.csv", "report.md", "summary.json", "trials.csv"});
}

TEST_CASE("dong2015: every check has a margin, how far it is from failing in its unit", "[experiment][dong2015]") {
  const CheckSettings s;
  const auto f2 = fig2_checks(summarise_fig2(fig2_rows(hump2), 65), s);
  const Check& over = by_name(f2, "fig2_overestimation");
  CHECK(over.margin.value() == Approx(0.1));  // 100 % of the durations, 90 % needed
  CHECK(over.margin_unit == MarginUnit::kShare);
  CHECK(margin_text(over) == "10.0 % points");
  const Check& window = by_name(f2, "fig2_peak_window");
  CHECK(window.margin.value() == 13.0);  // the peak at 23: 13 ticks from 10, 17 from 40
  CHECK(window.margin_unit == MarginUnit::kTicks);
  CHECK(margin_text(window) == "13 ticks");
  CHECK(by_name(f2, "fig2_decline").margin.value() == Approx(0.7 * 0.01 - 0.004));  // 0.7 × peak − error at 65

  const auto f3 = fig3_checks(good_curves(), s);
  CHECK(by_name(f3, "fig3_peak_order").margin.value() == Approx(1e-3));  // peaks 8, 4, 3, 2, 1 mm
  CHECK(by_name(f3, "fig3_mean_order").margin.value() == Approx(0.5e-3));  // means 4.4, 3, 2, 1.5, 0.7 mm
  const Check& eta = by_name(f3, "fig3_eta_extremes");
  CHECK(eta.margin.value() == Approx(0.1));  // 0.65 − 0.55 and 1.45 − 1.35
  CHECK(eta.margin_unit == MarginUnit::kEta);
  CHECK(margin_text(eta) == "0.100");
  CHECK(by_name(f3, "fig3_overestimation").margin.value() == Approx(0.7e-3));
  const Check& decline = by_name(f3, "fig3_decline");
  CHECK(decline.margin.value() == Approx(0.4e-3));  // (e): 0.9 × 1 − 0.5 mm
  CHECK(margin_text(decline) == "0.400 mm");

  auto curves = good_curves();
  curves[2].peak_error_m = 4.5e-3;  // (c) 0.5 mm above (b)
  CHECK(by_name(fig3_checks(curves, s), "fig3_peak_order").margin.value() == Approx(-0.5e-3));
  curves = good_curves();
  curves[2] = curve(0.5, "(c) 50 %", 3e-3, 2e-3, 3e-3, 65, 1.0);  // no decline: a negative margin
  CHECK(by_name(fig3_checks(curves, s), "fig3_decline").margin.value() < 0.0);

  std::vector<Json> rows{Json{{"slip_m", 0.0005}}, Json{{"slip_m", 0.002}}};
  CHECK(slip_check(rows, s).margin.value() == 0.0);
  rows.push_back(Json{{"slip_m", 0.0021}});
  CHECK(slip_check(rows, s).margin.value() == Approx(-0.0001));
  CHECK_FALSE(slip_check({}, s).margin.has_value());
  CHECK(margin_text(slip_check({}, s)) == "-");
}

TEST_CASE("dong2015: fig2_decline_monotone fails on a second rise above the running minimum", "[experiment][dong2015]") {
  const CheckSettings s;
  // A clean decline after the peak: no rise at all.
  std::vector<Point> hump;
  for (const auto& r : fig2_rows(hump2)) hump.push_back(Point{r.duration_ticks, r.error_m.mean});
  Check c = decline_monotone_check(hump, s);
  CHECK(c.status == Status::kPass);
  CHECK(c.margin.value() == Approx(0.1 * 0.01));
  CHECK_THAT(c.detail, Contains("never rises"));

  // Peak 10 mm at 23, down to 2 mm at 40, up to 3.5 mm at 55, down to 1 mm at 60, up to 3 mm at 65.
  std::vector<Point> p{{6, 1e-3},  {10, 4e-3},   {23, 10e-3}, {30, 5e-3}, {40, 2e-3},
                       {50, 2.5e-3}, {55, 3.5e-3}, {60, 1e-3},  {65, 3e-3}};
  const Rise r = largest_rise_after_peak(p);
  CHECK(r.peak_index == 2);
  CHECK(r.largest_rise == Approx(2e-3));  // from the running minimum 1 mm at 60 to 3 mm at 65
  CHECK(r.from_x == 60);
  CHECK(r.to_x == 65);
  c = decline_monotone_check(p, s);
  CHECK(c.status == Status::kFail);
  CHECK(c.margin.value() == Approx(1e-3 - 2e-3));  // 0.1 × 10 mm − 2 mm
  CHECK_THAT(c.detail, Contains("2.000 mm (from t = 60 to t = 65)"));

  p.back().y = 1.8e-3;  // now the largest rise is 2 → 3.5 mm (40 → 55)
  CHECK(largest_rise_after_peak(p).largest_rise == Approx(1.5e-3));
  CHECK(largest_rise_after_peak(p).from_x == 40);
  CHECK(decline_monotone_check(p, s).margin.value() == Approx(-0.5e-3));

  p[6].y = 2.6e-3;  // rises of 0.5, 0.6 and 0.5 mm: within 1 mm
  p.back().y = 1.5e-3;
  c = decline_monotone_check(p, s);
  CHECK(c.status == Status::kPass);
  CHECK(c.margin.value() == Approx(0.4e-3));

  // What happens before the peak does not count; no data is skipped.
  p[1].y = -5e-3;
  CHECK(decline_monotone_check(p, s).margin.value() == Approx(0.4e-3));
  CHECK(decline_monotone_check({}, s).status == Status::kSkipped);
}

TEST_CASE("dong2015: the overestimation_all checks: > 0 after the first three points, >= -5 % of the peak before",
          "[experiment][dong2015]") {
  const CheckSettings s;
  std::vector<Point> hump;
  for (const auto& r : fig2_rows(hump2)) hump.push_back(Point{r.duration_ticks, r.error_m.mean});
  auto check = [&](const std::vector<Point>& p) { return overestimation_all_check("fig2_overestimation_all", "paper", {{"", p}}, s); };
  Check c = check(hump);
  CHECK(c.status == Status::kPass);
  // min(smallest after t = 8: 9/23 × 10 mm; smallest of 6…8: 6/23 × 10 mm + 0.05 × 10 mm)
  CHECK(c.margin.value() == Approx(0.01 * 6.0 / 23.0 + 0.0005));

  auto p = hump;
  p[34].y = -1e-4;  // t = 40 dips below zero
  c = check(p);
  CHECK(c.status == Status::kFail);
  CHECK(c.margin.value() == Approx(-1e-4));
  CHECK_THAT(c.detail, Contains("-0.100 mm at t = 40 (not > 0)"));

  p = hump;
  p[0].y = -0.04 * 0.01;  // t = 6 slightly negative: −4 % of the peak is allowed
  c = check(p);
  CHECK(c.status == Status::kPass);
  CHECK(c.margin.value() == Approx(1e-4));  // −0.4 mm + 0.5 mm
  p[0].y = -0.06 * 0.01;  // −6 %: not
  c = check(p);
  CHECK(c.status == Status::kFail);
  CHECK(c.margin.value() == Approx(-1e-4));
  p[0].y = 0.0;
  p[3].y = 0.0;  // t = 9: zero is not an overestimation
  CHECK(check(p).status == Status::kFail);

  // Several curves: the smallest margin of all, each curve named.
  const Check all = overestimation_all_check("fig3_overestimation_all", "paper",
                                             {{"(a) 90 %", hump}, {"(b) 70 %", {{6, 1e-3}, {7, 2e-3}, {8, 3e-3}, {9, 0.2e-3}}}}, s);
  CHECK(all.status == Status::kPass);
  CHECK(all.margin.value() == Approx(0.2e-3));
  CHECK_THAT(all.detail, Contains("(b) 70 %: smallest after the first 3 0.200 mm at t = 9"));
  CHECK(overestimation_all_check("x", "paper", {}, s).status == Status::kSkipped);

  // From the probe rows: fig3_overestimation_all is computed per curve.
  const std::vector<double> rates{0.9, 0.7, 0.5, 0.3, 0.1};
  std::vector<Json> probe = fig3_probe();
  Analysis a = analyse({}, probe, rates, 65, s);
  CHECK(by_name(a.checks, "fig3_overestimation_all").status == Status::kPass);
  for (auto& r : probe)
    if (r["switch_rate"] == 0.3 && r["tick"] == 50) r["error_m"] = -0.01;  // (d) dips below zero at t = 50
  a = analyse({}, probe, rates, 65, s);
  const Check dip = by_name(a.checks, "fig3_overestimation_all");
  CHECK(dip.status == Status::kFail);
  CHECK(dip.margin.value() == Approx(-0.01));
  CHECK_THAT(dip.detail, Contains("(d) 30 %: smallest after the first 3 -10.000 mm at t = 50 (not > 0)"));
}

namespace {

// 25 sequences per rate of 3 ticks: level(rate) + noise (SD 0.2 mm) per sample.
std::vector<Json> separated_probe(const std::vector<std::pair<double, double>>& rate_levels, std::uint64_t noise_seed,
                                  const std::string& experiment = "exp2") {
  Rng noise(noise_seed);
  std::vector<Json> rows;
  for (const auto& [rate, level] : rate_levels)
    for (std::size_t seq = 0; seq < 25; ++seq)
      for (std::int64_t t = 6; t <= 8; ++t) {
        Json row = probe_row(rate, seq, t, level * static_cast<double>(t) / 8.0 + noise.normal(0.0, 2e-4), 1.0);
        row["experiment"] = experiment;
        rows.push_back(row);
      }
  return rows;
}

}  // namespace

TEST_CASE("dong2015: fig3_separation: bootstrap intervals of adjacent differences, deterministic", "[experiment][dong2015]") {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(static_cast<double>(100 - i));
  const auto ninety = percentile_interval(v, 0.9);  // positions 5 and 95 of 0 … 100
  CHECK(ninety.first == Approx(5.0));
  CHECK(ninety.second == Approx(95.0));
  std::vector<double> four{4, 1, 3, 2};
  const auto iv = percentile_interval(four, 0.5);  // positions 0.75 and 2.25 of 1, 2, 3, 4
  CHECK(iv.first == Approx(1.75));
  CHECK(iv.second == Approx(3.25));

  const std::vector<double> rates{0.9, 0.5, 0.1};
  CheckSettings s;
  s.bootstrap_seed = 7;
  // Well apart: 2, 1.5, 1 mm (at the last tick), noise 0.2 mm per sample.
  std::vector<Json> probe = separated_probe({{0.9, 2e-3}, {0.5, 1.5e-3}, {0.1, 1e-3}}, 1);
  const auto pairs = bootstrap_separation(probe, rates, s);
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0].label == "(a) 90 % − (b) 50 %");
  CHECK(pairs[0].sequences_high == 25);
  // The estimates are the differences of the curves' mean and peak errors.
  const auto curves = summarise_fig3(aggregate_fig3(probe, rates), rates);
  CHECK(pairs[0].mean_diff.estimate == Approx(curves[0].mean_error_m - curves[1].mean_error_m));
  CHECK(pairs[1].peak_diff.estimate == Approx(curves[1].peak_error_m - curves[2].peak_error_m));
  for (const auto& p : pairs) {
    CHECK(p.mean_diff.lo < p.mean_diff.estimate);
    CHECK(p.mean_diff.estimate < p.mean_diff.hi);
    CHECK(p.peak_diff.lo < p.peak_diff.hi);
  }
  Check c = separation_check(pairs, s);
  CHECK(c.status == Status::kPass);
  CHECK(c.margin.value() == std::min({pairs[0].mean_diff.lo, pairs[0].peak_diff.lo, pairs[1].mean_diff.lo, pairs[1].peak_diff.lo}));
  CHECK(c.margin.value() > 0.0);

  // The same inputs give the same intervals; the control's rows do not count; another seed
  // gives other intervals.
  std::vector<Json> with_control = probe;
  for (const auto& r : separated_probe({{0.9, 9e-3}, {0.5, 0.0}}, 2, "exp2_control")) with_control.push_back(r);
  const auto again = bootstrap_separation(with_control, rates, s);
  REQUIRE(again.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(again[i].mean_diff.lo == pairs[i].mean_diff.lo);
    CHECK(again[i].mean_diff.hi == pairs[i].mean_diff.hi);
    CHECK(again[i].peak_diff.lo == pairs[i].peak_diff.lo);
    CHECK(again[i].peak_diff.hi == pairs[i].peak_diff.hi);
  }
  CheckSettings other = s;
  other.bootstrap_seed = 8;
  const auto reseeded = bootstrap_separation(probe, rates, other);
  CHECK(reseeded[0].mean_diff.estimate == pairs[0].mean_diff.estimate);
  CHECK(reseeded[0].mean_diff.lo != pairs[0].mean_diff.lo);
  CHECK(reseeded[1].peak_diff.hi != pairs[1].peak_diff.hi);

  // Overlapping: (b) and (c) at the same level; their intervals straddle zero.
  probe = separated_probe({{0.9, 2e-3}, {0.5, 1e-3}, {0.1, 1e-3}}, 3);
  const auto overlap = bootstrap_separation(probe, rates, s);
  CHECK(overlap[0].mean_diff.lo > 0.0);
  CHECK(overlap[1].mean_diff.lo < 0.0);
  CHECK(overlap[1].mean_diff.hi > 0.0);
  c = separation_check(overlap, s);
  CHECK(c.status == Status::kFail);
  CHECK(c.margin.value() < 0.0);
  CHECK_THAT(c.detail, Contains("(b) 50 % − (c) 10 %: mean -"));

  // One rate: nothing to compare.
  CHECK(bootstrap_separation(separated_probe({{0.9, 2e-3}}, 1), rates, s).empty());
  CHECK(separation_check({}, s).status == Status::kSkipped);
}

TEST_CASE("dong2015: fig3_control_flat compares the control's spread with the memory of errors'", "[experiment][dong2015]") {
  const CheckSettings s;
  const auto curves = good_curves();  // mean errors 4.4 … 0.7 mm: a spread of 3.7 mm
  auto control = good_curves();
  const double means[] = {1.0e-3, 1.1e-3, 0.9e-3, 1.2e-3, 1.05e-3};  // a spread of 0.3 mm
  for (std::size_t i = 0; i < control.size(); ++i) control[i].mean_error_m = means[i];
  Check c = control_flat_check(curves, control, s);
  CHECK(c.status == Status::kPass);
  CHECK(c.margin.value() == Approx(0.25 * 3.7e-3 - 0.3e-3));
  const std::string text = control_sentence(curves, control, s);
  CHECK_THAT(text, Contains("span 0.300 mm (0.900 mm to 1.200 mm), 8.1 % of the 3.700 mm"));
  CHECK_THAT(text, Contains("come from η"));

  control[3].mean_error_m = 1.9e-3;  // a spread of 1.0 mm > 0.925 mm
  c = control_flat_check(curves, control, s);
  CHECK(c.status == Status::kFail);
  CHECK(c.margin.value() == Approx(0.25 * 3.7e-3 - 1.0e-3));
  CHECK_THAT(control_sentence(curves, control, s), Contains("the memory of errors is not all that orders them"));

  CHECK(control_flat_check(curves, {}, s).status == Status::kSkipped);
  CHECK(control_sentence(curves, {}, s).empty());
}

TEST_CASE("dong2015: the control's probe rows go to fig3_control.csv only, reduced counts are reported",
          "[experiment][dong2015]") {
  std::vector<Json> probe = fig3_probe();
  for (const auto& r : fig3_probe()) {
    Json c = r;
    c["experiment"] = "exp2_control";
    c["error_m"] = 1e-3 + (r["sequence"] == 0 ? -1e-4 : 1e-4);  // flat: 1 mm at every rate
    c["eta"] = 1.0;
    probe.push_back(c);
  }
  Dong2015Protocol p = configured("{sequences: 2, training_trials: 3}");
  ExperimentData data;
  data.tables["probe"] = probe;
  MemoryDir out;
  const Json brief = p.write_outputs(data, out);
  MemoryDir plain;
  ExperimentData without;
  without.tables["probe"] = fig3_probe();
  p.write_outputs(without, plain);
  CHECK(out.files.at("fig3_memory_of_errors.csv") == plain.files.at("fig3_memory_of_errors.csv"));
  const auto control = parse_csv(out.files.at("fig3_control.csv"));
  REQUIRE(control.size() == 1 + 5 * 60);
  CHECK(control[1][0] == "0.9");
  CHECK(control[1][1] == "6");
  CHECK(std::stod(control[1][2]) == Approx(1e-3));
  CHECK(control[1][4] == "2");
  CHECK(control[1][5] == "1");
  CHECK(brief["checks"]["fig3_control_flat"] == "pass");
  CHECK(brief["reduced_counts"] == true);

  const Json summary = Json::parse(out.files.at("summary.json"));
  CHECK(summary["reduced_counts"] == true);
  CHECK(summary["fig3_control"]["curves"].size() == 5);
  CHECK(summary["fig3_control"]["curves"][0]["mean_eta"] == 1.0);
  CHECK(summary["checks"]["fig3_control_flat"]["margin"].get<double>() > 0.0);
  const std::string report = out.files.at("report.md");
  CHECK_THAT(report, Contains("**Reduced counts** (sequences 2 < 25, training_trials 3 < 30; the paper: 40 blocks, 25 "
                              "sequences per rate, 30 training lifts): the order checks fig3_peak_order, fig3_mean_order, "
                              "fig3_separation and fig3_control_flat are not meaningful at this size."));
  CHECK_THAT(report, Contains("## Control: exp2's sequences with η fixed at 1 (exp2_control)"));
  CHECK_THAT(report, Contains("With η fixed at 1 on the same sequences and trial seeds, the 5 control curves' mean errors span"));
  CHECK_THAT(report, Contains("| `fig3_control_flat` |"));
}

TEST_CASE("dong2015: the sequences' random streams depend on the seed, the rate and the sequence only",
          "[experiment][dong2015]") {
  Rng a = sequence_rng(5, 1, 3), b = sequence_rng(5, 1, 3);
  CHECK(object_sequence(30, 0.5, a) == object_sequence(30, 0.5, b));
  CHECK(a.next_u64() == b.next_u64());
  for (Rng other : {sequence_rng(6, 1, 3), sequence_rng(5, 2, 3), sequence_rng(5, 1, 4)}) {
    Rng same = sequence_rng(5, 1, 3);
    CHECK(other.next_u64() != same.next_u64());
  }
}

TEST_CASE("dong2015 with the lifting agent: the control runs exp2's sequences with η = 1", "[experiment][dong2015][slow]") {
  const std::string paper = std::string(LIDA_SOURCE_DIR) + "/config/experiments/paper.yaml";
  const std::string out = fresh_dir("dong2015-control");
  const Run r = run_cli("'" + paper + "' --out '" + out +
                        "' --threads 2 --no-plots --set 'protocol.params.experiments=[exp2, exp2_control]'"
                        " --set protocol.params.sequences=2 --set protocol.params.training_trials=3"
                        " --set protocol.params.blocks=1");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto rows = parse_csv(read_file(out + "/trials.csv"));
  REQUIRE(rows.size() == 1 + 2 * 5 * 2 * 4);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < rows[0].size(); ++i) col[rows[0][i]] = i;
  // (rate, sequence, trial) → object mass, per experiment.
  std::map<std::string, std::map<std::tuple<std::string, std::string, std::string>, std::string>> mass;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const std::string exp = row[col["experiment"]];
    REQUIRE((exp == "exp2" || exp == "exp2_control"));
    mass[exp][{row[col["switch_rate"]], row[col["sequence"]], row[col["trial"]]}] = row[col["object_mass_kg"]];
    if (exp == "exp2_control") CHECK(std::stod(row[col["eta"]]) == 1.0);
  }
  REQUIRE(mass["exp2"].size() == 40);
  CHECK(mass["exp2"] == mass["exp2_control"]);
  // The sequences are not all alike: both objects are used.
  std::set<std::string> objects;
  for (const auto& [key, m] : mass["exp2"]) objects.insert(m);
  CHECK(objects.size() == 2);

  const auto probe = parse_csv(read_file(out + "/probe.csv"));
  std::size_t control_rows = 0;
  for (std::size_t i = 1; i < probe.size(); ++i)
    if (probe[i][0] == "exp2_control") {
      ++control_rows;
      CHECK(std::stod(probe[i].back()) == 1.0);  // η
    }
  CHECK(control_rows == 5 * 2 * 60);
  CHECK(parse_csv(read_file(out + "/fig3_control.csv")).size() == 1 + 5 * 60);
  CHECK(parse_csv(read_file(out + "/fig3_memory_of_errors.csv")).size() == 1 + 5 * 60);
  const Json summary = Json::parse(read_file(out + "/summary.json"));
  CHECK(summary["exp2_trials"] == 40);
  CHECK(summary["exp2_control_trials"] == 40);
  CHECK(summary["reduced_counts"] == true);
  for (const auto& [name, c] : summary["checks"].items()) {
    INFO(name);
    CHECK(c["margin"].is_null() == (c["status"] == "skipped"));
  }
}

// ---- register.cpp: the manifest and the registration -------------------------------------------

TEST_CASE("dong2015: the registry makes the protocol, and the manifest's check defaults are CheckSettings'",
          "[experiment][dong2015]") {
  Registry reg = experiment_registry();
  const RegisteredType* t = reg.find("dong2015");
  REQUIRE(t != nullptr);
  CHECK(t->manifest.kind == TypeKind::Protocol);
  REQUIRE(t->make_protocol);
  CHECK(dynamic_cast<Dong2015Protocol*>(t->make_protocol().get()) != nullptr);

  const Manifest m = Dong2015Protocol::manifest();
  auto number = [&](const char* name) {
    const ParamSpec* p = m.find_param(name);
    REQUIRE(p != nullptr);
    if (const auto* i = std::get_if<std::int64_t>(&p->default_value)) return static_cast<double>(*i);
    return std::get<double>(p->default_value);
  };
  const CheckSettings s;
  CHECK(number("overestimation_share") == s.overestimation_share);
  CHECK(number("decline_ratio") == s.decline_ratio);
  CHECK(number("eta_low_max") == s.eta_low_max);
  CHECK(number("eta_high_min") == s.eta_high_min);
  CHECK(number("fig3_decline_ratio") == s.fig3_decline_ratio);
  CHECK(number("max_slip_m") == s.max_slip_m);
  CHECK(number("monotone_tolerance") == s.monotone_tolerance);
  CHECK(number("early_points") == static_cast<double>(s.early_points));
  CHECK(number("early_tolerance") == s.early_tolerance);
  CHECK(number("bootstrap_resamples") == static_cast<double>(s.bootstrap_resamples));
  CHECK(number("separation_confidence") == s.separation_confidence);
  CHECK(number("control_flat_ratio") == s.control_flat_ratio);
  const ParamSpec* window = m.find_param("peak_window");
  REQUIRE(window != nullptr);
  CHECK(std::get<std::vector<double>>(window->default_value) == std::vector<double>{s.peak_min, s.peak_max});
  const ParamSpec* experiments = m.find_param("experiments");
  REQUIRE(experiments != nullptr);
  CHECK(std::get<std::vector<std::string>>(experiments->default_value) ==
        std::vector<std::string>{"exp1", "exp2", "exp2_control"});
}

// ---- outputs.cpp: the pieces of the files ----------------------------------------------------

TEST_CASE("dong2015: count_trials counts the rows of each experiment, reduced_counts names the small counts",
          "[experiment][dong2015]") {
  std::vector<Json> trials{exp1_trial(6, 0.001), exp1_trial(7, 0.001), exp2_trial(0.9, 0, 0, 0.001)};
  for (int i = 0; i < 3; ++i) {
    Json r = exp2_trial(0.5, 1, static_cast<std::size_t>(i), 0.002);
    r["experiment"] = "exp2_control";
    trials.push_back(r);
  }
  trials.push_back(Json{{"error_m", 0.001}});                        // no experiment
  trials.push_back(Json{{"experiment", 5}, {"error_m", 0.001}});     // not a name
  trials.push_back(Json{{"experiment", "exp3"}, {"error_m", 0.001}});  // not one of ours
  const TrialCounts n = count_trials(trials);
  CHECK(n.exp1 == 2);
  CHECK(n.exp2 == 1);
  CHECK(n.exp2_control == 3);

  CHECK(reduced_counts(40, 25, 30).empty());
  CHECK(reduced_counts(100, 30, 31).empty());
  CHECK(reduced_counts(4, 25, 3) == std::vector<std::string>{"blocks 4 < 40", "training_trials 3 < 30"});
  CHECK(reduced_counts(39, 24, 29) ==
        std::vector<std::string>{"blocks 39 < 40", "sequences 24 < 25", "training_trials 29 < 30"});
}

TEST_CASE("dong2015: the figure tables and a check as JSON, null where a value is absent", "[experiment][dong2015]") {
  const std::vector<Fig2Row> fig2{Fig2Row{6, Stat{1, 0.5, std::nullopt}}, Fig2Row{7, Stat{2, 0.25, 0.125}}};
  CHECK(csv_text("fig2_within_trial.csv", fig2_columns(), fig2_table(fig2)) ==
        "duration_ticks,mean_error_m,sd_error_m,n\n6,0.5,,1\n7,0.25,0.125,2\n");
  Fig3Row with_eta;
  with_eta.switch_rate = 0.9;
  with_eta.tick = 6;
  with_eta.error_m = Stat{3, 0.75, 0.5};
  with_eta.mean_eta = 0.625;
  with_eta.eta_n = 3;
  Fig3Row without = with_eta;
  without.tick = 7;
  without.error_m = Stat{1, -0.25, std::nullopt};
  without.mean_eta.reset();
  CHECK(csv_text("fig3_memory_of_errors.csv", fig3_columns(), fig3_table({with_eta, without})) ==
        "switch_rate,tick,mean_error_m,sd_error_m,n,mean_eta\n0.9,6,0.75,0.5,3,0.625\n0.9,7,-0.25,,1,\n");

  Check c;
  c.name = "fig2_peak_window";
  c.detail = "ours";
  c.paper = "theirs";
  CHECK(check_json(c).dump() ==
        R"({"status":"skipped","passed":null,"margin":null,"margin_unit":"m","detail":"ours","paper":"theirs"})");
  c.status = Status::kFail;
  c.margin = -2.0;
  c.margin_unit = MarginUnit::kTicks;
  CHECK(check_json(c).dump() ==
        R"({"status":"fail","passed":false,"margin":-2.0,"margin_unit":"ticks","detail":"ours","paper":"theirs"})");
  c.status = Status::kPass;
  c.margin = 0.125;
  c.margin_unit = MarginUnit::kShare;
  CHECK(check_json(c)["passed"] == true);
  CHECK(check_json(c)["margin_unit"] == "share");
}

namespace {

// A small analysis by hand: Fig. 2 at two durations (1 and 2 mm), one check, one separation pair.
Analysis small_analysis() {
  Analysis a;
  a.fig2 = {Fig2Row{6, Stat{4, 0.001, 0.0005}}, Fig2Row{7, Stat{4, 0.002, 0.0005}}};
  a.fig2_summary = summarise_fig2(a.fig2, 7);
  Check c;
  c.name = "fig2_peak_window";
  c.status = Status::kFail;
  c.detail = "peak at t = 7";
  c.paper = "t = 23";
  c.margin = -3.0;
  c.margin_unit = MarginUnit::kTicks;
  a.checks = {c};
  a.failed_checks = 1;
  Separation p;
  p.label = "(a) 90 % − (b) 70 %";
  p.rate_high = 0.9;
  p.rate_low = 0.7;
  p.sequences_high = 3;
  p.sequences_low = 2;
  p.mean_diff = Interval{0.001, 0.0005, 0.0015};
  p.peak_diff = Interval{0.002, -0.001, 0.003};
  a.separation = {p};
  return a;
}

RunFacts small_facts() {
  RunFacts f;
  f.trials = 3;
  f.probe_rows = 5;
  f.counts = TrialCounts{2, 1, 0};
  f.interrupted = true;
  f.reduced = {"blocks 4 < 40"};
  f.min_duration = 6;
  f.max_duration = 7;
  f.probe_duration = 9;
  f.training_trials = 3;
  f.bootstrap_resamples = 10;
  f.separation_confidence = 0.9;
  f.bootstrap_seed = 7;
  return f;
}

}  // namespace

TEST_CASE("dong2015: summary_json from a hand-made analysis: its keys in order, the facts, nulls without Fig. 2",
          "[experiment][dong2015]") {
  const Json s = summary_json(small_analysis(), small_facts());
  std::vector<std::string> keys;
  for (const auto& [k, v] : s.items()) keys.push_back(k);
  CHECK(keys == std::vector<std::string>{"protocol", "interrupted", "trials", "exp1_trials", "exp2_trials",
                                         "exp2_control_trials", "probe_rows", "reduced_counts", "fig2", "fig3",
                                         "fig3_separation", "fig3_control", "checks", "checks_passed", "checks_failed",
                                         "checks_skipped", "passed", "reduced_counts_note"});
  CHECK(s["trials"] == 3);
  CHECK(s["exp1_trials"] == 2);
  CHECK(s["probe_rows"] == 5);
  CHECK(s["interrupted"] == true);
  CHECK(s["fig2"]["durations"] == 2);
  CHECK(s["fig2"]["peak_duration_ticks"] == 7);
  CHECK(s["fig2"]["peak_error_m"] == 0.002);
  CHECK(s["fig2"]["error_at_max_duration_m"] == 0.002);
  CHECK(s["fig2"]["max_duration_to_peak"] == 1.0);
  CHECK(s["fig3_separation"].dump() ==
        R"({"resamples":10,"confidence":0.9,"seed":7,"pairs":[{"pair":"(a) 90 % − (b) 70 %","rate_high":0.9,)"
        R"("rate_low":0.7,"sequences_high":3,"sequences_low":2,"mean_error_diff_m":{"estimate":0.001,"lo":0.0005,)"
        R"("hi":0.0015},"peak_error_diff_m":{"estimate":0.002,"lo":-0.001,"hi":0.003}}]})");
  CHECK(s["checks"]["fig2_peak_window"]["margin"] == -3.0);
  CHECK(s["checks_failed"] == 1);
  CHECK(s["reduced_counts_note"] ==
        "the order checks (fig3_peak_order, fig3_mean_order, fig3_separation and fig3_control_flat) are not "
        "meaningful at this size");

  RunFacts full = small_facts();
  full.reduced.clear();
  const Json empty = summary_json(Analysis{}, full);
  CHECK(empty["fig2"]["peak_duration_ticks"].is_null());
  CHECK(empty["fig2"]["share_overestimated"].is_null());
  CHECK(empty["fig3"]["curves"] == Json::array());
  CHECK(empty["reduced_counts"] == false);
  CHECK_FALSE(empty.contains("reduced_counts_note"));
}

TEST_CASE("dong2015: report_markdown from a hand-made analysis", "[experiment][dong2015]") {
  const std::string md = report_markdown(small_analysis(), small_facts());
  CHECK(md.rfind("# Dong, Franklin & Agrawal (2015): experiments 1 and 2\n\n"
                 "3 trials (exp1: 2, exp2: 1, exp2_control: 0), 5 probe samples. **The run was interrupted**: the "
                 "figures use the completed trials only.\n\n"
                 "**Result: not passed** (0 passed, 1 failed, 0 skipped).\n\n"
                 "**Reduced counts** (blocks 4 < 40; the paper: 40 blocks, 25 sequences per rate, 30 training lifts): "
                 "the order checks fig3_peak_order, fig3_mean_order, fig3_separation and fig3_control_flat are not "
                 "meaningful at this size.\n\n",
                 0) == 0);
  CHECK_THAT(md, Contains("| `fig2_peak_window` | peak at t = 7 | t = 23 | -3 ticks | fail |\n"));
  CHECK_THAT(md, Contains("| durations | 2 (6–7 ticks) | 60 (6–65) |\n"
                          "| peak | 2.00 mm at t = 7 | t = 23 |\n"
                          "| durations overestimated | 100.0 % | overestimation |\n"
                          "| error at t = 7 | 2.00 mm (1.00 × peak) | declines after the peak |\n"));
  CHECK_THAT(md, Contains("\n## Fig. 3: estimation with different memories of errors (exp2)\n\nNo exp2 probe data.\n"));
  CHECK_THAT(md, Contains("with 90 % percentile intervals from 10 bootstrap resamples of each rate's sequences (with "
                          "replacement; seed 7).\n\n"));
  CHECK_THAT(md, Contains("| (a) 90 % − (b) 70 % | 3, 2 | 1.000 mm | [0.500 mm, 1.500 mm] | 2.000 mm | [-1.000 mm, "
                          "3.000 mm] |\n"));
  const std::string end = "## Control: exp2's sequences with η fixed at 1 (exp2_control)\n\nNo exp2_control probe data.\n";
  CHECK(md.substr(md.size() - end.size()) == end);

  RunFacts plain = small_facts();
  plain.reduced.clear();
  plain.interrupted = false;
  const std::string none = report_markdown(Analysis{}, plain);
  CHECK(none.find("Reduced counts") == std::string::npos);
  CHECK(none.find("interrupted") == std::string::npos);
  CHECK_THAT(none, Contains("## Fig. 2: estimation without memory of errors (exp1)\n\nNo exp1 data.\n"));
  CHECK(none.find("Separation of adjacent curves") == std::string::npos);
}
