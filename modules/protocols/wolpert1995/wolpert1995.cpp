#include "lida/protocols/wolpert1995.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <lida/agent.hpp>
#include <lida/format.hpp>
#include <lida/plugin.hpp>

namespace lida::wolpert1995 {

namespace {

std::string num(double v) { return format_number(v); }

std::string mm(double m) { return format_fixed(m * 1e3, 2) + " mm"; }

std::string mm2(double m2) { return format_fixed(m2 * 1e6, 2) + " mm²"; }

// Reads the last `estimate` event of a trial and the true value at the moment it was emitted
// (the world advances after the tick's tasks, so both refer to the same instant).
class EstimateSink final : public EventSink {
 public:
  EstimateSink(const World& world, std::string kind, std::string field, std::string truth)
      : world_(world), kind_(std::move(kind)), field_(std::move(field)), truth_(std::move(truth)) {}

  bool wants(const std::string& kind) const override { return kind == kind_; }

  void on_event(const Event& e) override {
    if (e.kind != kind_) return;
    auto it = e.data.find(field_);
    if (it == e.data.end() || !it->is_number()) {
      bad_ = "an '" + kind_ + "' event at tick " + std::to_string(e.tick) + " has no number '" + field_ + "': " + e.data.dump();
      return;
    }
    seen_ = true;
    tick_ = e.tick;
    estimate_ = it->get<double>();
    actual_ = world_.truth_value(truth_);
    auto eta = e.data.find("eta");
    eta_ = eta != e.data.end() && eta->is_number() ? Json(eta->get<double>()) : Json();
  }
  void clear() {
    seen_ = false;
    bad_.clear();
  }
  bool seen() const { return seen_; }
  const std::string& bad() const { return bad_; }
  std::int64_t tick() const { return tick_; }
  double estimate() const { return estimate_; }
  double actual() const { return actual_; }
  const Json& eta() const { return eta_; }

 private:
  const World& world_;
  std::string kind_, field_, truth_;
  bool seen_ = false;
  std::string bad_;
  std::int64_t tick_ = 0;
  double estimate_ = 0.0, actual_ = 0.0;
  Json eta_;
};

struct SinkGuard {
  Agent& agent;
  EventSink* sink;
  ~SinkGuard() { agent.remove_sink(sink); }
};

Json check_json(const Check& c) { return Json{{"passed", c.passed}, {"detail", c.detail}}; }

Json bins_json(const std::vector<Bin>& bins) {
  Json a = Json::array();
  for (const auto& b : bins)
    a.push_back(Json{{"start_s", b.start_s}, {"end_s", b.end_s}, {"n", b.n}, {"mean_bias_m", b.mean_bias_m}, {"var_m2", b.var_m2}});
  return a;
}

}  // namespace

std::vector<Bin> bin_errors(const std::vector<std::pair<double, double>>& samples, double max_duration_s,
                            double bin_width_s) {
  const auto count = static_cast<std::size_t>(std::max(1.0, std::ceil(max_duration_s / bin_width_s - 1e-9)));
  std::vector<Bin> bins(count);
  std::vector<std::vector<double>> errors(count);
  for (std::size_t i = 0; i < count; ++i) {
    bins[i].start_s = static_cast<double>(i) * bin_width_s;
    bins[i].end_s = std::min(max_duration_s, bins[i].start_s + bin_width_s);
  }
  for (const auto& [duration, error] : samples) {
    const double pos = std::ceil(duration / bin_width_s - 1e-9) - 1.0;
    const auto i = static_cast<std::size_t>(std::clamp(pos, 0.0, static_cast<double>(count - 1)));
    errors[i].push_back(error);
  }
  for (std::size_t i = 0; i < count; ++i) {
    Bin& b = bins[i];
    b.n = errors[i].size();
    if (b.n == 0) continue;
    double sum = 0.0;
    for (double e : errors[i]) sum += e;
    b.mean_bias_m = sum / static_cast<double>(b.n);
    if (b.n < 2) continue;
    double ss = 0.0;
    for (double e : errors[i]) ss += (e - b.mean_bias_m) * (e - b.mean_bias_m);
    b.var_m2 = ss / static_cast<double>(b.n - 1);
  }
  return bins;
}

Shape analyse(const std::vector<Bin>& bins, const CheckSettings& s) {
  Shape out;
  std::vector<std::size_t> filled;
  for (std::size_t i = 0; i < bins.size(); ++i)
    if (bins[i].n > 0) filled.push_back(i);
  if (filled.empty()) {
    out.overestimation.detail = out.interior_peak.detail = out.variance_levels_off.detail = "no data";
    return out;
  }

  // Overestimation: a positive mean bias in every bin.
  std::size_t negative = 0;
  for (std::size_t i : filled)
    if (!(bins[i].mean_bias_m > 0.0)) ++negative;
  double lowest = bins[filled.front()].mean_bias_m;
  for (std::size_t i : filled) lowest = std::min(lowest, bins[i].mean_bias_m);
  out.overestimation.margin = mm(lowest);
  out.overestimation.passed = negative == 0;
  out.overestimation.detail = negative == 0 ? "mean bias > 0 in all " + std::to_string(filled.size()) + " bins"
                                            : std::to_string(negative) + " of " + std::to_string(filled.size()) +
                                                  " bins have a mean bias <= 0";

  // The peak and the decline after it.
  std::size_t peak = filled.front();
  for (std::size_t i : filled)
    if (bins[i].mean_bias_m > bins[peak].mean_bias_m) peak = i;
  out.peak = peak;
  out.peak_duration_s = bins[peak].centre_s();
  out.peak_bias_m = bins[peak].mean_bias_m;
  out.final_bias_m = bins[filled.back()].mean_bias_m;
  const bool interior = peak != filled.front() && peak != filled.back();
  const bool in_window = out.peak_duration_s >= s.peak_min_s && out.peak_duration_s <= s.peak_max_s;
  const bool declines = out.peak_bias_m > 0.0 && out.final_bias_m < s.decline_ratio * out.peak_bias_m;
  const double window_slack = std::min(out.peak_duration_s - s.peak_min_s, s.peak_max_s - out.peak_duration_s);
  out.interior_peak.margin = format_fixed(window_slack, 3) + " s inside the window, " +
                             mm(s.decline_ratio * out.peak_bias_m - out.final_bias_m) + " below the decline bound" +
                             (interior ? "" : " (peak at an end)");
  out.interior_peak.passed = interior && in_window && declines;
  out.interior_peak.detail = "peak " + mm(out.peak_bias_m) + " at " + num(out.peak_duration_s) + " s (window [" +
                             num(s.peak_min_s) + ", " + num(s.peak_max_s) + "] s" + (interior ? "" : ", at an end") +
                             "); last bin " + mm(out.final_bias_m) + " (must be below " + num(s.decline_ratio) +
                             " × peak)";

  // The variance: low at first, then a plateau.
  std::vector<std::size_t> plateau;
  bool have_first = false;
  for (std::size_t i : filled) {
    if (bins[i].n < 2) continue;
    if (!have_first) {
      out.first_var_m2 = bins[i].var_m2;
      have_first = true;
    }
    if (bins[i].start_s >= s.plateau_start_s - 1e-12) plateau.push_back(i);
  }
  if (plateau.empty() || !have_first) {
    out.variance_levels_off.detail = "no bins with n >= 2 from " + num(s.plateau_start_s) + " s on";
    return out;
  }
  double mean = 0.0;
  for (std::size_t i : plateau) mean += bins[i].var_m2;
  mean /= static_cast<double>(plateau.size());
  out.plateau_var_m2 = mean;
  double worst = 0.0;
  for (std::size_t i : plateau) worst = std::max(worst, std::abs(bins[i].var_m2 - mean) / (mean > 0 ? mean : 1.0));
  const bool rises = out.first_var_m2 < s.rise_ratio * mean;
  const bool level = mean > 0.0 && worst <= s.plateau_tolerance;
  out.variance_levels_off.margin = mm2(s.rise_ratio * mean - out.first_var_m2) + " below the rise bound, " +
                                   format_fixed((s.plateau_tolerance - worst) * 100, 1) + " % points inside the tolerance";
  out.variance_levels_off.passed = rises && level;
  out.variance_levels_off.detail = "first bin " + mm2(out.first_var_m2) + " (must be below " + num(s.rise_ratio) +
                                   " × plateau), plateau " + mm2(mean) + " from " + num(s.plateau_start_s) +
                                   " s, largest deviation " + num(std::round(worst * 1000) / 10) + " % (at most " +
                                   num(s.plateau_tolerance * 100) + " %)";
  return out;
}

Check peak_bias_decreases_with_eta(std::vector<std::pair<double, double>> eta_peaks) {
  Check out;
  if (eta_peaks.size() < 2) {
    out.detail = "needs two conditions with data";
    return out;
  }
  std::sort(eta_peaks.begin(), eta_peaks.end());
  out.passed = true;
  double smallest_drop = eta_peaks[0].second - eta_peaks[1].second;
  for (std::size_t i = 1; i < eta_peaks.size(); ++i) {
    const double drop = eta_peaks[i - 1].second - eta_peaks[i].second;
    out.passed = out.passed && drop > 0.0;
    smallest_drop = std::min(smallest_drop, drop);
  }
  out.detail = "peak bias by η:";
  for (const auto& [e, b] : eta_peaks) out.detail += " " + num(e) + " → " + mm(b) + ";";
  out.detail.pop_back();
  out.margin = mm(smallest_drop) + " smallest drop";
  return out;
}

std::string report_markdown(const Report& r) {
  const auto result = [](const Check& c) { return std::string(c.passed ? "pass" : "fail"); };
  const ConditionReport* ref = nullptr;
  for (const auto& c : r.conditions)
    if (c.eta == r.reference_eta) ref = &c;
  const bool passed = ref != nullptr && ref->shape.passed();
  std::ostringstream md;
  md << "# Wolpert, Ghahramani & Jordan (1995): position estimates after movements in the dark\n\n";
  md << r.trials << " movements (";
  for (std::size_t i = 0; i < r.conditions.size(); ++i)
    md << (i ? ", " : "") << r.conditions[i].label << ": " << r.conditions[i].trials;
  md << "), " << r.units << (r.units == 1 ? " unit" : " units") << " per η.";
  if (r.interrupted) md << " **The run was interrupted**: the figures use the completed movements only.";
  md << "\n\n**Result: " << (passed ? "passed" : "not passed") << "** (the three checks of η = " << num(r.reference_eta)
     << "; `peak_bias_decreases_with_eta`: " << result(r.ordering) << ").\n\n";
  if (r.movements < kFullMovements)
    md << "**Reduced counts** (" << r.movements << " movements per η; the full protocol: " << kFullMovements
       << "): the bins hold fewer movements, so the bias and variance curves and their checks are noisier.\n\n";
  md << "The plot is next to this report: `bias_variance.png`; the data are in `trials.csv`, `bias_variance.csv` (η = "
     << num(r.reference_eta) << ") and `bias_variance_by_eta.csv`.\n\n";
  md << "## Checks\n\nThe margin is how far a check is from failing, in its units (negative: it fails by that much).\n\n";
  md << "| check | η | ours | margin | result |\n|---|---|---|---|---|\n";
  if (ref != nullptr) {
    const std::pair<const char*, const Check*> checks[] = {{"overestimation", &ref->shape.overestimation},
                                                           {"interior_peak_then_decline", &ref->shape.interior_peak},
                                                           {"variance_rises_then_levels_off", &ref->shape.variance_levels_off}};
    for (const auto& [name, c] : checks)
      md << "| `" << name << "` | " << num(r.reference_eta) << " | " << c->detail << " | " << c->margin << " | " << result(*c)
         << " |\n";
  }
  md << "| `peak_bias_decreases_with_eta` | all | " << r.ordering.detail << " | " << r.ordering.margin << " | "
     << result(r.ordering) << " |\n";
  md << "\n## Conditions\n\n| η | movements | peak bias | at | last bin | variance plateau | checks |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.conditions) {
    md << "| " << num(c.eta) << " | " << c.trials << " | ";
    if (c.shape.peak)
      md << mm(c.shape.peak_bias_m) << " | " << num(c.shape.peak_duration_s) << " s | " << mm(c.shape.final_bias_m);
    else
      md << "- | - | -";
    md << " | " << (c.shape.plateau_var_m2 ? mm2(*c.shape.plateau_var_m2) : std::string("-")) << " | "
       << (c.shape.passed() ? "passed" : "not passed") << " |\n";
  }
  return md.str();
}

Manifest Wolpert1995Protocol::manifest() {
  return ManifestBuilder("wolpert1995", TypeKind::Protocol,
                         "Wolpert et al. (1995): movements of random duration in the dark; the position estimate at "
                         "the stop against the true position, as bias and variance by duration, for several learning "
                         "rates η (docs/experiments.md).")
      .param_int("movements", static_cast<std::int64_t>(kFullMovements), 1, 100000000, "movements per condition (η)")
      .param_int("units", 8, 1, 1000000,
                 "independent units per condition (each with its own agent, like participants); must divide movements")
      .param_double("max_duration_s", 3.0, 1e-6, 3600.0,
                    "durations are drawn uniformly from (0, max] in whole ticks of the world's dt", "s")
      .param_double("bin_width_s", 0.25, 1e-6, 3600.0, "width of the duration bins (i w, (i + 1) w]", "s")
      .param_doubles("etas", std::vector<double>{1.0, 0.6, 1.4}, 1e-6, 2.0,
                     "the conditions: one fixed learning rate η each, set through eta_key")
      .param_double("reference_eta", 1.0, 1e-6, 2.0, "the η whose curves go to bias_variance.csv and the checks")
      .param_string("eta_key", std::string("modules.sms.params.eta"), "agent key path that sets η in each condition")
      .param_strings("condition_overrides", std::vector<std::string>{"modules.sms.params.eta_policy=fixed"},
                     "further agent overrides (key.path=value) applied in every condition")
      .param_string("estimate_event", std::string("estimate"), "the event kind that carries the agent's estimate")
      .param_string("estimate_field", std::string("position"), "the field of that event with the estimated position")
      .param_string("truth", std::string("position"), "the world's ground-truth channel the estimate is compared with")
      .param_string("dt_param", std::string("dt"),
                    "world parameter giving the seconds per tick (the agent's ticks.duration_s if the world has none)")
      .param_choice("clear_long_term_memory", std::string("each_trial"), {"each_trial", "each_unit", "never"},
                    "when the agent's long-term memory is cleared")
      .param_doubles("peak_window_s", std::vector<double>{0.6, 1.4}, 0.0, 3600.0,
                     "check: the bias peak's bin centre lies in [min, max]", "s")
      .param_double("decline_ratio", 0.6, 0.0, 1.0, "check: the last bin's bias is below this fraction of the peak")
      .param_double("plateau_start_s", 2.0, 0.0, 3600.0, "check: bins from here on form the variance plateau", "s")
      .param_double("plateau_tolerance", 0.3, 0.0, 10.0,
                    "check: every plateau bin's variance within this relative distance of the plateau mean")
      .param_double("rise_ratio", 0.5, 0.0, 10.0, "check: the first bin's variance is below this fraction of the plateau")
      .build();
}

std::string Wolpert1995Protocol::label_for(double eta) { return "eta=" + format_number(eta); }

void Wolpert1995Protocol::configure(const Params& p, Diagnostics& diag) {
  movements_ = static_cast<std::size_t>(p.get_int("movements"));
  units_ = static_cast<std::size_t>(p.get_int("units"));
  max_duration_s_ = p.get_double("max_duration_s");
  bin_width_s_ = p.get_double("bin_width_s");
  etas_ = p.get_doubles("etas");
  reference_eta_ = p.get_double("reference_eta");
  eta_key_ = p.get_string("eta_key");
  condition_overrides_ = p.get_strings("condition_overrides");
  estimate_event_ = p.get_string("estimate_event");
  estimate_field_ = p.get_string("estimate_field");
  truth_channel_ = p.get_string("truth");
  dt_param_ = p.get_string("dt_param");
  clear_ltm_ = p.get_string("clear_long_term_memory");
  const auto& window = p.get_doubles("peak_window_s");
  checks_.decline_ratio = p.get_double("decline_ratio");
  checks_.plateau_start_s = p.get_double("plateau_start_s");
  checks_.plateau_tolerance = p.get_double("plateau_tolerance");
  checks_.rise_ratio = p.get_double("rise_ratio");

  if (movements_ % units_ != 0)
    diag.add(p.error("units", "movements (" + std::to_string(movements_) + ") must be a multiple of units (" +
                                  std::to_string(units_) + ")"));
  if (bin_width_s_ > max_duration_s_)
    diag.add(p.error("bin_width_s", "must not exceed max_duration_s (" + num(max_duration_s_) + " s)"));
  if (etas_.empty()) diag.add(p.error("etas", "needs at least one η"));
  // One line per repeated value, at its second occurrence: n copies would otherwise give n(n-1)/2 lines.
  std::map<double, std::size_t> eta_count;
  for (double eta : etas_)
    if (!std::isnan(eta) && ++eta_count[eta] == 2) diag.add(p.error("etas", "η = " + num(eta) + " is listed twice"));
  if (!etas_.empty() && std::find(etas_.begin(), etas_.end(), reference_eta_) == etas_.end())
    diag.add(p.error("reference_eta", "η = " + num(reference_eta_) + " is not one of the etas"));
  if (eta_key_.empty() || eta_key_.find('=') != std::string::npos)
    diag.add(p.error("eta_key", "expected a key path such as modules.sms.params.eta"));
  for (const auto& o : condition_overrides_)
    if (o.find('=') == std::string::npos || o.front() == '=')
      diag.add(p.error("condition_overrides", "expected key.path=value, got \"" + o + "\""));
  if (window.size() != 2 || window[0] > window[1]) {
    diag.add(p.error("peak_window_s", "expected [min, max] with min <= max"));
  } else {
    checks_.peak_min_s = window[0];
    checks_.peak_max_s = window[1];
  }
}

std::vector<std::pair<std::string, std::vector<std::string>>> Wolpert1995Protocol::conditions() const {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (double eta : etas_) {
    std::vector<std::string> ovs = condition_overrides_;
    ovs.push_back(eta_key_ + "=" + format_number(eta));
    out.emplace_back(label_for(eta), std::move(ovs));
  }
  return out;
}

std::size_t Wolpert1995Protocol::units(std::size_t) const { return units_; }
std::size_t Wolpert1995Protocol::trials_per_unit(std::size_t) const { return movements_ / units_; }

void Wolpert1995Protocol::run_unit(std::size_t unit, UnitRunner& runner) {
  Agent& agent = runner.agent();
  const World* world = agent.world();
  if (world == nullptr)
    throw ConfigError("protocol wolpert1995: the agent file '" + agent.config().file + "' has no world");
  world->truth_value(truth_channel_);  // throws ConfigError naming the channels there are

  // Seconds per tick: the world's own step when it declares one, else the agent's tick.
  double dt = agent.config().ticks.duration_s;
  const auto& ws = agent.config().world;
  if (ws.registered != nullptr) {
    const ParamSpec* spec = ws.registered->manifest.find_param(dt_param_);
    if (spec != nullptr && spec->type == ParamType::Double) dt = ws.params.get_double(dt_param_);
  }
  const auto max_ticks = static_cast<std::uint64_t>(std::max(1.0, std::ceil(max_duration_s_ / dt - 1e-9)));
  const double eta = etas_.at(runner.condition());

  EstimateSink sink(*world, estimate_event_, estimate_field_, truth_channel_);
  agent.add_sink(&sink);
  SinkGuard guard{agent, &sink};
  const std::size_t trials = trials_per_unit(runner.condition());
  for (std::size_t t = 0; t < trials && !runner.interrupted(); ++t) {
    const std::uint64_t ticks = 1 + runner.rng().below(max_ticks);
    TrialSettings settings;
    settings.seed = runner.rng().next_u64();
    const bool clear = clear_ltm_ == "each_trial" || (clear_ltm_ == "each_unit" && t == 0);
    runner.begin_trial(settings, clear);
    sink.clear();
    agent.run_ticks(static_cast<std::int64_t>(ticks));
    if (!sink.bad().empty()) throw RuntimeError("protocol wolpert1995: " + sink.bad());
    if (!sink.seen())
      throw RuntimeError("protocol wolpert1995: condition " + runner.condition_label() + ", unit " + std::to_string(unit) +
                         ", trial " + std::to_string(t) + ": the agent emitted no '" + estimate_event_ + "' event in " +
                         std::to_string(ticks) + " ticks (does its sensory-motor system start the movement by itself?)");
    Json row;
    row["condition"] = runner.condition_label();
    row["eta"] = eta;
    row["unit"] = unit;
    row["trial"] = t;
    row["ticks"] = ticks;
    row["duration_s"] = static_cast<double>(ticks) * dt;
    row["estimate_tick"] = sink.tick();
    row["estimated_m"] = sink.estimate();
    row["actual_m"] = sink.actual();
    row["error_m"] = sink.estimate() - sink.actual();
    row["eta_reported"] = sink.eta();
    runner.record("trials", std::move(row));
    runner.trial_done();
  }
}

Json Wolpert1995Protocol::write_outputs(const ExperimentData& data, OutputDir& out) {
  static const std::vector<std::string> kTrialColumns{"condition", "eta",         "unit",        "trial",
                                                      "ticks",     "duration_s",  "estimate_tick", "estimated_m",
                                                      "actual_m",  "error_m",     "eta_reported"};
  const auto found = data.tables.find("trials");
  const std::vector<Json> none;
  const std::vector<Json>& rows = found == data.tables.end() ? none : found->second;
  out.write_csv("trials.csv", kTrialColumns, rows);

  // Per condition, in the order of the etas.
  std::map<std::string, std::vector<std::pair<double, double>>> by_label;
  for (const auto& r : rows)
    by_label[r.at("condition").get<std::string>()].emplace_back(r.at("duration_s").get<double>(),
                                                                r.at("error_m").get<double>());
  std::vector<Json> all_rows, ref_rows;
  Json conditions = Json::array();
  Json ref_checks = Json::object();
  Json result = Json::object();
  bool passed = false;
  std::vector<std::pair<double, double>> eta_peaks;  // (η, peak bias) of the conditions with data
  Report report;
  for (double eta : etas_) {
    const std::string label = label_for(eta);
    const auto& samples = by_label[label];
    const std::vector<Bin> bins = bin_errors(samples, max_duration_s_, bin_width_s_);
    const Shape shape = analyse(bins, checks_);
    for (const auto& b : bins) {
      if (b.n == 0) continue;
      Json row{{"eta", eta}, {"duration_s", b.centre_s()}, {"mean_bias_m", b.mean_bias_m}, {"var_m2", b.var_m2}, {"n", b.n}};
      if (eta == reference_eta_) ref_rows.push_back(row);
      all_rows.push_back(std::move(row));
    }
    Json checks{{"overestimation", check_json(shape.overestimation)},
                {"interior_peak_then_decline", check_json(shape.interior_peak)},
                {"variance_rises_then_levels_off", check_json(shape.variance_levels_off)}};
    Json c{{"label", label},
           {"eta", eta},
           {"trials", samples.size()},
           {"peak_bias_duration_s", shape.peak ? Json(shape.peak_duration_s) : Json()},
           {"peak_bias_m", shape.peak ? Json(shape.peak_bias_m) : Json()},
           {"final_bias_m", shape.peak ? Json(shape.final_bias_m) : Json()},
           {"variance_first_bin_m2", shape.peak ? Json(shape.first_var_m2) : Json()},
           {"variance_plateau_m2", shape.plateau_var_m2 ? Json(*shape.plateau_var_m2) : Json()},
           {"checks", checks},
           {"passed", shape.passed()},
           {"bins", bins_json(bins)}};
    if (shape.peak) eta_peaks.emplace_back(eta, shape.peak_bias_m);
    report.conditions.push_back(ConditionReport{label, eta, samples.size(), shape});
    if (eta == reference_eta_) {
      ref_checks = checks;
      passed = shape.passed();
      result["peak_bias_duration_s"] = c["peak_bias_duration_s"];
      result["peak_bias_m"] = c["peak_bias_m"];
      result["variance_plateau_m2"] = c["variance_plateau_m2"];
    }
    conditions.push_back(std::move(c));
  }
  const Check ordering = peak_bias_decreases_with_eta(eta_peaks);

  out.write_csv("bias_variance.csv", {"duration_s", "mean_bias_m", "var_m2", "n"}, ref_rows);
  out.write_csv("bias_variance_by_eta.csv", {"eta", "duration_s", "mean_bias_m", "var_m2", "n"}, all_rows);

  Json summary{{"protocol", "wolpert1995"},
               {"interrupted", data.interrupted},
               {"trials", rows.size()},
               {"reference_eta", reference_eta_},
               {"peak_bias_duration_s", result.value("peak_bias_duration_s", Json())},
               {"peak_bias_m", result.value("peak_bias_m", Json())},
               {"variance_plateau_m2", result.value("variance_plateau_m2", Json())},
               {"checks", ref_checks},
               {"peak_bias_decreases_with_eta", check_json(ordering)},
               {"passed", passed},
               {"conditions", conditions}};
  if (!data.interrupted_reason.empty()) summary["interrupted_reason"] = data.interrupted_reason;
  out.write_json("summary.json", summary);
  report.trials = rows.size();
  report.units = units_;
  report.movements = movements_;
  report.interrupted = data.interrupted;
  report.reference_eta = reference_eta_;
  report.ordering = ordering;
  out.write_text("report.md", report_markdown(report));

  Json brief{{"trials", rows.size()}, {"interrupted", data.interrupted}};
  brief["peak_bias_duration_s"] = summary["peak_bias_duration_s"];
  brief["peak_bias_m"] = summary["peak_bias_m"];
  brief["variance_plateau_m2"] = summary["variance_plateau_m2"];
  Json checks = Json::object();
  for (const auto& [k, v] : ref_checks.items()) checks[k] = v.at("passed").get<bool>() ? "pass" : "fail";
  checks["peak_bias_decreases_with_eta"] = ordering.passed ? "pass" : "fail";
  brief["checks"] = checks;
  brief["passed"] = passed;
  return brief;
}

}  // namespace lida::wolpert1995

LIDA_PLUGIN(wolpert1995, registry) {
  registry.add_protocol(lida::wolpert1995::Wolpert1995Protocol::manifest(),
                        [] { return std::make_unique<lida::wolpert1995::Wolpert1995Protocol>(); });
}
