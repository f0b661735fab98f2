#include "lida/protocols/dong2015.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <lida/agent.hpp>
#include <lida/experiment.hpp>
#include <lida/plugin.hpp>

namespace lida::dong2015 {

namespace {

constexpr const char* kExp1 = "exp1";
constexpr const char* kExp2 = "exp2";

std::string num(double v) { return format_number(v); }

std::string fixed(double v, int digits) { return format_fixed(v, digits); }

std::string mm(double m) { return format_fixed(m * 1e3, 2) + " mm"; }

std::string percent(double share) { return fixed(share * 100.0, 1) + " %"; }

Json opt(const std::optional<double>& v) { return v ? Json(*v) : Json(); }

// A number field of a row, or nothing when it is absent or null.
std::optional<double> number_of(const Json& row, const char* key) {
  auto it = row.find(key);
  if (it == row.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// The estimate of one control step and the actual height at the moment it was emitted.
struct Sample {
  double estimate = 0.0;
  double actual = 0.0;
  std::optional<double> eta;
};

// Collects a trial's `trial_eta` event and its `estimate` events by lift tick. The actual tip
// height is read from the world when the estimate is emitted: the world advances after the
// tick's tasks, so both refer to the same instant.
class LiftSink final : public EventSink {
 public:
  LiftSink(const World& world, std::string field, std::string truth)
      : world_(world), field_(std::move(field)), truth_(std::move(truth)) {}

  bool wants(const std::string& kind) const override { return kind == "trial_eta" || kind == "estimate"; }

  void on_event(const Event& e) override {
    if (e.kind == "trial_eta") {
      if (!trial_eta_) trial_eta_ = e.data;
      return;
    }
    if (e.kind != "estimate") return;
    auto value = e.data.find(field_);
    auto lift = e.data.find("lift_ticks");
    if (value == e.data.end() || !value->is_number()) {
      if (bad_.empty()) bad_ = "an 'estimate' event at tick " + std::to_string(e.tick) + " has no number '" + field_ + "': " + e.data.dump();
      return;
    }
    if (lift == e.data.end() || !lift->is_number() || lift->get<double>() != std::floor(lift->get<double>())) {
      if (bad_.empty()) bad_ = "an 'estimate' event at tick " + std::to_string(e.tick) + " has no integer 'lift_ticks': " + e.data.dump();
      return;
    }
    Sample s;
    s.estimate = value->get<double>();
    s.actual = world_.truth_value(truth_);
    s.eta = number_of(e.data, "eta");
    last_lift_ = static_cast<std::int64_t>(lift->get<double>());
    if (last_lift_ >= 0) samples_[last_lift_] = s;
    if (last_lift_ == 0) started_ = true;
  }
  void clear() {
    trial_eta_.reset();
    samples_.clear();
    bad_.clear();
    started_ = false;
    last_lift_ = std::numeric_limits<std::int64_t>::min();
  }
  bool started() const { return started_; }
  // lift_ticks of the last estimate (very negative before any).
  std::int64_t last_lift() const { return last_lift_; }
  const std::string& bad() const { return bad_; }
  const std::optional<Json>& trial_eta() const { return trial_eta_; }
  const Sample* sample(std::int64_t lift_ticks) const {
    auto it = samples_.find(lift_ticks);
    return it == samples_.end() ? nullptr : &it->second;
  }

 private:
  const World& world_;
  std::string field_, truth_;
  std::optional<Json> trial_eta_;
  std::map<std::int64_t, Sample> samples_;
  std::string bad_;
  bool started_ = false;
  std::int64_t last_lift_ = std::numeric_limits<std::int64_t>::min();
};

struct SinkGuard {
  Agent& agent;
  EventSink* sink;
  ~SinkGuard() { agent.remove_sink(sink); }
};

std::string lift_text(std::int64_t lift) {
  return lift == std::numeric_limits<std::int64_t>::min() ? std::string("none yet") : std::to_string(lift);
}

Json check_json(const Check& c) {
  Json passed = c.status == Status::kSkipped ? Json() : Json(c.status == Status::kPass);
  return Json{{"status", to_string(c.status)}, {"passed", passed}, {"detail", c.detail}, {"paper", c.paper}};
}

Check make_check(std::string name, std::string paper) {
  Check c;
  c.name = std::move(name);
  c.paper = std::move(paper);
  return c;
}

Status status_of(bool ok) { return ok ? Status::kPass : Status::kFail; }

}  // namespace

// ---- columns, schedules ----------------------------------------------------------------------

const std::vector<std::string>& trial_columns() {
  static const std::vector<std::string> c{"experiment", "switch_rate", "sequence", "trial",      "object_mass_kg", "duration_ticks",
                                          "eta",        "n",           "s",        "estimated_m", "actual_m",       "error_m"};
  return c;
}
const std::vector<std::string>& fig2_columns() {
  static const std::vector<std::string> c{"duration_ticks", "mean_error_m", "sd_error_m", "n"};
  return c;
}
const std::vector<std::string>& fig3_columns() {
  static const std::vector<std::string> c{"switch_rate", "tick", "mean_error_m", "sd_error_m", "n", "mean_eta"};
  return c;
}
const std::vector<std::string>& probe_columns() {
  static const std::vector<std::string> c{"switch_rate", "sequence", "tick", "estimated_m", "actual_m", "error_m", "eta"};
  return c;
}

std::vector<std::int64_t> shuffled_block(std::int64_t min_duration, std::int64_t max_duration, Rng& rng) {
  std::vector<std::int64_t> out;
  for (std::int64_t d = min_duration; d <= max_duration; ++d) out.push_back(d);
  for (std::size_t i = out.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.below(i));
    std::swap(out[i - 1], out[j]);
  }
  return out;
}

std::vector<bool> object_sequence(std::size_t trials, double switch_rate, Rng& rng) {
  std::vector<bool> heavy;
  heavy.reserve(trials);
  for (std::size_t t = 0; t < trials; ++t) {
    if (t == 0)
      heavy.push_back(rng.below(2) == 1);
    else
      heavy.push_back(rng.uniform() < switch_rate ? !heavy.back() : heavy.back());
  }
  return heavy;
}

std::string rate_label(std::size_t index, double switch_rate) {
  std::string letter = index < 26 ? std::string(1, static_cast<char>('a' + index)) : std::to_string(index + 1);
  return "(" + letter + ") " + num(std::round(switch_rate * 100.0 * 1e6) / 1e6) + " %";
}

// ---- aggregation -----------------------------------------------------------------------------

Stat stat_of(const std::vector<double>& values) {
  Stat s;
  s.n = values.size();
  if (s.n == 0) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  return s;
}

std::vector<Fig2Row> aggregate_fig2(const std::vector<Json>& trials) {
  std::map<std::int64_t, std::vector<double>> by_duration;
  for (const auto& r : trials) {
    auto e = r.find("experiment");
    if (e == r.end() || !e->is_string() || e->get<std::string>() != kExp1) continue;
    const auto d = number_of(r, "duration_ticks");
    const auto err = number_of(r, "error_m");
    if (!d || !err) continue;
    by_duration[static_cast<std::int64_t>(*d)].push_back(*err);
  }
  std::vector<Fig2Row> out;
  for (const auto& [d, errors] : by_duration) out.push_back(Fig2Row{d, stat_of(errors)});
  return out;
}

std::vector<Fig3Row> aggregate_fig3(const std::vector<Json>& probe, const std::vector<double>& rates) {
  // rate index → tick → (errors, etas)
  std::vector<std::map<std::int64_t, std::pair<std::vector<double>, std::vector<double>>>> groups(rates.size());
  for (const auto& r : probe) {
    const auto rate = number_of(r, "switch_rate");
    const auto tick = number_of(r, "tick");
    const auto err = number_of(r, "error_m");
    if (!rate || !tick || !err) continue;
    const auto it = std::find(rates.begin(), rates.end(), *rate);
    if (it == rates.end()) continue;
    auto& g = groups[static_cast<std::size_t>(it - rates.begin())][static_cast<std::int64_t>(*tick)];
    g.first.push_back(*err);
    if (const auto eta = number_of(r, "eta")) g.second.push_back(*eta);
  }
  std::vector<Fig3Row> out;
  for (std::size_t i = 0; i < rates.size(); ++i)
    for (const auto& [tick, g] : groups[i]) {
      Fig3Row row;
      row.switch_rate = rates[i];
      row.tick = tick;
      row.error_m = stat_of(g.first);
      row.eta_n = g.second.size();
      if (!g.second.empty()) row.mean_eta = stat_of(g.second).mean;
      out.push_back(row);
    }
  return out;
}

// ---- figures and checks ----------------------------------------------------------------------

Fig2Summary summarise_fig2(const std::vector<Fig2Row>& rows, std::int64_t max_duration) {
  Fig2Summary s;
  s.durations = rows.size();
  if (rows.empty()) return s;
  const Fig2Row* peak = &rows.front();
  std::size_t over = 0;
  for (const auto& r : rows) {
    if (r.error_m.mean > peak->error_m.mean) peak = &r;
    if (r.error_m.mean > 0.0) ++over;
    if (r.duration_ticks == max_duration) s.error_at_max_m = r.error_m.mean;
  }
  s.peak_duration_ticks = peak->duration_ticks;
  s.peak_error_m = peak->error_m.mean;
  s.share_overestimated = static_cast<double>(over) / static_cast<double>(rows.size());
  if (s.error_at_max_m && s.peak_error_m != 0.0) s.max_to_peak = *s.error_at_max_m / s.peak_error_m;
  return s;
}

std::vector<Curve> summarise_fig3(const std::vector<Fig3Row>& rows, const std::vector<double>& rates) {
  std::vector<Curve> out;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    std::vector<const Fig3Row*> mine;
    for (const auto& r : rows)
      if (r.switch_rate == rates[i] && r.error_m.n > 0) mine.push_back(&r);
    if (mine.empty()) continue;
    std::sort(mine.begin(), mine.end(), [](const Fig3Row* a, const Fig3Row* b) { return a->tick < b->tick; });
    Curve c;
    c.switch_rate = rates[i];
    c.label = rate_label(i, rates[i]);
    const Fig3Row* peak = mine.front();
    double sum = 0.0, eta_sum = 0.0;
    std::size_t eta_n = 0;
    for (const Fig3Row* r : mine) {
      c.trials = std::max(c.trials, r->error_m.n);
      if (r->error_m.mean > peak->error_m.mean) peak = r;
      sum += r->error_m.mean;
      if (r->mean_eta) {
        eta_sum += *r->mean_eta * static_cast<double>(r->eta_n);
        eta_n += r->eta_n;
      }
    }
    c.peak_tick = peak->tick;
    c.peak_error_m = peak->error_m.mean;
    c.mean_error_m = sum / static_cast<double>(mine.size());
    c.final_tick = mine.back()->tick;
    c.final_error_m = mine.back()->error_m.mean;
    if (c.peak_error_m != 0.0) c.final_to_peak = c.final_error_m / c.peak_error_m;
    if (eta_n > 0) c.mean_eta = eta_sum / static_cast<double>(eta_n);
    out.push_back(std::move(c));
  }
  return out;
}

const char* to_string(Status s) {
  switch (s) {
    case Status::kPass: return "pass";
    case Status::kFail: return "fail";
    case Status::kSkipped: return "skipped";
  }
  return "?";
}

std::vector<Check> fig2_checks(const Fig2Summary& f, const CheckSettings& s) {
  Check over = make_check("fig2_overestimation", "Fig. 2: the hand location is overestimated (mean error > 0)");
  Check window = make_check("fig2_peak_window", "Fig. 2: the error peaks at t = 23");
  Check decline = make_check("fig2_decline", "Fig. 2: after the peak the error goes down");
  if (f.durations == 0) {
    over.detail = window.detail = decline.detail = "no exp1 data";
    return {over, window, decline};
  }
  over.status = status_of(f.share_overestimated >= s.overestimation_share);
  over.detail = "mean error > 0 at " + percent(f.share_overestimated) + " of " + std::to_string(f.durations) +
                " durations (need at least " + percent(s.overestimation_share) + ")";

  const auto peak = static_cast<double>(f.peak_duration_ticks);
  window.status = status_of(peak >= s.peak_min && peak <= s.peak_max);
  window.detail = "peak " + mm(f.peak_error_m) + " at t = " + std::to_string(f.peak_duration_ticks) + " (window [" +
                  num(s.peak_min) + ", " + num(s.peak_max) + "])";

  if (!f.error_at_max_m) {
    decline.detail = "no exp1 trials of the longest duration";
  } else {
    const bool ok = f.peak_error_m > 0.0 && *f.error_at_max_m <= s.decline_ratio * f.peak_error_m;
    decline.status = status_of(ok);
    decline.detail = "error at the longest duration " + mm(*f.error_at_max_m) +
                     (f.max_to_peak ? " = " + fixed(*f.max_to_peak, 2) + " × peak" : std::string()) + " (at most " +
                     num(s.decline_ratio) + " × peak " + mm(f.peak_error_m) + ")";
  }
  return {over, window, decline};
}

std::vector<Check> fig3_checks(const std::vector<Curve>& curves, const CheckSettings& s) {
  Check peak_order = make_check("fig3_peak_order", "Fig. 3: the peak error is largest at 90 % (a) and smallest at 10 % (e)");
  Check mean_order = make_check("fig3_mean_order", "Fig. 3: errors are smaller in more stable environments, (a) largest, (e) smallest");
  Check eta = make_check("fig3_eta_extremes", "η close to its minimum 0.5 at 90 % and close to its maximum 1.5 at 10 %");
  Check over = make_check("fig3_overestimation", "Fig. 3: every curve overestimates the hand location");
  Check decline = make_check("fig3_decline", "Fig. 3: (b)–(e) peak and then decline; (a) rises without a decline");

  // By decreasing switching rate.
  std::vector<const Curve*> sorted;
  for (const auto& c : curves) sorted.push_back(&c);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Curve* a, const Curve* b) { return a->switch_rate > b->switch_rate; });

  auto order_check = [&](Check& c, double Curve::*field, const char* what) {
    if (sorted.size() < 2) {
      c.detail = "needs the probe curves of two switching rates";
      return;
    }
    bool ok = true;
    std::string text = std::string(what) + " by decreasing rate:";
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      if (i > 0 && !(sorted[i]->*field < sorted[i - 1]->*field)) ok = false;
      text += " " + sorted[i]->label + " " + mm(sorted[i]->*field) + (i + 1 < sorted.size() ? ";" : "");
    }
    c.status = status_of(ok);
    c.detail = text + (ok ? " (strictly decreasing)" : " (not strictly decreasing)");
  };
  order_check(peak_order, &Curve::peak_error_m, "peak error");
  order_check(mean_order, &Curve::mean_error_m, "mean error");

  if (sorted.size() < 2) {
    eta.detail = "needs the probe curves of two switching rates";
  } else if (!sorted.front()->mean_eta || !sorted.back()->mean_eta) {
    eta.detail = "the probe trials report no η";
  } else {
    const double hi_rate_eta = *sorted.front()->mean_eta, lo_rate_eta = *sorted.back()->mean_eta;
    eta.status = status_of(hi_rate_eta < s.eta_low_max && lo_rate_eta > s.eta_high_min);
    eta.detail = "mean η " + fixed(hi_rate_eta, 3) + " at " + sorted.front()->label + " (need < " + num(s.eta_low_max) +
                 "), " + fixed(lo_rate_eta, 3) + " at " + sorted.back()->label + " (need > " + num(s.eta_high_min) + ")";
  }

  if (sorted.empty()) {
    over.detail = "no exp2 probe data";
  } else {
    std::string bad;
    for (const Curve* c : sorted)
      if (!(c->mean_error_m > 0.0)) bad += (bad.empty() ? "" : ", ") + c->label + " " + mm(c->mean_error_m);
    over.status = status_of(bad.empty());
    over.detail = bad.empty() ? "mean error > 0 on all " + std::to_string(sorted.size()) + " curves"
                              : "mean error <= 0 on " + bad;
  }

  if (sorted.size() < 2) {
    decline.detail = "needs the probe curves of two switching rates";
  } else {
    bool ok = true;
    std::string text;
    for (std::size_t i = 1; i < sorted.size(); ++i) {
      const Curve& c = *sorted[i];
      const bool declines = c.peak_error_m > 0.0 && c.peak_tick != c.final_tick &&
                            c.final_error_m <= s.fig3_decline_ratio * c.peak_error_m;
      ok = ok && declines;
      text += (text.empty() ? "" : "; ") + c.label + ": peak " + mm(c.peak_error_m) + " at t = " +
              std::to_string(c.peak_tick) + ", final " + mm(c.final_error_m) +
              (c.final_to_peak ? " (" + fixed(*c.final_to_peak, 2) + " × peak)" : std::string()) +
              (declines ? "" : " - no decline");
    }
    const Curve& a = *sorted.front();
    text += "; not required of " + a.label + ": peak at t = " + std::to_string(a.peak_tick) + ", final " +
            (a.final_to_peak ? fixed(*a.final_to_peak, 2) + " × peak" : mm(a.final_error_m));
    decline.status = status_of(ok);
    decline.detail = "final <= " + num(s.fig3_decline_ratio) + " × peak, peak before the last tick: " + text;
  }
  return {peak_order, mean_order, eta, over, decline};
}

Check slip_check(const std::vector<Json>& trials, const CheckSettings& s) {
  Check c = make_check("grasp_slip", "the physics: the object stays in the hand (slip <= " + format_fixed(s.max_slip_m * 1000.0, 1) +
                                         " mm at every tone)");
  std::optional<double> worst;
  std::size_t n = 0;
  for (const auto& r : trials) {
    const auto v = number_of(r, "slip_m");
    if (!v) continue;
    ++n;
    if (!worst || *v > *worst) worst = *v;
  }
  if (!worst) {
    c.detail = "no trial has a slip (the world has no slip_truth channel)";
    return c;
  }
  c.status = *worst <= s.max_slip_m ? Status::kPass : Status::kFail;
  c.detail = "largest slip " + format_fixed(*worst * 1000.0, 3) + " mm over " + std::to_string(n) + " trials";
  return c;
}

Analysis analyse(const std::vector<Json>& trials, const std::vector<Json>& probe, const std::vector<double>& rates,
                 std::int64_t max_duration, const CheckSettings& s) {
  Analysis a;
  a.fig2 = aggregate_fig2(trials);
  a.fig2_summary = summarise_fig2(a.fig2, max_duration);
  a.fig3 = aggregate_fig3(probe, rates);
  a.curves = summarise_fig3(a.fig3, rates);
  a.checks = fig2_checks(a.fig2_summary, s);
  for (auto& c : fig3_checks(a.curves, s)) a.checks.push_back(std::move(c));
  a.checks.push_back(slip_check(trials, s));
  for (const auto& c : a.checks) {
    if (c.status == Status::kPass) ++a.passed_checks;
    if (c.status == Status::kFail) ++a.failed_checks;
    if (c.status == Status::kSkipped) ++a.skipped_checks;
  }
  a.passed = a.failed_checks == 0 && a.passed_checks > 0;
  return a;
}

// ---- the protocol ----------------------------------------------------------------------------

Manifest Dong2015Protocol::manifest() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return ManifestBuilder("dong2015", TypeKind::Protocol,
                         "Dong, Franklin & Agrawal (2015), Sect. 4.3-4.4: lifts stopped by a tone; the estimated "
                         "gripper-tip height against the actual one. exp1: blocks of lift durations without memory of "
                         "errors (Fig. 2); exp2: training sequences with a light or heavy object switching at a given "
                         "rate, then a heavy probe lift recorded every tick (Fig. 3).")
      .param_strings("experiments", std::vector<std::string>{kExp1, kExp2},
                     "which experiments to run: exp1 (Fig. 2), exp2 (Fig. 3), or both; one condition each")
      .param_strings("exp1_overrides",
                     std::vector<std::string>{"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1.0"},
                     "agent overrides (key.path=value) of the exp1 condition")
      .param_strings("exp2_overrides", std::vector<std::string>{}, "agent overrides (key.path=value) of the exp2 condition")
      .param_int("blocks", 40, 1, 1000000, "exp1: units, each one block of every duration in a shuffled order")
      .param_int("min_duration", 6, 1, 1000000,
                 "the shortest lift (exp1) and the first recorded tick of the probe (exp2); lift ticks count from 0 at the first lift step",
                 "ticks")
      .param_int("max_duration", 65, 1, 1000000, "exp1: the longest lift", "ticks")
      .param_double("exp1_mass_kg", 0.3, 1e-9, 1e6, "exp1: the object's mass", "kg")
      .param_doubles("switch_rates", std::vector<double>{0.9, 0.7, 0.5, 0.3, 0.1}, -kInf, kInf,
                     "exp2: the probabilities, each in [0, 1], that the next training object is the other one; "
                     "curves (a), (b), ... in this order")
      .param_int("sequences", 25, 1, 1000000, "exp2: units (training + probe sequences) per switching rate")
      .param_int("training_trials", 30, 0, 1000000, "exp2: training lifts per sequence, light or heavy object")
      .param_int("training_duration", 65, 1, 1000000, "exp2: the duration of each training and washout lift", "ticks")
      .param_int("washout_trials", 0, 0, 1000000, "exp2: lifts with the washout object between training and probe")
      .param_double("light_mass_kg", 0.1, 1e-9, 1e6, "exp2: the lighter object", "kg")
      .param_double("heavy_mass_kg", 0.3, 1e-9, 1e6, "exp2: the heavier object (also the probe's)", "kg")
      .param_double("washout_mass_kg", 0.2, 1e-9, 1e6, "exp2: the washout object", "kg")
      .param_int("probe_duration", 65, 1, 1000000, "exp2: the probe lift's duration; recorded from min_duration to here",
                 "ticks")
      .param_int("after_tone_ticks", 2, 0, 1000000,
                 "ticks run after the tone before the feedback is shown (the agent selects hold on the tick after it "
                 "hears the tone; what the trial records is fixed at the tone)",
                 "ticks")
      .param_int("setup_timeout_ticks", 600, 1, 100000000,
                 "ticks to wait for the first lift step (and for each next lift tick) before giving up", "ticks")
      .param_string("truth", std::string("tip.z"), "the world's ground-truth channel of the gripper-tip height")
      .param_string("estimate_field", std::string("tip_z"), "the field of the 'estimate' event with the estimated height")
      .param_string("tone_signal", std::string("tone"), "the world's experimenter signal of the stop tone (1 on, 0 off)")
      .param_string("feedback_signal", std::string("feedback.tip_z"),
                    "the world's experimenter signal that shows the actual tip height after a trial (NaN clears)")
      .param_double("overestimation_share", 0.9, 0.0, 1.0,
                    "check fig2_overestimation: the share of durations with a mean error > 0")
      .param_doubles("peak_window", std::vector<double>{10.0, 40.0}, 0.0, kInf,
                     "check fig2_peak_window: the peak duration lies in [min, max]", "ticks")
      .param_double("decline_ratio", 0.7, 0.0, kInf, "check fig2_decline: the error at max_duration is at most this × the peak")
      .param_double("eta_low_max", 0.65, -kInf, kInf, "check fig3_eta_extremes: mean η below this at the highest rate")
      .param_double("eta_high_min", 1.35, -kInf, kInf, "check fig3_eta_extremes: mean η above this at the lowest rate")
      .param_double("max_slip_m", 0.002, 0.0, kInf, "check grasp_slip: the largest slip of the object in the hand at a tone",
                    "m")
      .param_string("slip_truth", std::string("object.slip"),
                    "the world's ground-truth channel of the object's slip in the hand, read at each tone (\"\": none)")
      .param_double("fig3_decline_ratio", 0.9, 0.0, kInf,
                    "check fig3_decline: every curve but the highest rate's ends at most this × its peak")
      .build();
}

void Dong2015Protocol::configure(const Params& p, Diagnostics& diag) {
  exp1_overrides_ = p.get_strings("exp1_overrides");
  exp2_overrides_ = p.get_strings("exp2_overrides");
  blocks_ = p.get_int("blocks");
  min_duration_ = p.get_int("min_duration");
  max_duration_ = p.get_int("max_duration");
  exp1_mass_kg_ = p.get_double("exp1_mass_kg");
  switch_rates_ = p.get_doubles("switch_rates");
  sequences_ = p.get_int("sequences");
  training_trials_ = p.get_int("training_trials");
  training_duration_ = p.get_int("training_duration");
  washout_trials_ = p.get_int("washout_trials");
  light_mass_kg_ = p.get_double("light_mass_kg");
  heavy_mass_kg_ = p.get_double("heavy_mass_kg");
  washout_mass_kg_ = p.get_double("washout_mass_kg");
  probe_duration_ = p.get_int("probe_duration");
  after_tone_ticks_ = p.get_int("after_tone_ticks");
  setup_timeout_ticks_ = p.get_int("setup_timeout_ticks");
  truth_ = p.get_string("truth");
  estimate_field_ = p.get_string("estimate_field");
  tone_signal_ = p.get_string("tone_signal");
  feedback_signal_ = p.get_string("feedback_signal");
  checks_.overestimation_share = p.get_double("overestimation_share");
  checks_.decline_ratio = p.get_double("decline_ratio");
  checks_.eta_low_max = p.get_double("eta_low_max");
  checks_.eta_high_min = p.get_double("eta_high_min");
  checks_.fig3_decline_ratio = p.get_double("fig3_decline_ratio");
  checks_.max_slip_m = p.get_double("max_slip_m");
  slip_truth_ = p.get_string("slip_truth");

  // The experiments, always in the order exp1, exp2.
  const auto& names = p.get_strings("experiments");
  experiments_.clear();
  if (names.empty()) diag.add(p.error("experiments", "needs at least one of exp1, exp2"));
  bool exp1 = false, exp2 = false;
  for (const auto& n : names) {
    bool& seen = n == kExp1 ? exp1 : exp2;
    if (n != kExp1 && n != kExp2) {
      diag.add(p.error("experiments", "unknown experiment \"" + n + "\" (expected exp1 or exp2)"));
    } else if (seen) {
      diag.add(p.error("experiments", "\"" + n + "\" is listed twice"));
    } else {
      seen = true;
    }
  }
  if (exp1) experiments_.push_back(Experiment::kExp1);
  if (exp2) experiments_.push_back(Experiment::kExp2);

  for (const char* key : {"exp1_overrides", "exp2_overrides"})
    for (const auto& o : p.get_strings(key))
      if (o.find('=') == std::string::npos || o.front() == '=')
        diag.add(p.error(key, "expected key.path=value, got \"" + o + "\""));

  if (min_duration_ > max_duration_)
    diag.add(p.error("min_duration", "must not exceed max_duration (" + std::to_string(min_duration_) + " > " +
                                         std::to_string(max_duration_) + ")"));
  if (min_duration_ > probe_duration_)
    diag.add(p.error("probe_duration", "must be at least min_duration (" + std::to_string(probe_duration_) + " < " +
                                           std::to_string(min_duration_) + ")"));
  if (switch_rates_.empty()) diag.add(p.error("switch_rates", "needs at least one switching rate"));
  for (std::size_t i = 0; i < switch_rates_.size(); ++i) {
    const double r = switch_rates_[i];
    if (!(r >= 0.0 && r <= 1.0))
      diag.add(p.error("switch_rates", "switching rate " + num(r) + " (item " + std::to_string(i) + ") is not in [0, 1]"));
    for (std::size_t j = 0; j < i; ++j)
      if (switch_rates_[j] == r) diag.add(p.error("switch_rates", "switching rate " + num(r) + " is listed twice"));
  }
  const auto& window = p.get_doubles("peak_window");
  if (window.size() != 2 || window[0] > window[1]) {
    diag.add(p.error("peak_window", "expected [min, max] with min <= max"));
  } else {
    checks_.peak_min = window[0];
    checks_.peak_max = window[1];
  }
  if (!(checks_.eta_low_max <= checks_.eta_high_min))
    diag.add(p.error("eta_low_max", "must not exceed eta_high_min (" + num(checks_.eta_high_min) + ")"));
  for (const char* key : {"truth", "estimate_field", "tone_signal", "feedback_signal"})
    if (p.get_string(key).empty()) diag.add(p.error(key, "must not be empty"));
}

std::vector<std::pair<std::string, std::vector<std::string>>> Dong2015Protocol::conditions() const {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (Experiment e : experiments_)
    out.emplace_back(e == Experiment::kExp1 ? kExp1 : kExp2, e == Experiment::kExp1 ? exp1_overrides_ : exp2_overrides_);
  return out;
}

std::size_t Dong2015Protocol::units(std::size_t condition) const {
  if (experiments_.at(condition) == Experiment::kExp1) return static_cast<std::size_t>(blocks_);
  return switch_rates_.size() * static_cast<std::size_t>(sequences_);
}

std::size_t Dong2015Protocol::trials_per_unit(std::size_t condition) const {
  if (experiments_.at(condition) == Experiment::kExp1) return static_cast<std::size_t>(max_duration_ - min_duration_ + 1);
  return static_cast<std::size_t>(training_trials_ + washout_trials_ + 1);
}

void Dong2015Protocol::run_unit(std::size_t unit, UnitRunner& runner) {
  Agent& agent = runner.agent();
  World* world = agent.world();
  if (world == nullptr)
    throw ConfigError("protocol dong2015: the agent file '" + agent.config().file + "' has no world");
  world->truth_value(truth_);  // throws ConfigError naming the channels there are
  if (!slip_truth_.empty()) world->truth_value(slip_truth_);
  const std::size_t tone = world->signal_index(tone_signal_);
  const std::size_t feedback = world->signal_index(feedback_signal_);

  const Experiment exp = experiments_.at(runner.condition());
  LiftSink sink(*world, estimate_field_, truth_);
  agent.add_sink(&sink);
  SinkGuard guard{agent, &sink};

  std::size_t trial = 0;  // index within the unit, for messages
  auto where = [&] {
    return "protocol dong2015: condition '" + runner.condition_label() + "', unit " + std::to_string(unit) + ", trial " +
           std::to_string(trial) + ": ";
  };
  auto tick = [&] {
    agent.run_ticks(1);
    if (!sink.bad().empty()) throw RuntimeError(where() + sink.bad());
  };
  // Runs single ticks until `done`, at most setup_timeout_ticks of them.
  auto await = [&](auto done, const std::string& what) {
    for (std::int64_t n = 0; !done(); ++n) {
      if (n >= setup_timeout_ticks_)
        throw RuntimeError(where() + "gave up after " + std::to_string(setup_timeout_ticks_) + " ticks waiting for " + what +
                           " (last lift_ticks: " + lift_text(sink.last_lift()) + ")");
      tick();
    }
  };

  struct Outcome {
    Json eta, n, s;
    Sample at_tone;
    Json slip;  // the slip truth at the tone, null without a slip_truth
  };
  // One trial: start it, wait for the first lift step, sound the tone so that it is heard on
  // the tick whose estimate has lift_ticks == duration, let the agent stop, show the feedback.
  auto run_trial = [&](double mass, std::int64_t duration, bool clear) {
    TrialSettings settings;
    settings.seed = runner.rng().next_u64();
    settings.values = {{"object.mass", mass}, {"start.grasped", 1.0}};
    sink.clear();  // before begin_trial: the trial_eta event may come with the reset
    runner.begin_trial(settings, clear);
    world->signal(tone, 0.0);
    await([&] { return sink.started(); }, "the first lift step (an 'estimate' event with lift_ticks == 0)");
    await([&] { return sink.last_lift() >= duration - 1; },
          "an 'estimate' event with lift_ticks == " + std::to_string(duration - 1));
    if (sink.last_lift() != duration - 1)
      throw RuntimeError(where() + "lift_ticks went from below " + std::to_string(duration - 1) + " to " +
                         std::to_string(sink.last_lift()) + " in one tick; the tone needs one estimate per lift tick");
    world->signal(tone, 1.0);
    await([&] { return sink.last_lift() >= duration; }, "an 'estimate' event with lift_ticks == " + std::to_string(duration));
    const Sample* s = sink.sample(duration);
    if (s == nullptr || sink.last_lift() != duration)
      throw RuntimeError(where() + "no 'estimate' event with lift_ticks == " + std::to_string(duration) +
                         " on the tick of the tone (got lift_ticks " + lift_text(sink.last_lift()) + ")");
    Outcome out;
    out.at_tone = *s;
    if (!slip_truth_.empty()) out.slip = world->truth_value(slip_truth_);
    if (after_tone_ticks_ > 0) {
      agent.run_ticks(after_tone_ticks_);
      if (!sink.bad().empty()) throw RuntimeError(where() + sink.bad());
    }
    world->signal(feedback, out.at_tone.actual);
    agent.run_ticks(2);
    world->signal(tone, 0.0);
    world->signal(feedback, std::numeric_limits<double>::quiet_NaN());
    const Json te = sink.trial_eta().value_or(Json::object());
    auto field = [&](const char* key) {
      auto it = te.find(key);
      return it != te.end() && it->is_number() ? *it : Json();
    };
    out.eta = field("eta");
    if (out.eta.is_null() && out.at_tone.eta) out.eta = *out.at_tone.eta;  // no trial_eta: the estimate's η
    out.n = field("n");
    out.s = field("s");
    return out;
  };
  auto record_trial = [&](const Json& rate, std::size_t sequence, double mass, std::int64_t duration, const Outcome& o) {
    Json row;
    row["experiment"] = exp == Experiment::kExp1 ? kExp1 : kExp2;
    row["switch_rate"] = rate;
    row["sequence"] = sequence;
    row["trial"] = trial;
    row["object_mass_kg"] = mass;
    row["duration_ticks"] = duration;
    row["eta"] = o.eta;
    row["n"] = o.n;
    row["s"] = o.s;
    row["estimated_m"] = o.at_tone.estimate;
    row["actual_m"] = o.at_tone.actual;
    row["error_m"] = o.at_tone.estimate - o.at_tone.actual;
    row["slip_m"] = o.slip;  // not a column of trials.csv: the grasp_slip check reads it
    runner.record("trials", std::move(row));
    runner.trial_done();
  };

  if (exp == Experiment::kExp1) {
    const std::vector<std::int64_t> block = shuffled_block(min_duration_, max_duration_, runner.rng());
    for (trial = 0; trial < block.size() && !runner.interrupted(); ++trial) {
      const Outcome o = run_trial(exp1_mass_kg_, block[trial], true);
      record_trial(Json(), unit, exp1_mass_kg_, block[trial], o);
    }
    return;
  }

  const auto [rate_index, sequence] = exp2_unit(unit, static_cast<std::size_t>(sequences_));
  const double rate = switch_rates_.at(rate_index);
  const auto training = static_cast<std::size_t>(training_trials_);
  const auto washout = static_cast<std::size_t>(washout_trials_);
  const std::vector<bool> heavy = object_sequence(training, rate, runner.rng());
  const std::size_t total = training + washout + 1;
  for (trial = 0; trial < total && !runner.interrupted(); ++trial) {
    const bool probe = trial == total - 1;
    const double mass = trial < training ? (heavy[trial] ? heavy_mass_kg_ : light_mass_kg_)
                        : probe          ? heavy_mass_kg_
                                         : washout_mass_kg_;
    const std::int64_t duration = probe ? probe_duration_ : training_duration_;
    const Outcome o = run_trial(mass, duration, trial == 0);
    if (probe) {
      for (std::int64_t t = min_duration_; t <= probe_duration_; ++t) {
        const Sample* s = sink.sample(t);
        if (s == nullptr)
          throw RuntimeError(where() + "the probe lift has no 'estimate' event with lift_ticks == " + std::to_string(t));
        Json row;
        row["switch_rate"] = rate;
        row["sequence"] = sequence;
        row["tick"] = t;
        row["estimated_m"] = s->estimate;
        row["actual_m"] = s->actual;
        row["error_m"] = s->estimate - s->actual;
        row["eta"] = s->eta ? Json(*s->eta) : o.eta;
        runner.record("probe", std::move(row));
      }
    }
    record_trial(Json(rate), sequence, mass, duration, o);
  }
}

Json Dong2015Protocol::write_outputs(const ExperimentData& data, OutputDir& out) {
  const std::vector<Json> none;
  auto table = [&](const char* name) -> const std::vector<Json>& {
    auto it = data.tables.find(name);
    return it == data.tables.end() ? none : it->second;
  };
  const std::vector<Json>& trials = table("trials");
  const std::vector<Json>& probe = table("probe");
  const Analysis a = analyse(trials, probe, switch_rates_, max_duration_, checks_);

  std::size_t exp1_trials = 0, exp2_trials = 0;
  for (const auto& r : trials) {
    auto e = r.find("experiment");
    if (e == r.end() || !e->is_string()) continue;
    if (e->get<std::string>() == kExp1) ++exp1_trials;
    if (e->get<std::string>() == kExp2) ++exp2_trials;
  }

  out.write_csv("trials.csv", trial_columns(), trials);
  out.write_csv("probe.csv", probe_columns(), probe);
  std::vector<Json> fig2_rows, fig3_rows;
  for (const auto& r : a.fig2)
    fig2_rows.push_back(Json{{"duration_ticks", r.duration_ticks}, {"mean_error_m", r.error_m.mean},
                             {"sd_error_m", opt(r.error_m.sd)}, {"n", r.error_m.n}});
  for (const auto& r : a.fig3)
    fig3_rows.push_back(Json{{"switch_rate", r.switch_rate}, {"tick", r.tick}, {"mean_error_m", r.error_m.mean},
                             {"sd_error_m", opt(r.error_m.sd)}, {"n", r.error_m.n}, {"mean_eta", opt(r.mean_eta)}});
  out.write_csv("fig2_within_trial.csv", fig2_columns(), fig2_rows);
  out.write_csv("fig3_memory_of_errors.csv", fig3_columns(), fig3_rows);

  const Fig2Summary& f2 = a.fig2_summary;
  const bool has_fig2 = f2.durations > 0;
  Json fig2{{"durations", f2.durations},
            {"peak_duration_ticks", has_fig2 ? Json(f2.peak_duration_ticks) : Json()},
            {"peak_error_m", has_fig2 ? Json(f2.peak_error_m) : Json()},
            {"share_overestimated", has_fig2 ? Json(f2.share_overestimated) : Json()},
            {"error_at_max_duration_m", opt(f2.error_at_max_m)},
            {"max_duration_to_peak", opt(f2.max_to_peak)},
            {"paper", "overestimation; peak at t = 23, then a decline"}};
  Json curves = Json::array();
  for (const auto& c : a.curves)
    curves.push_back(Json{{"label", c.label},
                          {"switch_rate", c.switch_rate},
                          {"probe_trials", c.trials},
                          {"mean_eta", opt(c.mean_eta)},
                          {"peak_tick", c.peak_tick},
                          {"peak_error_m", c.peak_error_m},
                          {"mean_error_m", c.mean_error_m},
                          {"final_tick", c.final_tick},
                          {"final_error_m", c.final_error_m},
                          {"final_to_peak", opt(c.final_to_peak)}});
  Json checks = Json::object();
  Json brief_checks = Json::object();
  for (const auto& c : a.checks) {
    checks[c.name] = check_json(c);
    brief_checks[c.name] = to_string(c.status);
  }
  Json summary{{"protocol", "dong2015"},
               {"interrupted", data.interrupted},
               {"trials", trials.size()},
               {"exp1_trials", exp1_trials},
               {"exp2_trials", exp2_trials},
               {"probe_rows", probe.size()},
               {"fig2", fig2},
               {"fig3", Json{{"curves", curves},
                             {"paper", "errors smaller in more stable environments: (a) 90 % largest, (e) 10 % smallest; "
                                       "η near 0.5 at 90 %, near 1.5 at 10 %; (b)-(e) peak and decline, (a) rises"}}},
               {"checks", checks},
               {"checks_passed", a.passed_checks},
               {"checks_failed", a.failed_checks},
               {"checks_skipped", a.skipped_checks},
               {"passed", a.passed}};
  out.write_json("summary.json", summary);

  // report.md
  std::ostringstream md;
  md << "# Dong, Franklin & Agrawal (2015): experiments 1 and 2\n\n";
  md << trials.size() << " trials (exp1: " << exp1_trials << ", exp2: " << exp2_trials << "), " << probe.size()
     << " probe samples.";
  if (data.interrupted) md << " **The run was interrupted**: the figures use the completed trials only.";
  md << "\n\n**Result: " << (a.passed ? "passed" : "not passed") << "** (" << a.passed_checks << " passed, "
     << a.failed_checks << " failed, " << a.skipped_checks << " skipped).\n\n";
  md << "The plots are next to this report: `fig2.png` (Fig. 2, exp1) and `fig3.png` (Fig. 3, exp2); the data are in "
        "`fig2_within_trial.csv`, `fig3_memory_of_errors.csv`, `trials.csv` and `probe.csv`.\n\n";
  md << "## Checks\n\n| check | ours | paper | result |\n|---|---|---|---|\n";
  for (const auto& c : a.checks)
    md << "| `" << c.name << "` | " << c.detail << " | " << c.paper << " | " << to_string(c.status) << " |\n";
  md << "\n## Fig. 2: estimation without memory of errors (exp1)\n\n";
  if (!has_fig2) {
    md << "No exp1 data.\n";
  } else {
    md << "| | ours | paper |\n|---|---|---|\n";
    md << "| durations | " << f2.durations << " (" << a.fig2.front().duration_ticks << "–" << a.fig2.back().duration_ticks
       << " ticks) | 60 (6–65) |\n";
    md << "| peak | " << mm(f2.peak_error_m) << " at t = " << f2.peak_duration_ticks << " | t = 23 |\n";
    md << "| durations overestimated | " << percent(f2.share_overestimated) << " | overestimation |\n";
    md << "| error at t = " << max_duration_ << " | "
       << (f2.error_at_max_m ? mm(*f2.error_at_max_m) + (f2.max_to_peak ? " (" + fixed(*f2.max_to_peak, 2) + " × peak)" : "")
                             : std::string("no data"))
       << " | declines after the peak |\n";
  }
  md << "\n## Fig. 3: estimation with different memories of errors (exp2)\n\n";
  if (a.curves.empty()) {
    md << "No exp2 probe data.\n";
  } else {
    md << "Probe lift with the heavy object after " << training_trials_ << " training lifts";
    if (washout_trials_ > 0) md << " and " << washout_trials_ << " washout lifts";
    md << "; errors recorded at ticks " << min_duration_ << "–" << probe_duration_ << ".\n\n";
    md << "| curve | probe trials | mean η | peak | mean error | final (t = " << probe_duration_
       << ") | final / peak |\n|---|---|---|---|---|---|---|\n";
    for (const auto& c : a.curves)
      md << "| " << c.label << " | " << c.trials << " | " << (c.mean_eta ? fixed(*c.mean_eta, 3) : std::string("-"))
         << " | " << mm(c.peak_error_m) << " at t = " << c.peak_tick << " | " << mm(c.mean_error_m) << " | "
         << mm(c.final_error_m) << " | " << (c.final_to_peak ? fixed(*c.final_to_peak, 2) : std::string("-")) << " |\n";
    md << "\nPaper: (a) 90 % largest, (e) 10 % smallest; η near 0.5 at 90 % and near 1.5 at 10 %; (b)–(e) peak and "
          "then decline, (a) rises without a decline.\n";
  }
  out.write_text("report.md", md.str());

  Json brief{{"trials", trials.size()}, {"interrupted", data.interrupted}};
  brief["fig2_peak_duration_ticks"] = fig2["peak_duration_ticks"];
  brief["fig2_peak_error_m"] = fig2["peak_error_m"];
  brief["checks"] = brief_checks;
  brief["passed"] = a.passed;
  return brief;
}

}  // namespace lida::dong2015

LIDA_PLUGIN(dong2015, registry) {
  registry.add_protocol(lida::dong2015::Dong2015Protocol::manifest(),
                        [] { return std::make_unique<lida::dong2015::Dong2015Protocol>(); });
}
