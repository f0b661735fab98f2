#include "lida/kalman_sms/internal_model.hpp"

#include <cmath>
#include <stdexcept>

namespace lida::kalman_sms {

using hand1d::DiscreteDynamics;
using hand1d::kPosition;
using hand1d::kVelocity;

void InternalModelConfig::validate() const {
  believed_body.validate();
  if (!(believed_force_gain > 0.0) || !std::isfinite(believed_force_gain)) {
    throw std::invalid_argument("hand1d: model.believed_force_gain must be finite and > 0");
  }
  if (!(believed_motor_noise_std_N >= 0.0) || !std::isfinite(believed_motor_noise_std_N)) {
    throw std::invalid_argument("hand1d: model.believed_motor_noise_std_N must be finite and >= 0");
  }
  if (!(believed_sensor_noise_std_m > 0.0) || !std::isfinite(believed_sensor_noise_std_m)) {
    throw std::invalid_argument("hand1d: model.believed_sensor_noise_std_m must be finite and > 0");
  }
  if (!(initial_position_std_m >= 0.0) || !std::isfinite(initial_position_std_m) ||
      !(initial_velocity_std_m_per_s >= 0.0) || !std::isfinite(initial_velocity_std_m_per_s)) {
    throw std::invalid_argument(
        "hand1d: model initial standard deviations must be finite and >= 0");
  }
}

HandFilter::Model make_filter_model(const InternalModelConfig& model, double dt_s) {
  model.validate();
  const DiscreteDynamics d = discretise(model.believed_body, dt_s);
  HandFilter::Model m;
  m.A = d.A;
  m.B = model.believed_force_gain * d.B;
  m.H << 1.0, 0.0;
  m.Q = model.believed_motor_noise_std_N * model.believed_motor_noise_std_N * d.B * d.B.transpose();
  m.R(0, 0) = model.believed_sensor_noise_std_m * model.believed_sensor_noise_std_m;
  return m;
}

HandFilter::StateMatrix initial_covariance(const InternalModelConfig& model) {
  HandFilter::StateMatrix P0 = HandFilter::StateMatrix::Zero();
  P0(kPosition, kPosition) = model.initial_position_std_m * model.initial_position_std_m;
  P0(kVelocity, kVelocity) =
      model.initial_velocity_std_m_per_s * model.initial_velocity_std_m_per_s;
  return P0;
}

}  // namespace lida::kalman_sms
