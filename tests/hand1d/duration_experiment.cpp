#include "duration_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace lida::hand1d::test {

MovementOutcome run_movement(PointMassHand& hand, HandFilter& filter,
                             const InternalModelConfig& model, const ForceProfile& force, int steps,
                             double eta) {
  if (steps < 1) {
    throw std::invalid_argument("hand1d: a movement needs at least one step, got " +
                                std::to_string(steps));
  }
  const double dt = hand.config().dt_s;
  hand.reset();
  filter.reset(State::Zero(), kalman_sms::initial_covariance(model));
  HandFilter::Input u;
  HandFilter::Measurement z;
  for (int k = 0; k < steps; ++k) {
    u(0) = force(k * dt);
    hand.step(u(0));
    filter.predict(u);
    z(0) = hand.sense_position();
    filter.correct(z, eta);
  }
  MovementOutcome out;
  out.duration_s = steps * dt;
  out.estimated_position_m = filter.state()(kPosition);
  out.actual_position_m = hand.position();
  return out;
}

void DurationExperimentConfig::validate() const {
  plant.validate();
  model.validate();
  force.validate();
  if (!(eta > 0.0) || !std::isfinite(eta)) {
    throw std::invalid_argument("hand1d: experiment.eta must be finite and > 0");
  }
  if (movements == 0) {
    throw std::invalid_argument("hand1d: experiment.movements must be > 0");
  }
  if (!(max_duration_s >= plant.dt_s) || !std::isfinite(max_duration_s)) {
    throw std::invalid_argument("hand1d: experiment.max_duration_s must be finite and >= dt");
  }
  if (!(bin_width_s > 0.0) || !(bin_width_s <= max_duration_s)) {
    throw std::invalid_argument("hand1d: experiment.bin_width_s must be in (0, max_duration_s]");
  }
}

DurationExperimentResult run_duration_experiment(const DurationExperimentConfig& config) {
  config.validate();
  PointMassHand hand(config.plant);
  HandFilter filter(kalman_sms::make_filter_model(config.model, config.plant.dt_s), config.covariance_update);
  std::mt19937_64 duration_rng(config.duration_seed);
  // (0, max] as max − U[0, max).
  std::uniform_real_distribution<double> draw(0.0, config.max_duration_s);

  const double dt = config.plant.dt_s;
  const int max_steps = static_cast<int>(std::ceil(config.max_duration_s / dt - 1e-9));
  const auto bin_count =
      static_cast<std::size_t>(std::ceil(config.max_duration_s / config.bin_width_s - 1e-9));

  DurationExperimentResult result;
  result.eta = config.eta;
  result.bins.resize(bin_count);
  std::vector<double> m2(bin_count, 0.0);  // Welford sums of squared deviations
  for (std::size_t i = 0; i < bin_count; ++i) {
    result.bins[i].start_s = static_cast<double>(i) * config.bin_width_s;
    result.bins[i].end_s =
        std::min(config.max_duration_s, result.bins[i].start_s + config.bin_width_s);
  }

  for (std::size_t trial = 0; trial < config.movements; ++trial) {
    const double duration = config.max_duration_s - draw(duration_rng);
    const int steps = std::clamp(static_cast<int>(std::ceil(duration / dt - 1e-9)), 1, max_steps);
    const MovementOutcome out =
        run_movement(hand, filter, config.model, config.force, steps, config.eta);
    // Bin i holds durations in (i w, (i + 1) w].
    const double position = out.duration_s / config.bin_width_s;
    auto bin = static_cast<std::size_t>(std::max(0.0, std::ceil(position - 1e-9) - 1.0));
    bin = std::min(bin, bin_count - 1);
    DurationBin& b = result.bins[bin];
    const double e = out.error_m();
    ++b.count;
    const double delta = e - b.mean_bias_m;
    b.mean_bias_m += delta / static_cast<double>(b.count);
    m2[bin] += delta * (e - b.mean_bias_m);
  }
  for (std::size_t i = 0; i < bin_count; ++i) {
    DurationBin& b = result.bins[i];
    b.variance_m2 = b.count > 1 ? m2[i] / static_cast<double>(b.count - 1) : 0.0;
  }
  return result;
}

}  // namespace lida::hand1d::test
