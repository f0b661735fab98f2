#pragma once

namespace lida::hand1d::test {

// The motor command of a movement that goes on until a stop signal: a constant force, which
// brings the damped mass to the cruising speed force / b within a few m / b and holds it there.
struct ForceProfile {
  double force_N = 0.3;

  // Throws std::invalid_argument unless the force is finite.
  void validate() const;
  // Command at time t since the movement started [N].
  double operator()(double /*t_s*/) const { return force_N; }
};

}  // namespace lida::hand1d::test
