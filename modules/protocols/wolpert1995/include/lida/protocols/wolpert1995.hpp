#pragma once

// The Wolpert, Ghahramani & Jordan (1995) protocol (type `wolpert1995`): movements of random
// duration in (0, max] made in the dark; at the stop the agent's position estimate is compared
// with the true hand position; errors (estimated − actual) are grouped by duration into bins
// of mean bias and variance, for each learning rate η (docs/experiments.md).

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <lida/events.hpp>
#include <lida/protocol.hpp>

namespace lida::wolpert1995 {

// The errors of the movements whose duration falls in (start_s, end_s].
struct Bin {
  double start_s = 0.0;
  double end_s = 0.0;
  std::size_t n = 0;
  double mean_bias_m = 0.0;  // mean of estimated − actual; 0 when n = 0
  double var_m2 = 0.0;       // unbiased sample variance; 0 when n < 2
  double centre_s() const { return 0.5 * (start_s + end_s); }
};

// Groups (duration [s], error [m]) pairs into the bins (i w, (i + 1) w], i = 0 … ⌈max / w⌉ − 1
// (the last one ends at max). Durations outside (0, max] go to the first or last bin. The
// mean and the variance are computed in two passes over each bin, in the order given.
std::vector<Bin> bin_errors(const std::vector<std::pair<double, double>>& samples, double max_duration_s,
                            double bin_width_s);

// Thresholds of the shape checks.
struct CheckSettings {
  double peak_min_s = 0.6;          // the bias peak's bin centre must lie in [peak_min_s, peak_max_s]
  double peak_max_s = 1.4;
  double decline_ratio = 0.6;       // the last bin's bias must be below this fraction of the peak
  double plateau_start_s = 2.0;     // bins starting at or after this form the variance plateau
  double plateau_tolerance = 0.3;   // every plateau bin within this relative distance of their mean
  double rise_ratio = 0.5;          // the first bin's variance must be below this fraction of the plateau
};

struct Check {
  bool passed = false;
  std::string detail;
  std::string margin = "-";  // how far from failing, in its units (negative: fails by that much); report.md only
};

// The shape of one condition's bias and variance curves.
struct Shape {
  std::optional<std::size_t> peak;  // index of the bin with the largest mean bias
  double peak_duration_s = 0.0;     // its centre
  double peak_bias_m = 0.0;
  double final_bias_m = 0.0;        // the last non-empty bin
  double first_var_m2 = 0.0;        // the first bin with n ≥ 2
  std::optional<double> plateau_var_m2;
  Check overestimation;             // every non-empty bin has a positive mean bias
  Check interior_peak;              // peak inside the window, not at either end, then a decline
  Check variance_levels_off;        // variance rises from the first bin and levels off on the plateau
  bool passed() const { return overestimation.passed && interior_peak.passed && variance_levels_off.passed; }
};

Shape analyse(const std::vector<Bin>& bins, const CheckSettings& settings);

// peak_bias_decreases_with_eta: given (η, peak bias [m]) of the conditions with data, in any
// order, the peak bias falls strictly as η rises. Needs two conditions.
Check peak_bias_decreases_with_eta(std::vector<std::pair<double, double>> eta_peaks);

// The movements per η of the full protocol (the default); fewer are reduced counts.
inline constexpr std::size_t kFullMovements = 2400;

// What report.md is written from: the figures summary.json holds.
struct ConditionReport {
  std::string label;
  double eta = 0.0;
  std::size_t trials = 0;
  Shape shape;
};
struct Report {
  std::size_t trials = 0;
  std::size_t units = 0;           // per condition
  std::size_t movements = 0;       // per condition, as configured
  bool interrupted = false;
  double reference_eta = 1.0;
  std::vector<ConditionReport> conditions;  // in the order of the etas
  Check ordering;                  // peak_bias_decreases_with_eta
};

// report.md: what was run, the checks of the reference η and the ordering with their values
// and margins, each condition's figures, and a sentence when the counts are reduced.
std::string report_markdown(const Report& r);

class Wolpert1995Protocol final : public Protocol {
 public:
  static Manifest manifest();

  void configure(const Params& params, Diagnostics& diag) override;
  std::vector<std::pair<std::string, std::vector<std::string>>> conditions() const override;
  std::size_t units(std::size_t condition) const override;
  std::size_t trials_per_unit(std::size_t condition) const override;
  void run_unit(std::size_t unit, UnitRunner& runner) override;
  Json write_outputs(const ExperimentData& data, OutputDir& out) override;
  std::string plot_script() const override { return "wolpert1995.py"; }
  // trials.csv, bias_variance.csv, bias_variance_by_eta.csv, summary.json, report.md and the
  // figure of wolpert1995.py, bias_variance.png.
  std::vector<std::string> output_files() const override {
    return {"trials.csv", "bias_variance.csv", "bias_variance_by_eta.csv", "summary.json", "report.md", "bias_variance.png"};
  }

  // The label of the condition with learning rate η ("eta=0.6").
  static std::string label_for(double eta);

 private:
  std::size_t movements_ = 2400;
  std::size_t units_ = 8;
  double max_duration_s_ = 3.0;
  double bin_width_s_ = 0.25;
  std::vector<double> etas_;
  double reference_eta_ = 1.0;
  std::string eta_key_;
  std::vector<std::string> condition_overrides_;
  std::string estimate_event_;
  std::string estimate_field_;
  std::string truth_channel_;
  std::string dt_param_;
  std::string clear_ltm_;
  CheckSettings checks_;
};

}  // namespace lida::wolpert1995
