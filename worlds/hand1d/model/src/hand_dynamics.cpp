#include <lida/hand1d/hand_dynamics.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lida::hand1d {

void BodyParameters::validate() const {
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) {
    throw std::invalid_argument("hand1d: body.mass_kg must be finite and > 0");
  }
  if (!(damping_Ns_per_m >= 0.0) || !std::isfinite(damping_Ns_per_m)) {
    throw std::invalid_argument("hand1d: body.damping_Ns_per_m must be finite and >= 0");
  }
}

double BodyParameters::time_constant_s() const {
  return damping_Ns_per_m > 0.0 ? mass_kg / damping_Ns_per_m
                                : std::numeric_limits<double>::infinity();
}

DiscreteDynamics discretise(const BodyParameters& body, double dt_s) {
  body.validate();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("hand1d: dt_s must be finite and > 0");
  }
  const double m = body.mass_kg;
  const double b = body.damping_Ns_per_m;
  const double r = b * dt_s / m;  // dt / τ
  DiscreteDynamics d;
  if (r < 1e-6) {
    // Taylor expansion in r of the formulas below; the exact ones lose all digits to
    // cancellation as b → 0.
    d.A << 1.0, dt_s * (1.0 - r / 2.0), 0.0, 1.0 - r;
    d.B << dt_s * dt_s / (2.0 * m) * (1.0 - r / 3.0), dt_s / m * (1.0 - r / 2.0);
    return d;
  }
  // 1 − a = −expm1(−r) keeps full precision for small r.
  const double one_minus_a = -std::expm1(-r);
  const double tau = m / b;
  d.A << 1.0, tau * one_minus_a, 0.0, 1.0 - one_minus_a;
  d.B << (dt_s - tau * one_minus_a) / b, one_minus_a / b;
  return d;
}

}  // namespace lida::hand1d
