#pragma once

// Base-level learning, as LIDA's learnables have it: an element (a PAM node, an attention
// codelet, a scheme) has a base-level activation, the long-term part of its activation,
// which a learning signal reinforces through an excite strategy and which decays through a
// decay strategy as ticks pass. The modules that learn read one `learning` map in their
// parameters, the same in each:
//
//   learning:
//     reinforcement: 0.1   # amount given to the excite strategy per learning event
//     excite: linear       # linear (b + amount, clamped to [0, 1]) | sigmoid
//     slope: 1.0           # the sigmoid's slope (sigmoid only)
//     decay: linear        # linear | exponential | none: how the base level falls per tick
//     decay_rate: 0.0      # per tick
//
// An absent map means no learning: the base level stays as configured. The sigmoid excite
// cannot start from 0 (0 is taken as 1e-12, σ⁻¹ = −27.6): give an element that learns by it a
// base level above 0.
//
// A module learns only from the signal it is connected to (the global workspace's listeners,
// or action selection's): with a `learning` map but no such connection, the base levels only
// decay. lida-cpp does not check that wiring yet.

#include <cstdint>
#include <memory>
#include <string>

#include "lida/activation.hpp"
#include "lida/error.hpp"
#include "lida/params.hpp"

namespace lida {

class BaseLevelLearning {
 public:
  BaseLevelLearning();  // disabled: reinforce() and decay() leave the base level as it is

  bool enabled() const { return enabled_; }
  double reinforcement() const { return reinforcement_; }
  // The base level after one learning event of strength `scale` (1 for a whole event):
  // excite(base, reinforcement × scale). Unchanged when disabled.
  double reinforce(double base, double scale = 1.0) const;
  // The base level after `ticks` ticks of decay. Unchanged when disabled.
  double decay(double base, std::int64_t ticks) const;
  // "off", or e.g. "reinforcement 0.1, excite linear, decay exponential(0.001)".
  std::string describe() const;

  // Reads the map `key` of a module's parameters (declared with param_yaml(key, false, …));
  // absent or null gives a disabled learning. Problems go into `diag`, located.
  static BaseLevelLearning read(const Params& params, const std::string& key, Diagnostics& diag);
  // The text for the parameter's manifest entry.
  static const char* kDescription;

 private:
  bool enabled_ = false;
  double reinforcement_ = 0.0;
  std::shared_ptr<const ExciteStrategy> excite_;
  std::shared_ptr<const DecayStrategy> decay_;
};

}  // namespace lida
