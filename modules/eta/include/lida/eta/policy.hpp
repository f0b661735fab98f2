#pragma once

// The η policy of an estimating sensory-motor system (lida.kalman_sms, lida.lift_sms): how
// the learning rate η of the modified Kalman filter is set, trial by trial. Policies are
// registered as extensions of the interface "lida.eta_policy" (built-in ones by this
// library, others by plugins with LIDA_PLUGIN) and an agent file selects one by name:
//
//   params: {eta_policy: memory_of_errors, theta: 6.0}
//   params: {eta_policy: my_policy, eta_params: {gain: 0.5}}
//
// A policy's parameters come from `eta_params`, except those named like one of the module's
// own η keys (eta, theta, error_threshold, sign_step, forgetting; Selection::module_keys), which
// take the module's value where it has the key (docs/writing_a_module.md, "An η policy of
// your own").

#include <string>
#include <utility>
#include <vector>

#include <lida/cognition.hpp>
#include <lida/error.hpp>
#include <lida/params.hpp>

namespace lida::eta {

// What a policy may use of the module that owns it, once, when the module is configured.
struct PolicyContext {
  const std::string& policy;                   // the name the agent file selected
  LongTermMemory* long_term_memory = nullptr;  // the module's long_term_memory connection
  bool has_feedback = false;                   // the module sees each trial's actual outcome
  const Params& module_params;                 // to point problems at the module's keys
  Diagnostics& diag;
};

// Protocol: eta_for_trial() is read when a trial starts and held for the whole trial;
// end_trial(error) is called when the trial ends and the module has seen its actual outcome,
// with error = estimated − actual (positive: overestimation).
class Policy {
 public:
  static constexpr const char* kExtensionInterface = "lida.eta_policy";
  virtual ~Policy() = default;

  // Checks that the module gives what the policy needs, reporting problems into ctx.diag
  // (e.g. ctx.module_params.error("feedback", ...)), and keeps what it uses.
  virtual void connect(const PolicyContext& ctx) { (void)ctx; }
  virtual double eta_for_trial() const = 0;
  virtual void end_trial(double error) = 0;
  // Whether end_trial() can change η (false for a constant η: the module then skips it).
  virtual bool learns() const { return true; }
  // The policy's state as named numbers, for logs and events (the memory of errors: n, s, c).
  virtual std::vector<std::pair<std::string, double>> state() const { return {}; }
};

}  // namespace lida::eta
