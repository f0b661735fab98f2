#include "duration_experiment.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>

using namespace lida::hand1d;
using namespace lida::hand1d::test;
using lida::kalman_sms::make_filter_model;

namespace {

DurationExperimentConfig config_for(double eta) {
  DurationExperimentConfig c;
  c.eta = eta;
  c.movements = 12000;
  return c;
}

std::size_t peak_bin(const DurationExperimentResult& r) {
  const auto it = std::max_element(r.bins.begin(), r.bins.end(), [](const auto& a, const auto& b) {
    return a.mean_bias_m < b.mean_bias_m;
  });
  return static_cast<std::size_t>(it - r.bins.begin());
}

double mean_variance(const DurationExperimentResult& r, double from_s) {
  double sum = 0.0;
  int n = 0;
  for (const DurationBin& b : r.bins) {
    if (b.start_s >= from_s - 1e-9) {
      sum += b.variance_m2;
      ++n;
    }
  }
  return sum / n;
}

// Overestimation everywhere, an interior peak near 1 s and a decline after it.
void check_bias_shape(const DurationExperimentResult& r, double max_peak_s, double decline) {
  for (const DurationBin& b : r.bins) {
    CAPTURE(b.centre_s(), b.mean_bias_m);
    CHECK(b.mean_bias_m > 0.0);
  }
  const std::size_t peak = peak_bin(r);
  CAPTURE(r.eta, r.bins[peak].centre_s(), r.bins[peak].mean_bias_m, r.bins.back().mean_bias_m);
  CHECK(peak > 0);
  CHECK(peak + 2 < r.bins.size());
  CHECK(r.bins[peak].centre_s() >= 0.6);
  CHECK(r.bins[peak].centre_s() <= max_peak_s);
  CHECK(r.bins.back().mean_bias_m < decline * r.bins[peak].mean_bias_m);
}

// Variance rising from near zero, then level: the bins after 2 s agree within 15 %.
void check_variance_shape(const DurationExperimentResult& r) {
  const double plateau = mean_variance(r, 2.0);
  CAPTURE(r.eta, r.bins.front().variance_m2, plateau);
  CHECK(r.bins.front().variance_m2 < 0.3 * plateau);
  CHECK(r.bins[2].variance_m2 < 0.7 * plateau);
  for (const DurationBin& b : r.bins) {
    if (b.start_s >= 2.0 - 1e-9) {
      CAPTURE(b.centre_s(), b.variance_m2);
      CHECK(std::abs(b.variance_m2 - plateau) < 0.15 * plateau);
    }
  }
}

}  // namespace

TEST_CASE("the standard filter overestimates with an early bias peak and a levelling variance",
          "[hand1d][wolpert]") {
  const DurationExperimentResult r = run_duration_experiment(config_for(1.0));
  check_bias_shape(r, 1.4, 0.4);
  check_variance_shape(r);
}

TEST_CASE("eta below and above one keep the shape and order the bias", "[hand1d][wolpert]") {
  const DurationExperimentResult low = run_duration_experiment(config_for(0.6));
  const DurationExperimentResult one = run_duration_experiment(config_for(1.0));
  const DurationExperimentResult high = run_duration_experiment(config_for(1.4));
  // Learning less from the proprioceptive error peaks later and declines more slowly.
  check_bias_shape(low, 1.6, 0.6);
  check_bias_shape(high, 1.4, 0.3);
  check_variance_shape(low);
  check_variance_shape(high);
  const auto peak = [](const DurationExperimentResult& r) {
    return r.bins[peak_bin(r)].mean_bias_m;
  };
  CHECK(peak(low) > peak(one));
  CHECK(peak(one) > peak(high));
  CHECK(low.bins.back().mean_bias_m > one.bins.back().mean_bias_m);
  CHECK(one.bins.back().mean_bias_m > high.bins.back().mean_bias_m);
}

TEST_CASE("the bias comes from the model gap: a correct internal model is unbiased",
          "[hand1d][wolpert]") {
  DurationExperimentConfig c = config_for(1.0);
  c.model.believed_body = c.plant.body;
  const DurationExperimentResult r = run_duration_experiment(c);
  for (const DurationBin& b : r.bins) {
    CAPTURE(b.centre_s(), b.mean_bias_m, b.variance_m2, b.count);
    CHECK(std::abs(b.mean_bias_m) < 4.0 * std::sqrt(b.variance_m2 / b.count));
  }
}

TEST_CASE("the duration experiment is deterministic for a given seed", "[hand1d][wolpert]") {
  DurationExperimentConfig c = config_for(0.8);
  c.movements = 3000;
  const DurationExperimentResult a = run_duration_experiment(c);
  const DurationExperimentResult b = run_duration_experiment(c);
  REQUIRE(a.bins.size() == b.bins.size());
  for (std::size_t i = 0; i < a.bins.size(); ++i) {
    CHECK(a.bins[i].count == b.bins[i].count);
    CHECK(a.bins[i].mean_bias_m == b.bins[i].mean_bias_m);
    CHECK(a.bins[i].variance_m2 == b.bins[i].variance_m2);
  }
  c.plant.seed += 1;
  const DurationExperimentResult other = run_duration_experiment(c);
  CHECK(other.bins[5].mean_bias_m != a.bins[5].mean_bias_m);
}

TEST_CASE("the duration bins cover zero to three seconds and count every movement",
          "[hand1d][wolpert]") {
  DurationExperimentConfig c;
  c.movements = 2400;
  const DurationExperimentResult r = run_duration_experiment(c);
  REQUIRE(r.bins.size() == 12);
  CHECK(r.bins.front().start_s == 0.0);
  CHECK(r.bins.back().end_s == 3.0);
  const std::size_t total =
      std::accumulate(r.bins.begin(), r.bins.end(), std::size_t{0},
                      [](std::size_t n, const DurationBin& b) { return n + b.count; });
  CHECK(total == 2400);
  for (const DurationBin& b : r.bins) CHECK(b.count > 100);
}

TEST_CASE("one movement reports estimated minus actual position", "[hand1d]") {
  PlantConfig plant;
  InternalModelConfig model;
  PointMassHand hand(plant);
  HandFilter filter(make_filter_model(model, plant.dt_s));
  const MovementOutcome out = run_movement(hand, filter, model, ForceProfile{}, 100, 1.0);
  CHECK(out.duration_s == Approx(1.0));
  CHECK(out.actual_position_m == hand.position());
  CHECK(out.estimated_position_m == filter.state()(kPosition));
  CHECK(out.error_m() == out.estimated_position_m - out.actual_position_m);
  CHECK_THROWS_AS(run_movement(hand, filter, model, ForceProfile{}, 0, 1.0), std::invalid_argument);
}

TEST_CASE("the duration experiment rejects invalid configurations", "[hand1d]") {
  DurationExperimentConfig c;
  c.eta = 0.0;
  CHECK_THROWS_AS(run_duration_experiment(c), std::invalid_argument);
  c = DurationExperimentConfig{};
  c.movements = 0;
  CHECK_THROWS_AS(run_duration_experiment(c), std::invalid_argument);
  c = DurationExperimentConfig{};
  c.bin_width_s = 4.0;
  CHECK_THROWS_AS(run_duration_experiment(c), std::invalid_argument);
}
