#pragma once

#include <Eigen/Core>

namespace lida::hand1d {

// State of the hand: (position [m], velocity [m/s]).
using State = Eigen::Vector2d;
enum StateIndex : int { kPosition = 0, kVelocity = 1 };

// Damped point mass driven by a force:  m ẍ = u − b ẋ.
struct BodyParameters {
  double mass_kg = 1.0;
  double damping_Ns_per_m = 2.0;

  // Throws std::invalid_argument unless mass > 0 and damping >= 0 (both finite).
  void validate() const;
  // m / b: how long the velocity takes to settle after a change of force [s].
  double time_constant_s() const;
};

// x[k+1] = A x[k] + B u[k] for a force u held constant over each step of length dt.
struct DiscreteDynamics {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;
};

// Exact zero-order-hold discretisation of ẋ = F x + G u, F = [0 1; 0 −b/m], G = [0; 1/m].
// With a = exp(−b dt / m) and τ = m / b:
//   A = [1  τ(1 − a); 0  a],   B = [(dt − τ(1 − a)) / b;  (1 − a) / b],
// and, for b → 0, A = [1 dt; 0 1], B = [dt²/(2m); dt/m]. Being exact, the scheme is stable for
// every dt and needs no step-size limit; dt only sets how often the hand is sensed.
DiscreteDynamics discretise(const BodyParameters& body, double dt_s);

}  // namespace lida::hand1d
