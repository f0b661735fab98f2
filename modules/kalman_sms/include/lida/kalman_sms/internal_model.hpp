#pragma once

// The Kalman SMS's internal (forward) model of the 1-D hand of worlds/hand1d: the dynamics of
// the hand's model library (lida_hand1d_model) with the agent's beliefs in place of the
// plant's parameters.

#include <lida/estimation/kalman_filter.hpp>
#include <lida/hand1d/hand_dynamics.hpp>

namespace lida::kalman_sms {

// Filter over (position, velocity) with one position measurement and one force input.
using HandFilter = estimation::KalmanFilter<2, 1, 1>;

// What the agent believes about its hand. The estimation bias comes only from the gap between
// these beliefs and the PlantConfig: the filter runs the believed dynamics on the efference
// copy of the command, and nothing is added to its estimate.
struct InternalModelConfig {
  // Believed body; a mass lower than the real one makes the forward model overestimate the
  // acceleration a command produces.
  hand1d::BodyParameters believed_body{0.7, 2.0};
  // Believed force per unit of motor command; above 1 the forward model overestimates the
  // command's effect at every speed.
  double believed_force_gain = 1.0;
  // Believed motor and sensor noise, which set Q and R (see make_filter_model).
  double believed_motor_noise_std_N = 0.05;
  double believed_sensor_noise_std_m = 0.02;
  // Uncertainty of the starting state, which the agent knows well (the hand rests where it was
  // last seen): P0 = diag(σ_p0², σ_v0²).
  double initial_position_std_m = 0.001;
  double initial_velocity_std_m_per_s = 0.001;

  // Throws std::invalid_argument on a bad body, a non-positive gain or sensor noise, or a
  // negative noise or initial spread.
  void validate() const;
};

// The filter's model at period dt:  A, B̂ = g · B from discretise(believed_body, dt),
// H = [1 0],  Q = σ̂_u² b bᵀ with b = B of the believed body (a force noise held over the step,
// as in the plant),  R = σ̂_z².
HandFilter::Model make_filter_model(const InternalModelConfig& model, double dt_s);

// P0 = diag(σ_p0², σ_v0²).
HandFilter::StateMatrix initial_covariance(const InternalModelConfig& model);

}  // namespace lida::kalman_sms
