// The Kalman SMS's internal model of the 1-D hand: the filter's A, B, H, Q, R and P0 from the
// believed body, force gain and noises.
#include <lida/hand1d/hand_dynamics.hpp>
#include <lida/kalman_sms/internal_model.hpp>

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace lida::hand1d;
using namespace lida::kalman_sms;

TEST_CASE("the internal model uses the believed body, gain and noises", "[kalman_sms]") {
  InternalModelConfig model;
  model.believed_body = {0.7, 2.0};
  model.believed_force_gain = 1.2;
  model.believed_motor_noise_std_N = 0.1;
  model.believed_sensor_noise_std_m = 0.03;
  const HandFilter::Model m = make_filter_model(model, 0.01);
  const DiscreteDynamics d = discretise(model.believed_body, 0.01);
  CHECK(m.A == d.A);
  CHECK(m.B.isApprox(1.2 * d.B, 1e-15));
  CHECK(m.H(0, kPosition) == 1.0);
  CHECK(m.H(0, kVelocity) == 0.0);
  CHECK(m.Q.isApprox(0.01 * d.B * d.B.transpose(), 1e-15));
  CHECK(m.R(0, 0) == Approx(0.0009));
  const HandFilter::StateMatrix P0 = initial_covariance(model);
  CHECK(P0(0, 0) == Approx(1e-6));
  CHECK(P0(0, 1) == 0.0);
  model.believed_sensor_noise_std_m = 0.0;
  CHECK_THROWS_AS(make_filter_model(model, 0.01), std::invalid_argument);
}
