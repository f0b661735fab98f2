#pragma once

// The two experiments of Dong, Franklin & Agrawal (BICA 2015), Sect. 4.3–4.4, as an experiment
// protocol (type `dong2015`):
//
//  * exp1 (Fig. 2, estimation without memory of errors): blocks of lifts whose durations run
//    from min_duration to max_duration ticks in a shuffled order; at the stop tone the agent's
//    estimate of the gripper-tip height is compared with the actual height; long-term memory is
//    cleared before every trial; the mean error per duration.
//  * exp2 (Fig. 3, estimation with different memories of errors): for each switching rate,
//    sequences of training lifts with a light or a heavy object (switching object with the given
//    probability), then one probe lift with the heavy object, recorded every tick; the mean
//    error per tick of the probe, per rate.
//  * exp2_control (the causal control of Fig. 3): exp2 again, with the same object sequences
//    and trial seeds, and η fixed at 1; if the memory of errors orders the curves, the control's
//    curves lie close together.
//
// The analysis below is pure (tables in, figures and checks out) so that tests can call it. Each
// section names the source file that defines it: src/trials.cpp runs the trials and records the
// tables, src/analysis.cpp aggregates them into the figures, src/checks.cpp judges the figures,
// src/outputs.cpp writes the files, src/register.cpp holds the manifest and the registration.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <lida/events.hpp>
#include <lida/protocol.hpp>
#include <lida/random.hpp>

namespace lida::dong2015 {

// ---- the tables and their files (src/outputs.cpp) ----------------------------------------------

// The columns of trials.csv, fig2_within_trial.csv, fig3_memory_of_errors.csv (and
// fig3_control.csv) and the probe table.
const std::vector<std::string>& trial_columns();
const std::vector<std::string>& fig2_columns();
const std::vector<std::string>& fig3_columns();
const std::vector<std::string>& probe_columns();

// ---- the trial schedules (src/trials.cpp) ----------------------------------------------------

// One exp1 block: the durations min … max, each exactly once, in an order shuffled by
// Fisher–Yates with rng.below().
std::vector<std::int64_t> shuffled_block(std::int64_t min_duration, std::int64_t max_duration, Rng& rng);

// The objects of an exp2 training sequence (true = heavy): the first one drawn at random
// (rng.below(2)), each next one the other object with probability `switch_rate` (rng.uniform()).
std::vector<bool> object_sequence(std::size_t trials, double switch_rate, Rng& rng);

// The random stream of exp2 sequence `sequence` at the rate with index `rate_index`: its object
// sequence, then one trial seed per trial. It depends only on (seed, rate_index, sequence), so
// that exp2 and exp2_control run the same sequences with the same trial seeds.
Rng sequence_rng(std::uint64_t seed, std::size_t rate_index, std::size_t sequence);

// exp2 unit u → (index into switch_rates, sequence number).
inline std::pair<std::size_t, std::size_t> exp2_unit(std::size_t unit, std::size_t sequences) {
  return {unit / sequences, unit % sequences};
}

// ---- aggregation (src/analysis.cpp) -----------------------------------------------------------

// A mean and its sample standard deviation (n − 1; absent when n < 2).
struct Stat {
  std::size_t n = 0;
  double mean = 0.0;
  std::optional<double> sd;
};
Stat stat_of(const std::vector<double>& values);

// One line of fig2_within_trial.csv: the exp1 errors of one lift duration.
struct Fig2Row {
  std::int64_t duration_ticks = 0;
  Stat error_m;
};
// From the rows of the trials table whose experiment is "exp1": one row per duration that has
// trials, by increasing duration.
std::vector<Fig2Row> aggregate_fig2(const std::vector<Json>& trials);

// One line of fig3_memory_of_errors.csv: the probe errors of one switching rate at one tick.
struct Fig3Row {
  double switch_rate = 0.0;
  std::int64_t tick = 0;
  Stat error_m;
  std::optional<double> mean_eta;  // mean of the rows' eta (absent when none has one)
  std::size_t eta_n = 0;           // how many rows had an eta
};
// From the probe table: per rate (in the order of `rates`; rows of other rates are ignored) and
// tick (increasing), the rows of `experiment` that have data (a row without an `experiment`
// field counts as exp2's).
std::vector<Fig3Row> aggregate_fig3(const std::vector<Json>& probe, const std::vector<double>& rates,
                                    const std::string& experiment = "exp2");

// ---- figures (src/analysis.cpp) ---------------------------------------------------------------

struct Fig2Summary {
  std::size_t durations = 0;                // durations with data
  std::int64_t peak_duration_ticks = 0;     // the duration with the largest mean error (the first such)
  double peak_error_m = 0.0;
  double share_overestimated = 0.0;         // share of durations whose mean error is > 0
  std::optional<double> error_at_max_m;     // the mean error at max_duration
  std::optional<double> max_to_peak;        // error_at_max_m / peak_error_m (peak ≠ 0)
};
Fig2Summary summarise_fig2(const std::vector<Fig2Row>& rows, std::int64_t max_duration);

// "(a) 90 %" for the rate at `index` of switch_rates (letters in list order, as in the paper).
std::string rate_label(std::size_t index, double switch_rate);

// One curve of Fig. 3: the probe trials of one switching rate.
struct Curve {
  double switch_rate = 0.0;
  std::string label;                   // "(a) 90 %"
  std::size_t trials = 0;              // probe trials (the largest n over the ticks)
  std::optional<double> mean_eta;      // mean η of the probe trials
  std::int64_t peak_tick = 0;
  double peak_error_m = 0.0;
  double mean_error_m = 0.0;           // mean over the ticks of the per-tick mean error
  std::int64_t final_tick = 0;
  double final_error_m = 0.0;
  std::optional<double> final_to_peak;  // final / peak (peak ≠ 0)
};
// The curves of the rates that have data, in the order of `rates`.
std::vector<Curve> summarise_fig3(const std::vector<Fig3Row>& rows, const std::vector<double>& rates);

// A curve as (x, y) points by increasing x: Fig. 2's durations or a Fig. 3 curve's ticks.
struct Point {
  std::int64_t x = 0;
  double y = 0.0;
};
std::vector<Point> fig2_points(const std::vector<Fig2Row>& rows);
// The points of the curve of `rate` (ticks with data).
std::vector<Point> fig3_points(const std::vector<Fig3Row>& rows, double rate);

// After the curve's (first) maximum: the largest rise of y above its running minimum since the
// peak (0 when it never rises).
struct Rise {
  std::size_t peak_index = 0;
  double peak = 0.0;
  double largest_rise = 0.0;
  std::int64_t from_x = 0, to_x = 0;  // the running minimum's x and the x of the largest rise
};
Rise largest_rise_after_peak(const std::vector<Point>& curve);

// A bootstrap estimate: the value on the data and its percentile interval.
struct Interval {
  double estimate = 0.0;
  double lo = 0.0, hi = 0.0;
};
// Two adjacent switching rates (by decreasing rate): the differences higher − lower rate of the
// curves' mean error (over the ticks) and peak error.
struct Separation {
  std::string label;  // "(a) 90 % − (b) 70 %"
  double rate_high = 0.0, rate_low = 0.0;
  std::size_t sequences_high = 0, sequences_low = 0;
  Interval mean_diff, peak_diff;
};
// The percentile interval of `values` (sorted in place) at `confidence`, by linear interpolation
// between order statistics.
std::pair<double, double> percentile_interval(std::vector<double>& values, double confidence);
struct CheckSettings;  // the settings of the checks, below; the bootstrap reads its own from it
// Resamples the probe sequences of every rate (rows of `experiment`) with replacement,
// `s.bootstrap_resamples` times from Rng(s.bootstrap_seed), recomputes each curve's mean and peak
// error and the adjacent differences; one Separation per adjacent pair of rates with data, by
// decreasing rate. Deterministic: the same rows and settings give the same intervals.
std::vector<Separation> bootstrap_separation(const std::vector<Json>& probe, const std::vector<double>& rates,
                                             const CheckSettings& s, const std::string& experiment = "exp2");

// ---- checks (src/checks.cpp) ------------------------------------------------------------------

enum class Status { kPass, kFail, kSkipped };
const char* to_string(Status s);  // "pass", "fail", "skipped"

// The unit of a check's margin: metres, ticks, a share (0 … 1) or η.
enum class MarginUnit { kMetres, kTicks, kShare, kEta };
const char* to_string(MarginUnit u);  // "m", "ticks", "share", "eta"

struct Check {
  std::string name;
  Status status = Status::kSkipped;
  std::string detail;  // what we found
  std::string paper;   // what the paper reports
  // How far from failing, in `margin_unit`: >= 0 when the check passes, < 0 when it fails (the
  // strict comparisons pass only above 0); absent when the check is skipped.
  std::optional<double> margin;
  MarginUnit margin_unit = MarginUnit::kMetres;
};
// The margin for a report: "0.123 mm", "5 ticks", "8.3 % points", "0.085".
std::string margin_text(const Check& c);

struct CheckSettings {
  double overestimation_share = 0.9;  // fig2_overestimation: share of durations with mean error > 0
  double peak_min = 10.0;             // fig2_peak_window: the peak duration in [peak_min, peak_max] ticks
  double peak_max = 40.0;
  double decline_ratio = 0.7;         // fig2_decline: error at max_duration ≤ ratio × peak
  double eta_low_max = 0.65;          // fig3_eta_extremes: mean η < this at the highest rate
  double eta_high_min = 1.35;         //   and > this at the lowest
  double fig3_decline_ratio = 0.9;    // fig3_decline: final ≤ ratio × peak, peak not at the last tick
  double max_slip_m = 0.002;          // grasp_slip: the object's slip in the hand at every tone ≤ this
  double monotone_tolerance = 0.1;    // fig2_decline_monotone: largest rise above the running minimum ≤ this × peak
  std::size_t early_points = 3;       // fig2/fig3_overestimation_all: the first recorded points allowed to be
  double early_tolerance = 0.05;      //   slightly negative: ≥ −early_tolerance × the curve's peak; the rest > 0
  std::size_t bootstrap_resamples = 2000;  // fig3_separation: resamples of the sequences
  double separation_confidence = 0.95;     //   the percentile interval's level
  std::uint64_t bootstrap_seed = 0;        //   the seed of the resampling
  double control_flat_ratio = 0.25;   // fig3_control_flat: control spread ≤ this × the memory-of-errors spread
};

// fig2_overestimation, fig2_peak_window, fig2_decline (skipped without exp1 data).
std::vector<Check> fig2_checks(const Fig2Summary& fig2, const CheckSettings& s);
// grasp_slip: the largest `slip_m` of the trial rows (the object's displacement in the hand at
// the tone) is at most max_slip_m; skipped when no row has one.
Check slip_check(const std::vector<Json>& trials, const CheckSettings& s);
// fig3_peak_order, fig3_mean_order, fig3_eta_extremes, fig3_overestimation, fig3_decline
// (skipped when the curves they compare are missing).
std::vector<Check> fig3_checks(const std::vector<Curve>& curves, const CheckSettings& s);

// fig2_decline_monotone: the largest rise after the peak is at most monotone_tolerance × the peak;
// margin monotone_tolerance × peak − the largest rise (skipped without exp1 data).
Check decline_monotone_check(const std::vector<Point>& fig2, const CheckSettings& s);

// fig2_overestimation_all / fig3_overestimation_all: on every curve, y > 0 at every point after
// the first early_points, and y ≥ −early_tolerance × the curve's peak at the first early_points.
// Margin: the smallest of (the smallest y after the first points) and (the smallest y of the first
// points + early_tolerance × peak) over the curves. Skipped without curves.
Check overestimation_all_check(const std::string& name, const std::string& paper,
                               const std::vector<std::pair<std::string, std::vector<Point>>>& curves,
                               const CheckSettings& s);

// fig3_separation: every interval's lower bound is above zero; margin: the smallest lower bound.
Check separation_check(const std::vector<Separation>& pairs, const CheckSettings& s);

// fig3_control_flat: the spread (max − min) of the control curves' mean errors is at most
// control_flat_ratio × the spread of the memory-of-errors curves; margin: ratio × spread −
// the control's spread. Skipped unless both have two curves or more.
Check control_flat_check(const std::vector<Curve>& curves, const std::vector<Curve>& control, const CheckSettings& s);
// One sentence on what the control shows, with the numbers ("" without both sets of curves).
std::string control_sentence(const std::vector<Curve>& curves, const std::vector<Curve>& control, const CheckSettings& s);

// ---- the whole analysis (src/analysis.cpp) ----------------------------------------------------

// Everything write_outputs computes from the tables.
struct Analysis {
  std::vector<Fig2Row> fig2;
  Fig2Summary fig2_summary;
  std::vector<Fig3Row> fig3;
  std::vector<Curve> curves;
  std::vector<Fig3Row> fig3_control;  // the exp2_control probe rows, aggregated like fig3
  std::vector<Curve> control_curves;
  std::vector<Separation> separation;
  std::string control_text;   // control_sentence
  std::vector<Check> checks;  // the fig2 checks, then the fig3 checks, then grasp_slip
  std::size_t passed_checks = 0, failed_checks = 0, skipped_checks = 0;
  // No check failed and at least one was not skipped.
  bool passed = false;
};
Analysis analyse(const std::vector<Json>& trials, const std::vector<Json>& probe, const std::vector<double>& rates,
                 std::int64_t max_duration, const CheckSettings& s);

// ---- the outputs (src/outputs.cpp) -------------------------------------------------------------

// The trials of each experiment (rows whose `experiment` is exp1, exp2 or exp2_control).
struct TrialCounts {
  std::size_t exp1 = 0, exp2 = 0, exp2_control = 0;
};
TrialCounts count_trials(const std::vector<Json>& trials);

// The counts below the paper's (40 blocks, 25 sequences, 30 training trials), as "blocks 4 < 40",
// in that order; the order checks are not meaningful with them.
std::vector<std::string> reduced_counts(std::int64_t blocks, std::int64_t sequences, std::int64_t training_trials);

// The rows of fig2_within_trial.csv (fig2_columns) and of fig3_memory_of_errors.csv and
// fig3_control.csv (fig3_columns); an absent SD or mean η is null (an empty cell).
std::vector<Json> fig2_table(const std::vector<Fig2Row>& rows);
std::vector<Json> fig3_table(const std::vector<Fig3Row>& rows);

// A check as summary.json holds it: status, passed (null when skipped), margin, margin_unit,
// detail, paper.
Json check_json(const Check& c);

// What summary.json and report.md state besides the analysis: the run's counts and the protocol's
// settings they name.
struct RunFacts {
  std::size_t trials = 0, probe_rows = 0;  // rows of the tables trials and probe
  TrialCounts counts;
  bool interrupted = false;
  std::string interrupted_reason;    // ExperimentData::interrupted_reason
  std::vector<std::string> reduced;  // reduced_counts
  std::int64_t min_duration = 0, max_duration = 0, probe_duration = 0;
  std::int64_t training_trials = 0, washout_trials = 0;
  std::size_t bootstrap_resamples = 0;
  double separation_confidence = 0.0;
  std::uint64_t bootstrap_seed = 0;
};
Json summary_json(const Analysis& a, const RunFacts& f);
std::string report_markdown(const Analysis& a, const RunFacts& f);

// ---- the protocol (src/trials.cpp; manifest() in src/register.cpp, write_outputs() in src/outputs.cpp)

enum class Experiment { kExp1, kExp2, kExp2Control };

class Dong2015Protocol final : public Protocol {
 public:
  static Manifest manifest();

  void configure(const Params& params, Diagnostics& diag) override;
  std::vector<std::pair<std::string, std::vector<std::string>>> conditions() const override;
  std::size_t units(std::size_t condition) const override;
  std::size_t trials_per_unit(std::size_t condition) const override;
  void run_unit(std::size_t unit, UnitRunner& runner) override;
  // experiment, switch_rate, sequence, trial, object_mass_kg, duration_ticks: the schedule
  // run_unit follows, drawn from the same streams.
  std::vector<Json> trial_keys(std::size_t condition, std::size_t unit, Rng rng, std::uint64_t experiment_seed) const override;
  // rate, block (exp1's sequence), duration, mass.
  std::vector<std::pair<std::string, std::string>> trial_key_aliases() const override;
  Json write_outputs(const ExperimentData& data, OutputDir& out) override;
  std::string plot_script() const override { return "dong2015.py"; }
  // The CSV tables, summary.json, report.md and the three figures of dong2015.py.
  std::vector<std::string> output_files() const override;

 private:
  std::vector<Experiment> experiments_;  // the selected ones, in the order exp1, exp2, exp2_control
  std::vector<std::string> exp1_overrides_, exp2_overrides_, exp2_control_overrides_;
  std::int64_t blocks_ = 40;
  std::int64_t min_duration_ = 6, max_duration_ = 65;
  double exp1_mass_kg_ = 0.3;
  std::vector<double> switch_rates_;
  std::int64_t sequences_ = 25;
  std::int64_t training_trials_ = 30, training_duration_ = 65;
  std::int64_t washout_trials_ = 0;
  double washout_mass_kg_ = 0.2, light_mass_kg_ = 0.1, heavy_mass_kg_ = 0.3;
  std::int64_t probe_duration_ = 65;
  std::int64_t after_tone_ticks_ = 2;
  std::int64_t setup_timeout_ticks_ = 600;
  std::string truth_, estimate_field_, tone_signal_, feedback_signal_, slip_truth_;
  CheckSettings checks_;
};

}  // namespace lida::dong2015
