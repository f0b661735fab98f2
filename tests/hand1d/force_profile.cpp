#include "force_profile.hpp"

#include <cmath>
#include <stdexcept>

namespace lida::hand1d::test {

void ForceProfile::validate() const {
  if (!std::isfinite(force_N)) {
    throw std::invalid_argument("hand1d: force.force_N must be finite");
  }
}

}  // namespace lida::hand1d::test
