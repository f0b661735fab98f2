// The outputs of the dong2015 protocol: the CSV files of its tables and figures, summary.json,
// report.md and the brief result the runner prints.

#include "lida/protocols/dong2015.hpp"

#include <sstream>

#include <lida/format.hpp>

#include "dong2015_internal.hpp"

namespace lida::dong2015 {

namespace {

Json opt(const std::optional<double>& v) { return v ? Json(*v) : Json(); }

// The checks that need the paper's numbers of sequences.
constexpr const char* kOrderChecks = "fig3_peak_order, fig3_mean_order, fig3_separation and fig3_control_flat";

}  // namespace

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

Json check_json(const Check& c) {
  Json passed = c.status == Status::kSkipped ? Json() : Json(c.status == Status::kPass);
  return Json{{"status", to_string(c.status)}, {"passed", passed},
              {"margin", opt(c.margin)},       {"margin_unit", to_string(c.margin_unit)},
              {"detail", c.detail},            {"paper", c.paper}};
}

TrialCounts count_trials(const std::vector<Json>& trials) {
  TrialCounts n;
  for (const auto& r : trials) {
    const std::string* e = experiment_of(r);
    if (e == nullptr) continue;
    if (*e == kExp1) ++n.exp1;
    if (*e == kExp2) ++n.exp2;
    if (*e == kExp2Control) ++n.exp2_control;
  }
  return n;
}

std::vector<std::string> reduced_counts(std::int64_t blocks, std::int64_t sequences, std::int64_t training_trials) {
  std::vector<std::string> reduced;
  if (blocks < 40) reduced.push_back("blocks " + std::to_string(blocks) + " < 40");
  if (sequences < 25) reduced.push_back("sequences " + std::to_string(sequences) + " < 25");
  if (training_trials < 30) reduced.push_back("training_trials " + std::to_string(training_trials) + " < 30");
  return reduced;
}

std::vector<Json> fig2_table(const std::vector<Fig2Row>& rows) {
  std::vector<Json> fig2_rows;
  for (const auto& r : rows)
    fig2_rows.push_back(Json{{"duration_ticks", r.duration_ticks}, {"mean_error_m", r.error_m.mean},
                             {"sd_error_m", opt(r.error_m.sd)}, {"n", r.error_m.n}});
  return fig2_rows;
}

std::vector<Json> fig3_table(const std::vector<Fig3Row>& rows) {
  std::vector<Json> out_rows;
  for (const auto& r : rows)
    out_rows.push_back(Json{{"switch_rate", r.switch_rate}, {"tick", r.tick}, {"mean_error_m", r.error_m.mean},
                            {"sd_error_m", opt(r.error_m.sd)}, {"n", r.error_m.n}, {"mean_eta", opt(r.mean_eta)}});
  return out_rows;
}

Json summary_json(const Analysis& a, const RunFacts& f) {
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
  for (const auto& c : a.checks) checks[c.name] = check_json(c);
  Json summary{{"protocol", "dong2015"},
               {"interrupted", f.interrupted},
               {"trials", f.trials},
               {"exp1_trials", f.counts.exp1},
               {"exp2_trials", f.counts.exp2},
               {"exp2_control_trials", f.counts.exp2_control},
               {"probe_rows", f.probe_rows},
               {"reduced_counts", !f.reduced.empty()},
               {"fig2", fig2},
               {"fig3", Json{{"curves", curves_json(a.curves)},
                             {"paper", "errors smaller in more stable environments: (a) 90 % largest, (e) 10 % smallest; "
                                       "η near 0.5 at 90 %, near 1.5 at 10 %; (b)-(e) peak and decline, (a) rises"}}},
               {"fig3_separation", Json{{"resamples", f.bootstrap_resamples},
                                        {"confidence", f.separation_confidence},
                                        {"seed", f.bootstrap_seed},
                                        {"pairs", pairs}}},
               {"fig3_control", Json{{"curves", curves_json(a.control_curves)}, {"finding", a.control_text}}},
               {"checks", checks},
               {"checks_passed", a.passed_checks},
               {"checks_failed", a.failed_checks},
               {"checks_skipped", a.skipped_checks},
               {"passed", a.passed}};
  if (!f.interrupted_reason.empty()) summary["interrupted_reason"] = f.interrupted_reason;
  if (!f.reduced.empty())
    summary["reduced_counts_note"] = std::string("the order checks (") + kOrderChecks + ") are not meaningful at this size";
  return summary;
}

std::string report_markdown(const Analysis& a, const RunFacts& f) {
  const Fig2Summary& f2 = a.fig2_summary;
  const bool has_fig2 = f2.durations > 0;
  std::ostringstream md;
  md << "# Dong, Franklin & Agrawal (2015): experiments 1 and 2\n\n";
  md << f.trials << " trials (exp1: " << f.counts.exp1 << ", exp2: " << f.counts.exp2 << ", exp2_control: "
     << f.counts.exp2_control << "), " << f.probe_rows << " probe samples.";
  if (f.interrupted) md << " **The run was interrupted**: the figures use the completed trials only.";
  md << "\n\n**Result: " << (a.passed ? "passed" : "not passed") << "** (" << a.passed_checks << " passed, "
     << a.failed_checks << " failed, " << a.skipped_checks << " skipped).\n\n";
  if (!f.reduced.empty()) {
    md << "**Reduced counts** (";
    for (std::size_t i = 0; i < f.reduced.size(); ++i) md << (i ? ", " : "") << f.reduced[i];
    md << "; the paper: 40 blocks, 25 sequences per rate, 30 training lifts): the order checks " << kOrderChecks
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
    md << "| error at t = " << f.max_duration << " | "
       << (f2.error_at_max_m ? mm(*f2.error_at_max_m) + (f2.max_to_peak ? " (" + fixed(*f2.max_to_peak, 2) + " × peak)" : "")
                             : std::string("no data"))
       << " | declines after the peak |\n";
  }
  auto curve_table = [&](const std::vector<Curve>& cs) {
    md << "| curve | probe trials | mean η | peak | mean error | final (t = " << f.probe_duration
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
    md << "Probe lift with the heavy object after " << f.training_trials << " training lifts";
    if (f.washout_trials > 0) md << " and " << f.washout_trials << " washout lifts";
    md << "; errors recorded at ticks " << f.min_duration << "–" << f.probe_duration << ".\n\n";
    curve_table(a.curves);
    md << "\nPaper: (a) 90 % largest, (e) 10 % smallest; η near 0.5 at 90 % and near 1.5 at 10 %; (b)–(e) peak and "
          "then decline, (a) rises without a decline.\n";
  }
  if (!a.separation.empty()) {
    const std::string level = num(f.separation_confidence * 100.0) + " %";
    md << "\n### Separation of adjacent curves (`fig3_separation`)\n\n"
       << "Differences higher − lower switching rate of the curves' mean error (over the ticks) and peak error, with "
       << level << " percentile intervals from " << f.bootstrap_resamples
       << " bootstrap resamples of each rate's sequences (with replacement; seed " << f.bootstrap_seed << ").\n\n"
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
  return md.str();
}

std::vector<std::string> Dong2015Protocol::output_files() const {
  return {"trials.csv", "probe.csv",   "fig2_within_trial.csv", "fig3_memory_of_errors.csv", "fig3_control.csv",
          "summary.json", "report.md", "fig2.png",              "fig3.png",                  "fig3_control.png"};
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

  RunFacts f;
  f.trials = trials.size();
  f.probe_rows = probe.size();
  f.counts = count_trials(trials);
  f.interrupted = data.interrupted;
  f.interrupted_reason = data.interrupted_reason;
  f.reduced = reduced_counts(blocks_, sequences_, training_trials_);
  f.min_duration = min_duration_;
  f.max_duration = max_duration_;
  f.probe_duration = probe_duration_;
  f.training_trials = training_trials_;
  f.washout_trials = washout_trials_;
  f.bootstrap_resamples = settings.bootstrap_resamples;
  f.separation_confidence = settings.separation_confidence;
  f.bootstrap_seed = settings.bootstrap_seed;

  out.write_csv("trials.csv", trial_columns(), trials);
  out.write_csv("probe.csv", probe_columns(), probe);
  out.write_csv("fig2_within_trial.csv", fig2_columns(), fig2_table(a.fig2));
  out.write_csv("fig3_memory_of_errors.csv", fig3_columns(), fig3_table(a.fig3));
  out.write_csv("fig3_control.csv", fig3_columns(), fig3_table(a.fig3_control));
  const Json summary = summary_json(a, f);
  out.write_json("summary.json", summary);
  out.write_text("report.md", report_markdown(a, f));

  Json brief{{"trials", f.trials}, {"interrupted", f.interrupted}};
  brief["fig2_peak_duration_ticks"] = summary.at("fig2").at("peak_duration_ticks");
  brief["fig2_peak_error_m"] = summary.at("fig2").at("peak_error_m");
  brief["reduced_counts"] = !f.reduced.empty();
  Json brief_checks = Json::object();
  for (const auto& c : a.checks) brief_checks[c.name] = to_string(c.status);
  brief["checks"] = brief_checks;
  brief["passed"] = a.passed;
  return brief;
}

}  // namespace lida::dong2015
