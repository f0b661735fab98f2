// The aggregation of the dong2015 protocol: from the rows of the tables to the points of Fig. 2
// and Fig. 3, their summaries, the bootstrap of the separation of the Fig. 3 curves, and
// analyse(), which adds the checks of checks.cpp to the figures.

#include "lida/protocols/dong2015.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "dong2015_internal.hpp"

namespace lida::dong2015 {

namespace {

// The row belongs to `experiment` (a row without the field counts as exp2's).
bool of_experiment(const Json& row, const std::string& experiment) {
  auto e = row.find("experiment");
  if (e == row.end() || e->is_null()) return experiment == kExp2;
  return e->is_string() && e->get<std::string>() == experiment;
}

// The index into `rates` of the row's switch_rate (nothing when it has none or it is not listed).
std::optional<std::size_t> rate_index(const Json& row, const std::vector<double>& rates) {
  const auto rate = number_of(row, "switch_rate");
  if (!rate) return std::nullopt;
  const auto it = std::find(rates.begin(), rates.end(), *rate);
  if (it == rates.end()) return std::nullopt;
  return static_cast<std::size_t>(it - rates.begin());
}

}  // namespace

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
    const std::string* e = experiment_of(r);
    if (e == nullptr || *e != kExp1) continue;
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
    const auto rate = rate_index(r, rates);
    const auto tick = number_of(r, "tick");
    const auto err = number_of(r, "error_m");
    if (!rate || !tick || !err) continue;
    auto& g = groups[*rate][static_cast<std::int64_t>(*tick)];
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

// ---- figures ---------------------------------------------------------------------------------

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

// ---- the bootstrap of fig3_separation -------------------------------------------------------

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
    const auto rate = rate_index(r, rates);
    const auto seq = number_of(r, "sequence");
    const auto tick = number_of(r, "tick");
    const auto err = number_of(r, "error_m");
    if (!rate || !seq || !tick || !err) continue;
    auto& cell = cells[*rate][static_cast<std::int64_t>(*seq)][static_cast<std::int64_t>(*tick)];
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

// ---- the figures and their checks -----------------------------------------------------------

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

}  // namespace lida::dong2015
