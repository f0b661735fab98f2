#pragma once

#include <string>
#include <utility>
#include <vector>

#include <lida/eta/policy.hpp>
#include <lida/module.hpp>
#include <lida/registry.hpp>

namespace lida::eta {

// The η policy a sensory-motor system's `eta_policy` key selects, made from the registry when
// the module is configured, with its parameters from `eta_params` and the module's own η keys.
class Selection {
 public:
  // The module keys a selected policy takes when it declares a parameter of that name.
  static const std::vector<std::string>& module_keys();

  // Reads `eta_policy` and `eta_params` of `p`, makes the policy and connects it to the
  // module (its long_term_memory connection; has_feedback: whether it sees the outcomes).
  // Problems go to `diag`; the selection is then empty.
  void configure(const Params& p, ModuleContext& ctx, bool has_feedback, Diagnostics& diag);

  bool selected() const { return static_cast<bool>(policy_); }
  const std::string& name() const { return name_; }
  double eta_for_trial() const { return policy_->eta_for_trial(); }
  bool learns() const { return policy_->learns(); }
  void end_trial(double error) { policy_->end_trial(error); }
  std::vector<std::pair<std::string, double>> state() const { return policy_->state(); }
  // One number of the state, or `fallback` when the policy has none of that name.
  double state_value(const std::string& key, double fallback) const;
  // "memory_of_errors n=3 s=1 c=-1": the name and the state, for logs.
  std::string describe() const;

 private:
  std::string name_;
  Extension<Policy> policy_;
};

}  // namespace lida::eta
