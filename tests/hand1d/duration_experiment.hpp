#pragma once

// The duration experiment of Wolpert, Ghahramani & Jordan (1995) run directly on the hand and
// the Kalman SMS's internal model, without the framework: the reference the tests hold the
// hand and the filter to.

#include <lida/estimation/kalman_filter.hpp>
#include <lida/hand1d/point_mass_hand.hpp>
#include <lida/kalman_sms/internal_model.hpp>

#include "force_profile.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lida::hand1d::test {

using kalman_sms::HandFilter;
using kalman_sms::InternalModelConfig;

// Estimated and actual hand position when a movement is stopped.
struct MovementOutcome {
  double duration_s = 0.0;
  double estimated_position_m = 0.0;
  double actual_position_m = 0.0;
  // Sign convention of the memory of errors: estimated − actual, positive = overestimation.
  double error_m() const { return estimated_position_m - actual_position_m; }
};

// One movement from rest at the origin, `steps` periods long. Each period: the hand moves
// under the command, the filter predicts from the efference copy of the same command, then
// corrects with the sensed position weighted by η (held for the whole movement).
MovementOutcome run_movement(PointMassHand& hand, HandFilter& filter,
                             const InternalModelConfig& model, const ForceProfile& force, int steps,
                             double eta);

// Wolpert, Ghahramani & Jordan (1995): movements of random duration in the dark, the position
// estimate read out at the stop signal, errors grouped by duration.
struct DurationExperimentConfig {
  PlantConfig plant;
  InternalModelConfig model;
  ForceProfile force;
  estimation::CovarianceUpdate covariance_update = estimation::CovarianceUpdate::kPaper;
  // Learning rate applied in every movement.
  double eta = 1.0;
  std::size_t movements = 2400;
  // Durations are drawn uniformly from (0, max_duration_s] and rounded up to whole periods.
  double max_duration_s = 3.0;
  double bin_width_s = 0.25;
  // Seed of the duration draws (the plant's noise has its own seed in `plant`).
  std::uint64_t duration_seed = 2;

  // Throws std::invalid_argument on any invalid field, including those of the parts.
  void validate() const;
};

// Statistics of the errors of the movements whose duration falls in (start_s, end_s].
struct DurationBin {
  double start_s = 0.0;
  double end_s = 0.0;
  std::size_t count = 0;
  double mean_bias_m = 0.0;
  // Unbiased sample variance of the error; 0 when count < 2.
  double variance_m2 = 0.0;

  double centre_s() const { return 0.5 * (start_s + end_s); }
};

struct DurationExperimentResult {
  double eta = 1.0;
  std::vector<DurationBin> bins;
};

// Deterministic: the same config gives bit-identical results.
DurationExperimentResult run_duration_experiment(const DurationExperimentConfig& config);

}  // namespace lida::hand1d::test
