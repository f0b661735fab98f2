#pragma once

#include <memory>
#include <optional>

#include <lida/estimation/estimation.hpp>
#include <lida/eta/selection.hpp>
#include <lida/kalman_sms/internal_model.hpp>
#include <lida/sensory_motor/sensory_motor_system.hpp>

namespace lida {

// `lida.kalman_sms`: the sensory-motor system of Dong, Franklin & Agrawal (2015). Its motor
// plans run as in `lida.sensory_motor_system`; in addition, on every control step it
// estimates the hand with the modified Kalman filter:
//
//   x⁻ = A x + B u          u: the efference copy of the last command sent
//   x  = x⁻ + η K (z − H x⁻)  z: proprioception from sensory memory, when a new frame came
//
// through an internal (forward) model built from the agent's beliefs about its body
// (believed mass and damping), which is a model, not a copy of the plant: any estimation
// bias comes from the gap between belief and world. η is fixed for a trial: read at the
// trial's start from the η policy the agent file selects (a `lida.eta_policy` extension:
// fixed; standard; memory_of_errors with n, s, c read from long-term memory; the alternatives
// sign_agreement and fading_memory of the estimator library; or a plugin's, see
// lida/eta/policy.hpp), which learns at the trial's end from the error between the estimate
// and the feedback channel, when one is configured.
class KalmanSensoryMotorSystem final : public sms::SensoryMotorSystem {
 public:
  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  void stop() override;
  void reset() override;
  std::string summary() const override;

  double eta() const { return eta_; }
  const kalman_sms::HandFilter& filter() const { return *filter_; }
  // The latest estimate of the measured quantity (position).
  double estimate() const { return filter_->state()(0); }

 protected:
  void efference_copy(const SensoryFrame& frame, const sms::MotorCommands& sent) override;

 private:
  void begin_estimate();
  kalman_sms::InternalModelConfig model_;
  double dt_ = 0.01;
  std::optional<kalman_sms::HandFilter> filter_;
  estimation::CovarianceUpdate update_ = estimation::CovarianceUpdate::kPaper;
  std::string input_, measurement_, feedback_, autostart_;
  std::size_t input_index_ = 0, measurement_index_ = 0, feedback_index_ = 0;
  double eta_ = 1.0, last_u_ = 0.0;
  std::int64_t last_frame_ = -1, steps_ = 0;
  // Its state (sign_agreement, fading_memory) survives trial resets, for the agent's lifetime
  // (one agent per sequence in experiments); memory_of_errors keeps n, s, c in long-term memory.
  eta::Selection policy_;
  bool started_ = false;
};

}  // namespace lida
