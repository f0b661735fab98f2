// `demo.recent_errors`: the paper's memory of errors (Eqs. 6–7) over the last `window` errors
// only, so that η follows a change of the errors' switching rate within `window` trials:
//   n = counted errors in the window,  s = sign switches between consecutive ones,
//   η = 1 / (1 + exp(−θ (1 − 2 s/n))) + 0.5   (η = 1 while the window is empty).
// θ and error_threshold are the sensory-motor system's own keys; window comes from eta_params.
// Without a feedback channel the module shows it no errors and η stays 1.
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <lida/estimation/error_memory.hpp>
#include <lida/estimation/learning_rate.hpp>
#include <lida/eta/policy.hpp>
#include <lida/plugin.hpp>

namespace {

class RecentErrors final : public lida::eta::Policy {
 public:
  RecentErrors(std::size_t window, double theta, double threshold) : window_(window), theta_(theta), threshold_(threshold) {}

  double eta_for_trial() const override { return lida::estimation::learning_rate(n(), s(), theta_); }
  void end_trial(double error) override {
    if (!std::isfinite(error) || !(std::abs(error) > threshold_)) return;
    signs_.push_back(lida::estimation::error_sign(error));
    if (signs_.size() > window_) signs_.pop_front();
  }
  std::vector<std::pair<std::string, double>> state() const override { return {{"n", n()}, {"s", s()}}; }

 private:
  double n() const { return static_cast<double>(signs_.size()); }
  double s() const {
    double switches = 0.0;
    for (std::size_t i = 1; i < signs_.size(); ++i) switches += signs_[i] != signs_[i - 1] ? 1.0 : 0.0;
    return switches;
  }
  std::size_t window_;
  double theta_, threshold_;
  std::deque<int> signs_;
};

}  // namespace

LIDA_PLUGIN(demo_eta, registry) {
  registry.add_extension<lida::eta::Policy>(
      lida::ManifestBuilder("demo.recent_errors", lida::TypeKind::Extension,
                            "the memory of errors over the last `window` errors (demo plugin)")
          .param_int("window", 5, 1, 1000, "errors remembered", "trials")
          .param_double("theta", 6.0, 0.0, 100.0, "θ of Eq. 6")
          .param_double("error_threshold", 0.0, 0.0, 1e9, "errors at most this large are not counted"),
      [](const lida::ExtensionArgs& a) {
        return std::make_unique<RecentErrors>(static_cast<std::size_t>(a.params.get_int("window")),
                                              a.params.get_double("theta"), a.params.get_double("error_threshold"));
      });
}
