#include <lida/hand1d/point_mass_hand.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace lida::hand1d;

namespace {
std::vector<double> sensed_positions(const PlantConfig& config, int steps) {
  PointMassHand hand(config);
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) {
    hand.step(0.3);
    out.push_back(hand.sense_position());
  }
  return out;
}
}  // namespace

TEST_CASE("without noise the plant follows its discrete dynamics exactly", "[hand1d]") {
  PlantConfig config;
  config.motor_noise_std_N = 0.0;
  config.sensor_noise_std_m = 0.0;
  PointMassHand hand(config);
  const DiscreteDynamics d = discretise(config.body, config.dt_s);
  State x = State::Zero();
  for (int k = 0; k < 100; ++k) {
    hand.step(0.3);
    x = d.A * x + d.B * 0.3;
    REQUIRE(hand.state() == x);
    REQUIRE(hand.sense_position() == x(kPosition));
  }
  CHECK(hand.time_s() == Approx(1.0));
  hand.reset();
  CHECK(hand.state() == State::Zero());
  CHECK(hand.time_s() == 0.0);
}

TEST_CASE("the proprioceptive noise has the configured spread", "[hand1d]") {
  PlantConfig config;
  config.sensor_noise_std_m = 0.02;
  PointMassHand hand(config);
  double sum = 0.0, sum2 = 0.0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    const double e = hand.sense_position() - hand.position();
    sum += e;
    sum2 += e * e;
  }
  CHECK(std::abs(sum / n) < 4.0 * 0.02 / std::sqrt(n));
  CHECK(std::sqrt(sum2 / n) == Approx(0.02).epsilon(0.02));
}

TEST_CASE("the same seed gives the same noise and another seed different noise", "[hand1d]") {
  PlantConfig config;
  config.seed = 123;
  const auto a = sensed_positions(config, 200);
  CHECK(a == sensed_positions(config, 200));
  config.seed = 124;
  CHECK(a != sensed_positions(config, 200));
}

TEST_CASE("the plant rejects invalid configurations", "[hand1d]") {
  PlantConfig config;
  config.dt_s = -0.01;
  CHECK_THROWS_AS(PointMassHand(config), std::invalid_argument);
  config = PlantConfig{};
  config.sensor_noise_std_m = -1.0;
  CHECK_THROWS_AS(PointMassHand(config), std::invalid_argument);
}
