#include "lida/learning.hpp"

#include <sstream>

#include "lida/fields.hpp"

namespace lida {

const char* BaseLevelLearning::kDescription =
    "base-level learning: {reinforcement, excite: linear | sigmoid = linear, slope = 1, decay: linear | "
    "exponential | none = none, decay_rate = 0}; absent: no learning";

BaseLevelLearning::BaseLevelLearning() : excite_(linear_excite()), decay_(no_decay()) {}

double BaseLevelLearning::reinforce(double base, double scale) const {
  if (!enabled_) return base;
  return excite_->excite(base, reinforcement_ * scale);
}

double BaseLevelLearning::decay(double base, std::int64_t ticks) const {
  if (!enabled_) return base;
  return decay_->decay(base, ticks);
}

std::string BaseLevelLearning::describe() const {
  if (!enabled_) return "off";
  std::ostringstream os;
  os << "reinforcement " << reinforcement_ << ", excite " << excite_->describe() << ", decay " << decay_->describe();
  return os.str();
}

BaseLevelLearning BaseLevelLearning::read(const Params& params, const std::string& key, Diagnostics& diag) {
  BaseLevelLearning out;
  const YAML::Node node = params.get_yaml(key);
  if (!node.IsDefined() || node.IsNull()) return out;
  if (!node.IsMap()) {
    diag.add(params.error(key, "expected a map {reinforcement, excite, slope, decay, decay_rate}"));
    return out;
  }
  Fields f(params, node, key, diag);
  const double reinforcement = f.number("reinforcement", std::nullopt, 0.0, 1.0);
  const std::string excite = f.string("excite", std::string("linear"));
  const double slope = f.number("slope", 1.0, 0.0, 1000.0);
  const std::string decay = f.string("decay", std::string("none"));
  const double rate = f.number("decay_rate", 0.0, 0.0, 1.0);
  f.finish();
  if (!f.ok()) return out;
  try {
    out.excite_ = make_excite(excite, slope);
  } catch (const ConfigError& e) {
    f.error(node["excite"], f.child("excite"), e.what());
  }
  try {
    out.decay_ = make_decay(decay, rate);
  } catch (const ConfigError& e) {
    f.error(node["decay"], f.child("decay"), e.what());
  }
  if (!f.ok()) return BaseLevelLearning{};
  out.enabled_ = true;
  out.reinforcement_ = reinforcement;
  return out;
}

}  // namespace lida
