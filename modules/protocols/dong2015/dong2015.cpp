#include "lida/protocols/dong2015.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include <lida/agent.hpp>
#include <lida/format.hpp>
#include <lida/plugin.hpp>

namespace lida::dong2015 {

namespace {

constexpr const char* kExp1 = "exp1";
constexpr const char* kExp2 = "exp2";
constexpr const char* kExp2Control = "exp2_control";

const char* experiment_name(Experiment e) {
  switch (e) {
    case Experiment::kExp1: return kExp1;
    case Experiment::kExp2: return kExp2;
    case Experiment::kExp2Control: return kExp2Control;
  }
  return "?";
}

// The row belongs to `experiment` (a row without the field counts as exp2's).
bool of_experiment(const Json& row, const std::string& experiment) {
  auto e = row.find("experiment");
  if (e == row.end() || e->is_null()) return experiment == kExp2;
  return e->is_string() && e->get<std::string>() == experiment;
}

std::string num(double v) { return format_number(v); }

std::string fixed(double v, int digits) { return format_fixed(v, digits); }

std::string mm(double m) { return format_fixed(m * 1e3, 2) + " mm"; }

std::string mm3(double m) { return format_fixed(m * 1e3, 3) + " mm"; }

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
  return Json{{"status", to_string(c.status)}, {"passed", passed},
              {"margin", opt(c.margin)},       {"margin_unit", to_string(c.margin_unit)},
              {"detail", c.detail},            {"paper", c.paper}};
}

Check make_check(std::string name, std::string paper) {
  Check c;
  c.name = std::move(name);
  c.paper = std::move(paper);
  return c;
}

Status status_of(bool ok) { return ok ? Status::kPass : Status::kFail; }

// Sets a check's status and margin.
void conclude(Check& c, bool ok, double margin, MarginUnit unit) {
  c.status = status_of(ok);
  c.margin = margin;
  c.margin_unit = unit;
}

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
  static const std::vector<std::string> c{"experiment", "switch_rate", "sequence", "tick", "estimated_m", "actual_m", "error_m", "eta"};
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

Rng sequence_rng(std::uint64_t seed, std::size_t rate_index, std::size_t sequence) {
  return Rng(seed).derive("exp2 sequences").derive(static_cast<std::uint64_t>(rate_index)).derive(static_cast<std::uint64_t>(sequence));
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

std::vector<Fig3Row> aggregate_fig3(const std::vector<Json>& probe, const std::vector<double>& rates,
                                    const std::string& experiment) {
  // rate index → tick → (errors, etas)
  std::vector<std::map<std::int64_t, std::pair<std::vector<double>, std::vector<double>>>> groups(rates.size());
  for (const auto& r : probe) {
    if (!of_experiment(r, experiment)) continue;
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

const char* to_string(MarginUnit u) {
  switch (u) {
    case MarginUnit::kMetres: return "m";
    case MarginUnit::kTicks: return "ticks";
    case MarginUnit::kShare: return "share";
    case MarginUnit::kEta: return "eta";
  }
  return "?";
}

std::string margin_text(const Check& c) {
  if (!c.margin) return "-";
  const double m = *c.margin;
  switch (c.margin_unit) {
    case MarginUnit::kMetres: return mm3(m);
    case MarginUnit::kTicks: return num(m) + " ticks";
    case MarginUnit::kShare: return fixed(m * 100.0, 1) + " % points";
    case MarginUnit::kEta: return fixed(m, 3);
  }
  return "-";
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
  conclude(over, f.share_overestimated >= s.overestimation_share, f.share_overestimated - s.overestimation_share,
           MarginUnit::kShare);
  over.detail = "mean error > 0 at " + percent(f.share_overestimated) + " of " + std::to_string(f.durations) +
                " durations (need at least " + percent(s.overestimation_share) + ")";

  const auto peak = static_cast<double>(f.peak_duration_ticks);
  conclude(window, peak >= s.peak_min && peak <= s.peak_max, std::min(peak - s.peak_min, s.peak_max - peak),
           MarginUnit::kTicks);
  window.detail = "peak " + mm(f.peak_error_m) + " at t = " + std::to_string(f.peak_duration_ticks) + " (window [" +
                  num(s.peak_min) + ", " + num(s.peak_max) + "])";

  if (!f.error_at_max_m) {
    decline.detail = "no exp1 trials of the longest duration";
  } else {
    const bool ok = f.peak_error_m > 0.0 && *f.error_at_max_m <= s.decline_ratio * f.peak_error_m;
    const double m = s.decline_ratio * f.peak_error_m - *f.error_at_max_m;
    conclude(decline, ok, ok ? m : -std::abs(m), MarginUnit::kMetres);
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
    double smallest = std::numeric_limits<double>::infinity();  // the smallest adjacent difference
    std::string text = std::string(what) + " by decreasing rate:";
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      if (i > 0) {
        if (!(sorted[i]->*field < sorted[i - 1]->*field)) ok = false;
        smallest = std::min(smallest, sorted[i - 1]->*field - sorted[i]->*field);
      }
      text += " " + sorted[i]->label + " " + mm(sorted[i]->*field) + (i + 1 < sorted.size() ? ";" : "");
    }
    conclude(c, ok, smallest, MarginUnit::kMetres);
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
    conclude(eta, hi_rate_eta < s.eta_low_max && lo_rate_eta > s.eta_high_min,
             std::min(s.eta_low_max - hi_rate_eta, lo_rate_eta - s.eta_high_min), MarginUnit::kEta);
    eta.detail = "mean η " + fixed(hi_rate_eta, 3) + " at " + sorted.front()->label + " (need < " + num(s.eta_low_max) +
                 "), " + fixed(lo_rate_eta, 3) + " at " + sorted.back()->label + " (need > " + num(s.eta_high_min) + ")";
  }

  if (sorted.empty()) {
    over.detail = "no exp2 probe data";
  } else {
    std::string bad;
    double smallest = std::numeric_limits<double>::infinity();
    for (const Curve* c : sorted) {
      smallest = std::min(smallest, c->mean_error_m);
      if (!(c->mean_error_m > 0.0)) bad += (bad.empty() ? "" : ", ") + c->label + " " + mm(c->mean_error_m);
    }
    conclude(over, bad.empty(), smallest, MarginUnit::kMetres);
    over.detail = bad.empty() ? "mean error > 0 on all " + std::to_string(sorted.size()) + " curves"
                              : "mean error <= 0 on " + bad;
  }

  if (sorted.size() < 2) {
    decline.detail = "needs the probe curves of two switching rates";
  } else {
    bool ok = true;
    double smallest = std::numeric_limits<double>::infinity();
    std::string text;
    for (std::size_t i = 1; i < sorted.size(); ++i) {
      const Curve& c = *sorted[i];
      const bool declines = c.peak_error_m > 0.0 && c.peak_tick != c.final_tick &&
                            c.final_error_m <= s.fig3_decline_ratio * c.peak_error_m;
      ok = ok && declines;
      const double m = s.fig3_decline_ratio * c.peak_error_m - c.final_error_m;
      smallest = std::min(smallest, declines ? m : -std::abs(m));  // a failing curve has a negative margin
      text += (text.empty() ? "" : "; ") + c.label + ": peak " + mm(c.peak_error_m) + " at t = " +
              std::to_string(c.peak_tick) + ", final " + mm(c.final_error_m) +
              (c.final_to_peak ? " (" + fixed(*c.final_to_peak, 2) + " × peak)" : std::string()) +
              (declines ? "" : " - no decline");
    }
    const Curve& a = *sorted.front();
    text += "; not required of " + a.label + ": peak at t = " + std::to_string(a.peak_tick) + ", final " +
            (a.final_to_peak ? fixed(*a.final_to_peak, 2) + " × peak" : mm(a.final_error_m));
    conclude(decline, ok, smallest, MarginUnit::kMetres);
    decline.detail = "final <= " + num(s.fig3_decline_ratio) + " × peak, peak before the last tick: " + text;
  }
  return {peak_order, mean_order, eta, over, decline};
}

std::vector<Point> fig2_points(const std::vector<Fig2Row>& rows) {
  std::vector<Point> out;
  for (const auto& r : rows)
    if (r.error_m.n > 0) out.push_back(Point{r.duration_ticks, r.error_m.mean});
  std::sort(out.begin(), out.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  return out;
}

std::vector<Point> fig3_points(const std::vector<Fig3Row>& rows, double rate) {
  std::vector<Point> out;
  for (const auto& r : rows)
    if (r.switch_rate == rate && r.error_m.n > 0) out.push_back(Point{r.tick, r.error_m.mean});
  std::sort(out.begin(), out.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  return out;
}

Rise largest_rise_after_peak(const std::vector<Point>& curve) {
  Rise r;
  if (curve.empty()) return r;
  for (std::size_t i = 1; i < curve.size(); ++i)
    if (curve[i].y > curve[r.peak_index].y) r.peak_index = i;
  r.peak = curve[r.peak_index].y;
  r.from_x = r.to_x = curve[r.peak_index].x;
  std::size_t low = r.peak_index;  // the running minimum since the peak
  for (std::size_t i = r.peak_index + 1; i < curve.size(); ++i) {
    if (curve[i].y < curve[low].y) low = i;
    const double rise = curve[i].y - curve[low].y;
    if (rise > r.largest_rise) {
      r.largest_rise = rise;
      r.from_x = curve[low].x;
      r.to_x = curve[i].x;
    }
  }
  return r;
}

Check decline_monotone_check(const std::vector<Point>& fig2, const CheckSettings& s) {
  Check c = make_check("fig2_decline_monotone", "Fig. 2: after the peak the error goes down (no second rise)");
  if (fig2.empty()) {
    c.detail = "no exp1 data";
    return c;
  }
  const Rise r = largest_rise_after_peak(fig2);
  const double allowed = s.monotone_tolerance * r.peak;
  conclude(c, r.largest_rise <= allowed, allowed - r.largest_rise, MarginUnit::kMetres);
  const std::string peak = "peak " + mm(r.peak) + " at t = " + std::to_string(fig2[r.peak_index].x);
  if (r.largest_rise <= 0.0) {
    c.detail = peak + "; afterwards the error never rises above its running minimum";
  } else {
    c.detail = peak + "; largest rise above the running minimum after it " + mm3(r.largest_rise) + " (from t = " +
               std::to_string(r.from_x) + " to t = " + std::to_string(r.to_x) + ")" +
               (r.peak > 0.0 ? " = " + fixed(r.largest_rise / r.peak, 2) + " × peak" : std::string());
  }
  c.detail += " (at most " + num(s.monotone_tolerance) + " × peak = " + mm3(allowed) + ")";
  return c;
}

Check overestimation_all_check(const std::string& name, const std::string& paper,
                               const std::vector<std::pair<std::string, std::vector<Point>>>& curves,
                               const CheckSettings& s) {
  Check c = make_check(name, paper);
  bool ok = true, any = false;
  double margin = std::numeric_limits<double>::infinity();
  std::string text;
  for (const auto& [label, points] : curves) {
    if (points.empty()) continue;
    any = true;
    double peak = points.front().y;
    for (const auto& p : points) peak = std::max(peak, p.y);
    const std::size_t early = std::min(s.early_points, points.size());
    const Point* low_early = nullptr;
    const Point* low_late = nullptr;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Point*& low = i < early ? low_early : low_late;
      if (low == nullptr || points[i].y < low->y) low = &points[i];
    }
    std::string part = label.empty() ? std::string() : label + ": ";
    if (low_late != nullptr) {
      ok = ok && low_late->y > 0.0;
      margin = std::min(margin, low_late->y);
      part += "smallest after the first " + std::to_string(early) + " " + mm3(low_late->y) + " at t = " +
              std::to_string(low_late->x) + (low_late->y > 0.0 ? "" : " (not > 0)");
    }
    if (low_early != nullptr) {
      const double floor = -s.early_tolerance * peak;
      ok = ok && low_early->y >= floor;
      margin = std::min(margin, low_early->y - floor);
      part += std::string(low_late != nullptr ? ", " : "") + "smallest of the first " + std::to_string(early) + " " +
              mm3(low_early->y) + " at t = " + std::to_string(low_early->x) + " (at least " + mm3(floor) + " = −" +
              num(s.early_tolerance) + " × peak " + mm(peak) + ")";
    }
    text += (text.empty() ? "" : "; ") + part;
  }
  if (!any) {
    c.detail = "no curve with data";
    return c;
  }
  conclude(c, ok, margin, MarginUnit::kMetres);
  c.detail = text;
  return c;
}

std::pair<double, double> percentile_interval(std::vector<double>& values, double confidence) {
  if (values.empty()) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  std::sort(values.begin(), values.end());
  auto at = [&](double q) {
    const double pos = q * static_cast<double>(values.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    if (i + 1 >= values.size()) return values.back();
    return values[i] + (pos - static_cast<double>(i)) * (values[i + 1] - values[i]);
  };
  const double alpha = (1.0 - confidence) / 2.0;
  return {at(alpha), at(1.0 - alpha)};
}

namespace {

// The probe errors of one rate: one row per sequence (by sequence number), one column per tick;
// a cell holds the mean of its samples (normally one) or nothing.
struct SequenceTable {
  double rate = 0.0;
  std::string label;
  std::vector<std::int64_t> ticks;
  std::vector<std::vector<double>> value;  // [sequence][tick]
  std::vector<std::vector<bool>> has;
};

// The curve of a selection of sequences (indices into the table, repeats allowed): the mean
// over the ticks of the per-tick mean error, and the largest per-tick mean error.
std::pair<double, double> curve_stats(const SequenceTable& t, const std::vector<std::size_t>& chosen) {
  double sum_of_means = 0.0, peak = -std::numeric_limits<double>::infinity();
  std::size_t ticks = 0;
  for (std::size_t j = 0; j < t.ticks.size(); ++j) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k : chosen)
      if (t.has[k][j]) {
        sum += t.value[k][j];
        ++n;
      }
    if (n == 0) continue;
    const double mean = sum / static_cast<double>(n);
    sum_of_means += mean;
    peak = std::max(peak, mean);
    ++ticks;
  }
  if (ticks == 0) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  return {sum_of_means / static_cast<double>(ticks), peak};
}

}  // namespace

std::vector<Separation> bootstrap_separation(const std::vector<Json>& probe, const std::vector<double>& rates,
                                             const CheckSettings& s, const std::string& experiment) {
  // rate index → sequence → tick → (sum, n)
  std::vector<std::map<std::int64_t, std::map<std::int64_t, std::pair<double, std::size_t>>>> cells(rates.size());
  for (const auto& r : probe) {
    if (!of_experiment(r, experiment)) continue;
    const auto rate = number_of(r, "switch_rate");
    const auto seq = number_of(r, "sequence");
    const auto tick = number_of(r, "tick");
    const auto err = number_of(r, "error_m");
    if (!rate || !seq || !tick || !err) continue;
    const auto it = std::find(rates.begin(), rates.end(), *rate);
    if (it == rates.end()) continue;
    auto& cell = cells[static_cast<std::size_t>(it - rates.begin())][static_cast<std::int64_t>(*seq)][static_cast<std::int64_t>(*tick)];
    cell.first += *err;
    ++cell.second;
  }
  std::vector<SequenceTable> tables;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    if (cells[i].empty()) continue;
    SequenceTable t;
    t.rate = rates[i];
    t.label = rate_label(i, rates[i]);
    std::map<std::int64_t, std::size_t> column;
    for (const auto& [seq, by_tick] : cells[i])
      for (const auto& [tick, cell] : by_tick) column.emplace(tick, 0);
    for (auto& [tick, j] : column) {
      j = t.ticks.size();
      t.ticks.push_back(tick);
    }
    for (const auto& [seq, by_tick] : cells[i]) {
      std::vector<double> v(t.ticks.size(), 0.0);
      std::vector<bool> h(t.ticks.size(), false);
      for (const auto& [tick, cell] : by_tick) {
        v[column.at(tick)] = cell.first / static_cast<double>(cell.second);
        h[column.at(tick)] = true;
      }
      t.value.push_back(std::move(v));
      t.has.push_back(std::move(h));
    }
    tables.push_back(std::move(t));
  }
  std::stable_sort(tables.begin(), tables.end(), [](const SequenceTable& a, const SequenceTable& b) { return a.rate > b.rate; });
  std::vector<Separation> out;
  if (tables.size() < 2) return out;

  const std::size_t pairs = tables.size() - 1;
  std::vector<std::pair<double, double>> point(tables.size());
  for (std::size_t k = 0; k < tables.size(); ++k) {
    std::vector<std::size_t> all(tables[k].value.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    point[k] = curve_stats(tables[k], all);
  }
  std::vector<std::vector<double>> mean_diffs(pairs), peak_diffs(pairs);
  Rng rng = Rng(s.bootstrap_seed).derive("fig3_separation");
  std::vector<std::pair<double, double>> stats(tables.size());
  std::vector<std::size_t> chosen;
  for (std::size_t b = 0; b < s.bootstrap_resamples; ++b) {
    for (std::size_t k = 0; k < tables.size(); ++k) {
      const std::size_t n = tables[k].value.size();
      chosen.resize(n);
      for (auto& c : chosen) c = static_cast<std::size_t>(rng.below(n));
      stats[k] = curve_stats(tables[k], chosen);
    }
    for (std::size_t p = 0; p < pairs; ++p) {
      mean_diffs[p].push_back(stats[p].first - stats[p + 1].first);
      peak_diffs[p].push_back(stats[p].second - stats[p + 1].second);
    }
  }
  for (std::size_t p = 0; p < pairs; ++p) {
    Separation sep;
    sep.label = tables[p].label + " − " + tables[p + 1].label;
    sep.rate_high = tables[p].rate;
    sep.rate_low = tables[p + 1].rate;
    sep.sequences_high = tables[p].value.size();
    sep.sequences_low = tables[p + 1].value.size();
    sep.mean_diff.estimate = point[p].first - point[p + 1].first;
    sep.peak_diff.estimate = point[p].second - point[p + 1].second;
    std::tie(sep.mean_diff.lo, sep.mean_diff.hi) = percentile_interval(mean_diffs[p], s.separation_confidence);
    std::tie(sep.peak_diff.lo, sep.peak_diff.hi) = percentile_interval(peak_diffs[p], s.separation_confidence);
    out.push_back(std::move(sep));
  }
  return out;
}

Check separation_check(const std::vector<Separation>& pairs, const CheckSettings& s) {
  const std::string level = num(s.separation_confidence * 100.0) + " %";
  Check c = make_check("fig3_separation", "Fig. 3: each curve lies above the next more stable one (mean and peak error)");
  if (pairs.empty()) {
    c.detail = "needs the probe curves of two switching rates";
    return c;
  }
  bool ok = true;
  double smallest = std::numeric_limits<double>::infinity();
  std::string text;
  for (const auto& p : pairs) {
    ok = ok && p.mean_diff.lo > 0.0 && p.peak_diff.lo > 0.0;
    smallest = std::min({smallest, p.mean_diff.lo, p.peak_diff.lo});
    text += (text.empty() ? "" : "; ") + p.label + ": mean " + mm3(p.mean_diff.lo) + ", peak " + mm3(p.peak_diff.lo);
  }
  conclude(c, ok, smallest, MarginUnit::kMetres);
  c.detail = "lower bounds of the " + level + " bootstrap intervals of the differences (" +
             std::to_string(s.bootstrap_resamples) + " resamples of the sequences), all > 0 needed: " + text;
  return c;
}

namespace {

// The smallest and largest mean error of the curves (nullptrs when there are none).
std::pair<const Curve*, const Curve*> mean_error_range(const std::vector<Curve>& curves) {
  const Curve* lo = nullptr;
  const Curve* hi = nullptr;
  for (const auto& c : curves) {
    if (lo == nullptr || c.mean_error_m < lo->mean_error_m) lo = &c;
    if (hi == nullptr || c.mean_error_m > hi->mean_error_m) hi = &c;
  }
  return {lo, hi};
}

}  // namespace

Check control_flat_check(const std::vector<Curve>& curves, const std::vector<Curve>& control, const CheckSettings& s) {
  Check c = make_check("fig3_control_flat",
                       "the cause (not in the paper): with η fixed at 1 on the same sequences the curves lie close together");
  if (curves.size() < 2 || control.size() < 2) {
    c.detail = "needs two curves or more of exp2 and of exp2_control";
    return c;
  }
  const auto [lo, hi] = mean_error_range(curves);
  const auto [clo, chi] = mean_error_range(control);
  const double spread = hi->mean_error_m - lo->mean_error_m;
  const double control_spread = chi->mean_error_m - clo->mean_error_m;
  const double allowed = s.control_flat_ratio * spread;
  conclude(c, control_spread <= allowed, allowed - control_spread, MarginUnit::kMetres);
  c.detail = "spread of the mean errors: control " + mm3(control_spread) + " (" + clo->label + " " + mm3(clo->mean_error_m) +
             " to " + chi->label + " " + mm3(chi->mean_error_m) + "), memory of errors " + mm3(spread) + "; at most " +
             num(s.control_flat_ratio) + " × " + mm3(spread) + " = " + mm3(allowed);
  return c;
}

std::string control_sentence(const std::vector<Curve>& curves, const std::vector<Curve>& control, const CheckSettings& s) {
  if (curves.size() < 2 || control.size() < 2) return {};
  const auto [lo, hi] = mean_error_range(curves);
  const auto [clo, chi] = mean_error_range(control);
  const double spread = hi->mean_error_m - lo->mean_error_m;
  const double control_spread = chi->mean_error_m - clo->mean_error_m;
  std::string share = spread > 0.0 ? fixed(100.0 * control_spread / spread, 1) + " % of" : "compared with";
  std::string text = "With η fixed at 1 on the same sequences and trial seeds, the " + std::to_string(control.size()) +
                     " control curves' mean errors span " + mm3(control_spread) + " (" + mm3(clo->mean_error_m) + " to " +
                     mm3(chi->mean_error_m) + "), " + share + " the " + mm3(spread) + " (" + mm3(lo->mean_error_m) + " to " +
                     mm3(hi->mean_error_m) + ") they span with the memory of errors";
  if (control_spread <= s.control_flat_ratio * spread)
    text += ", so the differences between the curves of Fig. 3 come from η, not from the training sequences or the trial seeds.";
  else
    text += ", more than " + num(s.control_flat_ratio) +
            " × that spread, so the curves differ without η too: the memory of errors is not all that orders them.";
  return text;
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
  conclude(c, *worst <= s.max_slip_m, s.max_slip_m - *worst, MarginUnit::kMetres);
  c.detail = "largest slip " + format_fixed(*worst * 1000.0, 3) + " mm over " + std::to_string(n) + " trials";
  return c;
}

Analysis analyse(const std::vector<Json>& trials, const std::vector<Json>& probe, const std::vector<double>& rates,
                 std::int64_t max_duration, const CheckSettings& s) {
  Analysis a;
  a.fig2 = aggregate_fig2(trials);
  a.fig2_summary = summarise_fig2(a.fig2, max_duration);
  a.fig3 = aggregate_fig3(probe, rates, kExp2);
  a.curves = summarise_fig3(a.fig3, rates);
  a.fig3_control = aggregate_fig3(probe, rates, kExp2Control);
  a.control_curves = summarise_fig3(a.fig3_control, rates);
  a.separation = bootstrap_separation(probe, rates, s, kExp2);
  a.control_text = control_sentence(a.curves, a.control_curves, s);

  const std::vector<Point> fig2 = fig2_points(a.fig2);
  a.checks = fig2_checks(a.fig2_summary, s);
  a.checks.push_back(decline_monotone_check(fig2, s));
  a.checks.push_back(overestimation_all_check(
      "fig2_overestimation_all", "Fig. 2: the hand location is overestimated at every duration", {{"", fig2}}, s));
  for (auto& c : fig3_checks(a.curves, s)) a.checks.push_back(std::move(c));
  std::vector<std::pair<std::string, std::vector<Point>>> fig3;
  for (const auto& c : a.curves) fig3.emplace_back(c.label, fig3_points(a.fig3, c.switch_rate));
  a.checks.push_back(overestimation_all_check("fig3_overestimation_all",
                                              "Fig. 3: every curve overestimates the hand location at every tick", fig3, s));
  a.checks.push_back(separation_check(a.separation, s));
  a.checks.push_back(control_flat_check(a.curves, a.control_curves, s));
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
                         "rate, then a heavy probe lift recorded every tick (Fig. 3); exp2_control: exp2's sequences "
                         "again with η fixed at 1.")
      .param_strings("experiments", std::vector<std::string>{kExp1, kExp2, kExp2Control},
                     "which experiments to run, one condition each: exp1 (Fig. 2), exp2 (Fig. 3), exp2_control (exp2's "
                     "sequences with η fixed at 1, the control of Fig. 3)")
      .param_strings("exp1_overrides",
                     std::vector<std::string>{"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1.0"},
                     "agent overrides (key.path=value) of the exp1 condition")
      .param_strings("exp2_overrides", std::vector<std::string>{},
                     "agent overrides (key.path=value) of the exp2 condition (and of exp2_control, before its own)")
      .param_strings("exp2_control_overrides",
                     std::vector<std::string>{"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=1.0"},
                     "agent overrides (key.path=value) of the exp2_control condition, applied after exp2_overrides")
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
      .param_double("monotone_tolerance", 0.1, 0.0, kInf,
                    "check fig2_decline_monotone: after the peak the error rises at most this × the peak above its "
                    "running minimum")
      .param_int("early_points", 3, 0, 1000000,
                 "checks fig2/fig3_overestimation_all: the first recorded points of a curve that may be slightly negative")
      .param_double("early_tolerance", 0.05, 0.0, kInf,
                    "checks fig2/fig3_overestimation_all: the first early_points are at least −this × the curve's peak; "
                    "every later point is > 0")
      .param_int("bootstrap_resamples", 2000, 1, 10000000,
                 "check fig3_separation: bootstrap resamples of the sequences of each rate")
      .param_double("separation_confidence", 0.95, 0.0, 1.0,
                    "check fig3_separation: the level of the percentile intervals of the differences")
      .param_double("control_flat_ratio", 0.25, 0.0, kInf,
                    "check fig3_control_flat: the spread of the control curves' mean errors is at most this × the "
                    "spread with the memory of errors")
      .build();
}

void Dong2015Protocol::configure(const Params& p, Diagnostics& diag) {
  exp1_overrides_ = p.get_strings("exp1_overrides");
  exp2_overrides_ = p.get_strings("exp2_overrides");
  exp2_control_overrides_ = p.get_strings("exp2_control_overrides");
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
  checks_.monotone_tolerance = p.get_double("monotone_tolerance");
  checks_.early_points = static_cast<std::size_t>(p.get_int("early_points"));
  checks_.early_tolerance = p.get_double("early_tolerance");
  checks_.bootstrap_resamples = static_cast<std::size_t>(p.get_int("bootstrap_resamples"));
  checks_.separation_confidence = p.get_double("separation_confidence");
  checks_.control_flat_ratio = p.get_double("control_flat_ratio");
  if (!(checks_.separation_confidence > 0.0 && checks_.separation_confidence < 1.0))
    diag.add(p.error("separation_confidence", "must lie strictly between 0 and 1"));

  // The experiments, always in the order exp1, exp2, exp2_control.
  const auto& names = p.get_strings("experiments");
  experiments_.clear();
  if (names.empty()) diag.add(p.error("experiments", "needs at least one of exp1, exp2, exp2_control"));
  const Experiment all[] = {Experiment::kExp1, Experiment::kExp2, Experiment::kExp2Control};
  bool seen[3] = {false, false, false};
  for (const auto& n : names) {
    std::size_t i = 0;
    while (i < 3 && n != experiment_name(all[i])) ++i;
    if (i == 3) {
      diag.add(p.error("experiments", "unknown experiment \"" + n + "\" (expected exp1, exp2 or exp2_control)"));
    } else if (seen[i]) {
      diag.add(p.error("experiments", "\"" + n + "\" is listed twice"));
    } else {
      seen[i] = true;
    }
  }
  for (std::size_t i = 0; i < 3; ++i)
    if (seen[i]) experiments_.push_back(all[i]);

  for (const char* key : {"exp1_overrides", "exp2_overrides", "exp2_control_overrides"})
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
  for (Experiment e : experiments_) {
    std::vector<std::string> overrides = e == Experiment::kExp1 ? exp1_overrides_ : exp2_overrides_;
    if (e == Experiment::kExp2Control)
      overrides.insert(overrides.end(), exp2_control_overrides_.begin(), exp2_control_overrides_.end());
    out.emplace_back(experiment_name(e), std::move(overrides));
  }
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
  auto run_trial = [&](double mass, std::int64_t duration, bool clear, std::uint64_t seed) {
    TrialSettings settings;
    settings.seed = seed;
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
    row["experiment"] = experiment_name(exp);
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
      const Outcome o = run_trial(exp1_mass_kg_, block[trial], true, runner.rng().next_u64());
      record_trial(Json(), unit, exp1_mass_kg_, block[trial], o);
    }
    return;
  }

  const auto [rate_index, sequence] = exp2_unit(unit, static_cast<std::size_t>(sequences_));
  const double rate = switch_rates_.at(rate_index);
  const auto training = static_cast<std::size_t>(training_trials_);
  const auto washout = static_cast<std::size_t>(washout_trials_);
  // Not the unit's stream, which depends on the condition: exp2_control runs exp2's sequences.
  Rng stream = sequence_rng(runner.experiment_seed(), rate_index, sequence);
  const std::vector<bool> heavy = object_sequence(training, rate, stream);
  const std::size_t total = training + washout + 1;
  for (trial = 0; trial < total && !runner.interrupted(); ++trial) {
    const bool probe = trial == total - 1;
    const double mass = trial < training ? (heavy[trial] ? heavy_mass_kg_ : light_mass_kg_)
                        : probe          ? heavy_mass_kg_
                                         : washout_mass_kg_;
    const std::int64_t duration = probe ? probe_duration_ : training_duration_;
    const Outcome o = run_trial(mass, duration, trial == 0, stream.next_u64());
    if (probe) {
      for (std::int64_t t = min_duration_; t <= probe_duration_; ++t) {
        const Sample* s = sink.sample(t);
        if (s == nullptr)
          throw RuntimeError(where() + "the probe lift has no 'estimate' event with lift_ticks == " + std::to_string(t));
        Json row;
        row["experiment"] = experiment_name(exp);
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
  CheckSettings settings = checks_;
  settings.bootstrap_seed = data.seed;  // the experiment's seed
  const Analysis a = analyse(trials, probe, switch_rates_, max_duration_, settings);

  std::size_t exp1_trials = 0, exp2_trials = 0, control_trials = 0;
  for (const auto& r : trials) {
    auto e = r.find("experiment");
    if (e == r.end() || !e->is_string()) continue;
    if (e->get<std::string>() == kExp1) ++exp1_trials;
    if (e->get<std::string>() == kExp2) ++exp2_trials;
    if (e->get<std::string>() == kExp2Control) ++control_trials;
  }

  // Counts below the paper's: the order checks need the paper's numbers of sequences.
  std::vector<std::string> reduced;
  if (blocks_ < 40) reduced.push_back("blocks " + std::to_string(blocks_) + " < 40");
  if (sequences_ < 25) reduced.push_back("sequences " + std::to_string(sequences_) + " < 25");
  if (training_trials_ < 30) reduced.push_back("training_trials " + std::to_string(training_trials_) + " < 30");
  const char* order_checks = "fig3_peak_order, fig3_mean_order, fig3_separation and fig3_control_flat";

  out.write_csv("trials.csv", trial_columns(), trials);
  out.write_csv("probe.csv", probe_columns(), probe);
  auto fig3_csv = [](const std::vector<Fig3Row>& rows) {
    std::vector<Json> out_rows;
    for (const auto& r : rows)
      out_rows.push_back(Json{{"switch_rate", r.switch_rate}, {"tick", r.tick}, {"mean_error_m", r.error_m.mean},
                              {"sd_error_m", opt(r.error_m.sd)}, {"n", r.error_m.n}, {"mean_eta", opt(r.mean_eta)}});
    return out_rows;
  };
  std::vector<Json> fig2_rows;
  for (const auto& r : a.fig2)
    fig2_rows.push_back(Json{{"duration_ticks", r.duration_ticks}, {"mean_error_m", r.error_m.mean},
                             {"sd_error_m", opt(r.error_m.sd)}, {"n", r.error_m.n}});
  out.write_csv("fig2_within_trial.csv", fig2_columns(), fig2_rows);
  out.write_csv("fig3_memory_of_errors.csv", fig3_columns(), fig3_csv(a.fig3));
  out.write_csv("fig3_control.csv", fig3_columns(), fig3_csv(a.fig3_control));

  const Fig2Summary& f2 = a.fig2_summary;
  const bool has_fig2 = f2.durations > 0;
  Json fig2{{"durations", f2.durations},
            {"peak_duration_ticks", has_fig2 ? Json(f2.peak_duration_ticks) : Json()},
            {"peak_error_m", has_fig2 ? Json(f2.peak_error_m) : Json()},
            {"share_overestimated", has_fig2 ? Json(f2.share_overestimated) : Json()},
            {"error_at_max_duration_m", opt(f2.error_at_max_m)},
            {"max_duration_to_peak", opt(f2.max_to_peak)},
            {"paper", "overestimation; peak at t = 23, then a decline"}};
  auto curves_json = [](const std::vector<Curve>& cs) {
    Json curves = Json::array();
    for (const auto& c : cs)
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
    return curves;
  };
  auto interval_json = [](const Interval& i) { return Json{{"estimate", i.estimate}, {"lo", i.lo}, {"hi", i.hi}}; };
  Json pairs = Json::array();
  for (const auto& p : a.separation)
    pairs.push_back(Json{{"pair", p.label},
                         {"rate_high", p.rate_high},
                         {"rate_low", p.rate_low},
                         {"sequences_high", p.sequences_high},
                         {"sequences_low", p.sequences_low},
                         {"mean_error_diff_m", interval_json(p.mean_diff)},
                         {"peak_error_diff_m", interval_json(p.peak_diff)}});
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
               {"exp2_control_trials", control_trials},
               {"probe_rows", probe.size()},
               {"reduced_counts", !reduced.empty()},
               {"fig2", fig2},
               {"fig3", Json{{"curves", curves_json(a.curves)},
                             {"paper", "errors smaller in more stable environments: (a) 90 % largest, (e) 10 % smallest; "
                                       "η near 0.5 at 90 %, near 1.5 at 10 %; (b)-(e) peak and decline, (a) rises"}}},
               {"fig3_separation", Json{{"resamples", checks_.bootstrap_resamples},
                                        {"confidence", checks_.separation_confidence},
                                        {"seed", settings.bootstrap_seed},
                                        {"pairs", pairs}}},
               {"fig3_control", Json{{"curves", curves_json(a.control_curves)}, {"finding", a.control_text}}},
               {"checks", checks},
               {"checks_passed", a.passed_checks},
               {"checks_failed", a.failed_checks},
               {"checks_skipped", a.skipped_checks},
               {"passed", a.passed}};
  if (!reduced.empty())
    summary["reduced_counts_note"] = std::string("the order checks (") + order_checks + ") are not meaningful at this size";
  out.write_json("summary.json", summary);

  // report.md
  std::ostringstream md;
  md << "# Dong, Franklin & Agrawal (2015): experiments 1 and 2\n\n";
  md << trials.size() << " trials (exp1: " << exp1_trials << ", exp2: " << exp2_trials << ", exp2_control: " << control_trials
     << "), " << probe.size() << " probe samples.";
  if (data.interrupted) md << " **The run was interrupted**: the figures use the completed trials only.";
  md << "\n\n**Result: " << (a.passed ? "passed" : "not passed") << "** (" << a.passed_checks << " passed, "
     << a.failed_checks << " failed, " << a.skipped_checks << " skipped).\n\n";
  if (!reduced.empty()) {
    md << "**Reduced counts** (";
    for (std::size_t i = 0; i < reduced.size(); ++i) md << (i ? ", " : "") << reduced[i];
    md << "; the paper: 40 blocks, 25 sequences per rate, 30 training lifts): the order checks " << order_checks
       << " are not meaningful at this size.\n\n";
  }
  md << "The plots are next to this report: `fig2.png` (Fig. 2, exp1), `fig3.png` (Fig. 3, exp2) and `fig3_control.png` "
        "(the control, exp2_control); the data are in `fig2_within_trial.csv`, `fig3_memory_of_errors.csv`, "
        "`fig3_control.csv`, `trials.csv` and `probe.csv`.\n\n";
  md << "## Checks\n\nThe margin is how far a check is from failing, in its unit (negative: it fails by that much).\n\n";
  md << "| check | ours | paper | margin | result |\n|---|---|---|---|---|\n";
  for (const auto& c : a.checks)
    md << "| `" << c.name << "` | " << c.detail << " | " << c.paper << " | " << margin_text(c) << " | "
       << to_string(c.status) << " |\n";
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
  auto curve_table = [&](const std::vector<Curve>& cs) {
    md << "| curve | probe trials | mean η | peak | mean error | final (t = " << probe_duration_
       << ") | final / peak |\n|---|---|---|---|---|---|---|\n";
    for (const auto& c : cs)
      md << "| " << c.label << " | " << c.trials << " | " << (c.mean_eta ? fixed(*c.mean_eta, 3) : std::string("-"))
         << " | " << mm(c.peak_error_m) << " at t = " << c.peak_tick << " | " << mm(c.mean_error_m) << " | "
         << mm(c.final_error_m) << " | " << (c.final_to_peak ? fixed(*c.final_to_peak, 2) : std::string("-")) << " |\n";
  };
  md << "\n## Fig. 3: estimation with different memories of errors (exp2)\n\n";
  if (a.curves.empty()) {
    md << "No exp2 probe data.\n";
  } else {
    md << "Probe lift with the heavy object after " << training_trials_ << " training lifts";
    if (washout_trials_ > 0) md << " and " << washout_trials_ << " washout lifts";
    md << "; errors recorded at ticks " << min_duration_ << "–" << probe_duration_ << ".\n\n";
    curve_table(a.curves);
    md << "\nPaper: (a) 90 % largest, (e) 10 % smallest; η near 0.5 at 90 % and near 1.5 at 10 %; (b)–(e) peak and "
          "then decline, (a) rises without a decline.\n";
  }
  if (!a.separation.empty()) {
    const std::string level = num(checks_.separation_confidence * 100.0) + " %";
    md << "\n### Separation of adjacent curves (`fig3_separation`)\n\n"
       << "Differences higher − lower switching rate of the curves' mean error (over the ticks) and peak error, with "
       << level << " percentile intervals from " << checks_.bootstrap_resamples
       << " bootstrap resamples of each rate's sequences (with replacement; seed " << settings.bootstrap_seed << ").\n\n"
       << "| pair | sequences | mean error difference | " << level << " interval | peak error difference | " << level
       << " interval |\n|---|---|---|---|---|---|\n";
    for (const auto& p : a.separation)
      md << "| " << p.label << " | " << p.sequences_high << ", " << p.sequences_low << " | " << mm3(p.mean_diff.estimate)
         << " | [" << mm3(p.mean_diff.lo) << ", " << mm3(p.mean_diff.hi) << "] | " << mm3(p.peak_diff.estimate) << " | ["
         << mm3(p.peak_diff.lo) << ", " << mm3(p.peak_diff.hi) << "] |\n";
  }
  md << "\n## Control: exp2's sequences with η fixed at 1 (exp2_control)\n\n";
  if (a.control_curves.empty()) {
    md << "No exp2_control probe data.\n";
  } else {
    curve_table(a.control_curves);
    if (!a.control_text.empty()) md << "\n" << a.control_text << "\n";
  }
  out.write_text("report.md", md.str());

  Json brief{{"trials", trials.size()}, {"interrupted", data.interrupted}};
  brief["fig2_peak_duration_ticks"] = fig2["peak_duration_ticks"];
  brief["fig2_peak_error_m"] = fig2["peak_error_m"];
  brief["reduced_counts"] = !reduced.empty();
  brief["checks"] = brief_checks;
  brief["passed"] = a.passed;
  return brief;
}

}  // namespace lida::dong2015

LIDA_PLUGIN(dong2015, registry) {
  registry.add_protocol(lida::dong2015::Dong2015Protocol::manifest(),
                        [] { return std::make_unique<lida::dong2015::Dong2015Protocol>(); });
}
