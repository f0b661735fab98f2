// The named checks of the dong2015 protocol: each compares a figure of ours with what the paper
// reports and says how far it is from failing (its margin), in its unit.

#include "lida/protocols/dong2015.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dong2015_internal.hpp"

namespace lida::dong2015 {

namespace {

// The detail of a Fig. 3 check that compares curves when there are fewer than two.
constexpr const char* kNeedsTwoRates = "needs the probe curves of two switching rates";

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

const char* to_string(Status s) {
  switch (s) {
    case Status::kPass: return "pass";
    case Status::kFail: return "fail";
    case Status::kSkipped: return "skipped";
  }
  return "?";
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
      c.detail = kNeedsTwoRates;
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
    eta.detail = kNeedsTwoRates;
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
    decline.detail = kNeedsTwoRates;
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

Check separation_check(const std::vector<Separation>& pairs, const CheckSettings& s) {
  const std::string level = num(s.separation_confidence * 100.0) + " %";
  Check c = make_check("fig3_separation", "Fig. 3: each curve lies above the next more stable one (mean and peak error)");
  if (pairs.empty()) {
    c.detail = kNeedsTwoRates;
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

}  // namespace lida::dong2015
