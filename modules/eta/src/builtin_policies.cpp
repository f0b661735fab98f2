// The built-in η policies, registered once for every sensory-motor system that selects one.
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <lida/estimation/error_memory.hpp>
#include <lida/estimation/fading_memory_policy.hpp>
#include <lida/estimation/learning_rate.hpp>
#include <lida/estimation/sign_agreement_policy.hpp>
#include <lida/eta/policy.hpp>
#include <lida/plugin.hpp>

namespace lida::eta {
namespace {

ManifestBuilder policy(const char* name, const char* doc) { return ManifestBuilder(name, TypeKind::Extension, doc); }

// η held at the parameter eta.
class FixedPolicy final : public Policy {
 public:
  explicit FixedPolicy(double eta) : eta_(eta) {}
  double eta_for_trial() const override { return eta_; }
  void end_trial(double) override {}
  bool learns() const override { return false; }

 private:
  double eta_;
};

// η ≡ 1: the standard Kalman filter.
class StandardPolicy final : public Policy {
 public:
  double eta_for_trial() const override { return 1.0; }
  void end_trial(double) override {}
  bool learns() const override { return false; }
};

// The paper's memory of errors (Eqs. 6–7) with n, s, c kept in long-term memory, where they
// persist across the trials of a sequence: read when a trial starts, updated when it ends.
class LongTermMemoryOfErrors final : public Policy {
 public:
  LongTermMemoryOfErrors(double theta, double threshold) : theta_(theta), threshold_(threshold) {}
  void connect(const PolicyContext& ctx) override {
    ltm_ = ctx.long_term_memory;
    if (ltm_ == nullptr)
      ctx.diag.add(ctx.module_params.error("eta_policy", "memory_of_errors needs the long_term_memory connection (n, s, c live there)"));
  }
  double eta_for_trial() const override {
    const auto m = estimation::ErrorCounts::read(*ltm_);
    return estimation::learning_rate(m.n, m.s, theta_);
  }
  void end_trial(double error) override {
    auto m = estimation::ErrorCounts::read(*ltm_);
    if (m.record(error, threshold_)) m.write(*ltm_);
  }
  std::vector<std::pair<std::string, double>> state() const override {
    const auto m = estimation::ErrorCounts::read(*ltm_);
    return {{"n", m.n}, {"s", m.s}, {"c", m.c}};
  }

 private:
  double theta_, threshold_;
  LongTermMemory* ltm_ = nullptr;
};

// A policy of the estimation library that keeps its state itself, for the agent's lifetime
// (one agent per sequence in experiments): it learns only from the errors the module shows it.
template <class P>
class OwnStatePolicy final : public Policy {
 public:
  explicit OwnStatePolicy(P policy) : policy_(std::move(policy)) {}
  void connect(const PolicyContext& ctx) override {
    if (!ctx.has_feedback)
      ctx.diag.add(ctx.module_params.error("feedback", ctx.policy + " learns from the error after each trial: name the feedback channel"));
  }
  double eta_for_trial() const override { return policy_.eta_for_trial(); }
  void end_trial(double error) override { policy_.end_trial(error); }
  std::vector<std::pair<std::string, double>> state() const override {
    if constexpr (std::is_same_v<P, estimation::SignAgreementPolicy>) {
      return {{"w", policy_.sensitivity()}};
    } else {
      return {{"n", policy_.discounted_errors()}, {"s", policy_.discounted_switches()},
              {"c", static_cast<double>(policy_.current_type())}};
    }
  }

 private:
  P policy_;
};

}  // namespace
}  // namespace lida::eta

LIDA_PLUGIN(eta, registry) {
  using namespace lida;
  using eta::Policy;
  const auto theta = [](ManifestBuilder& b) -> ManifestBuilder& {
    return b.param_double("theta", estimation::kDefaultTheta, 0.0, 100.0, "θ of Eq. 6")
        .param_double("error_threshold", 0.0, 0.0, 1e9, "errors at most this large are not counted");
  };
  registry.add_extension<Policy>(
      eta::policy("fixed", "η held at `eta` for every trial").param_double("eta", 1.0, 0.01, 10.0, "η of every trial"),
      [](const ExtensionArgs& a) { return std::make_unique<eta::FixedPolicy>(a.params.get_double("eta")); });
  registry.add_extension<Policy>(eta::policy("standard", "η = 1: the standard Kalman filter, whatever the errors"),
                                 [](const ExtensionArgs&) { return std::make_unique<eta::StandardPolicy>(); });
  {
    ManifestBuilder b = eta::policy("memory_of_errors",
                                    "η = 1 / (1 + exp(−θ (1 − 2 s/n))) + 0.5 from the memory of errors n, s, c in "
                                    "long-term memory (Eqs. 6–7; the long_term_memory connection)");
    registry.add_extension<Policy>(theta(b), [](const ExtensionArgs& a) {
      return std::make_unique<eta::LongTermMemoryOfErrors>(a.params.get_double("theta"), a.params.get_double("error_threshold"));
    });
  }
  {
    ManifestBuilder b = eta::policy("sign_agreement",
                                    "error sensitivity w from the sign agreement of consecutive errors, "
                                    "η = 1 / (1 + exp(−θ w)) + 0.5 (needs the feedback channel)");
    b.param_double("sign_step", 0.1, 1e-6, 1.0, "change of the sensitivity per error pair");
    registry.add_extension<Policy>(theta(b), [](const ExtensionArgs& a) {
      estimation::SignAgreementConfig c;
      c.step = a.params.get_double("sign_step");
      c.theta = a.params.get_double("theta");
      c.error_threshold = a.params.get_double("error_threshold");
      return std::make_unique<eta::OwnStatePolicy<estimation::SignAgreementPolicy>>(estimation::SignAgreementPolicy(c));
    });
  }
  {
    ManifestBuilder b = eta::policy("fading_memory",
                                    "memory of errors whose counts n, s fade by λ per counted error, kept by the "
                                    "module (needs the feedback channel)");
    b.param_double("forgetting", 0.9, 1e-6, 1.0, "discount λ of n and s per counted error");
    registry.add_extension<Policy>(theta(b), [](const ExtensionArgs& a) {
      estimation::FadingMemoryConfig c;
      c.forgetting = a.params.get_double("forgetting");
      c.theta = a.params.get_double("theta");
      c.error_threshold = a.params.get_double("error_threshold");
      return std::make_unique<eta::OwnStatePolicy<estimation::FadingMemoryPolicy>>(estimation::FadingMemoryPolicy(c));
    });
  }
}
