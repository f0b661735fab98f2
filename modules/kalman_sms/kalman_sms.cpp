#include "lida/kalman_sms.hpp"

#include <cmath>
#include <sstream>

#include <lida/plugin.hpp>

namespace lida {

Manifest KalmanSensoryMotorSystem::manifest() {
  return sms::SensoryMotorSystem::manifest_builder(
             "lida.kalman_sms",
             "Sensory-motor system whose plans estimate the hand with the modified Kalman filter (η-weighted "
             "gain) through an internal model, with η from the memory of errors.")
      .param_choice("model", "point_mass", {"point_mass"}, "the internal (forward) model: a damped point mass")
      .param_double("believed_mass", 0.7, 1e-3, 1000.0, "the mass the agent believes it moves", "kg")
      .param_double("believed_damping", 2.0, 0.0, 10000.0, "the damping the agent believes in", "N·s/m")
      .param_double("believed_force_gain", 1.0, 1e-3, 100.0, "believed force per unit of command")
      .param_double("dt", 0.01, 1e-5, 1.0, "time of one control step in the model (one agent tick)", "s")
      .param_double("motor_noise", 0.05, 0.0, 100.0, "believed force noise (sets Q)", "N")
      .param_double("sensor_noise", 0.02, 1e-9, 10.0, "believed proprioceptive noise (sets R)", "m")
      .param_double("initial_position_sd", 0.001, 0.0, 10.0, "uncertainty of the start position (P0)", "m")
      .param_double("initial_velocity_sd", 0.001, 0.0, 10.0, "uncertainty of the start velocity (P0)", "m/s")
      .param_string("input", "force", "actuator whose command is the efference copy u")
      .param_string("measurement", "position", "sensor channel measured, z")
      .param_string("feedback", "", "sensor channel that shows the true outcome after a trial (\"\": none)")
      .param_choice("covariance_update", "paper", {"paper", "joseph"},
                    "P = (1 − K) P⁻ (the paper's Eq. 5) or the Joseph form for the gain ηK")
      .param_string("eta_policy", "memory_of_errors",
                    "how η is set for a trial: a lida.eta_policy type (fixed, standard, memory_of_errors, "
                    "sign_agreement, fading_memory or a plugin's; docs/estimator.md)")
      .param_yaml("eta_params", false, "parameters of the eta_policy other than the η keys below")
      .param_double("eta", 1.0, 0.01, 10.0, "η for eta_policy: fixed")
      .param_double("theta", 6.0, 0.0, 100.0, "θ of Eq. 6")
      .param_double("error_threshold", 0.0, 0.0, 1e9, "errors at most this large are not counted", "m")
      .param_double("sign_step", 0.1, 1e-6, 1.0, "sign_agreement: change of the sensitivity per error pair")
      .param_double("forgetting", 0.9, 1e-6, 1.0, "fading_memory: discount λ of n and s per counted error")
      .param_string("autostart", "", "action whose plan starts at every trial's start (\"\": none)")
      .connection("long_term_memory", LongTermMemory::kInterface, false, false,
                  "where n, s, c live (eta_policy: memory_of_errors)")
      .build();
}

void KalmanSensoryMotorSystem::configure(const Params& p, Diagnostics& diag) {
  sms::SensoryMotorSystem::configure(p, diag);
  model_.believed_body = hand1d::BodyParameters{p.get_double("believed_mass"), p.get_double("believed_damping")};
  model_.believed_force_gain = p.get_double("believed_force_gain");
  model_.believed_motor_noise_std_N = p.get_double("motor_noise");
  model_.believed_sensor_noise_std_m = p.get_double("sensor_noise");
  model_.initial_position_std_m = p.get_double("initial_position_sd");
  model_.initial_velocity_std_m_per_s = p.get_double("initial_velocity_sd");
  dt_ = p.get_double("dt");
  update_ = p.get_string("covariance_update") == "joseph" ? estimation::CovarianceUpdate::kJoseph
                                                          : estimation::CovarianceUpdate::kPaper;
  autostart_ = p.get_string("autostart");
  input_ = p.get_string("input");
  measurement_ = p.get_string("measurement");
  feedback_ = p.get_string("feedback");
  policy_.configure(p, ctx(), !feedback_.empty(), diag);
  try {
    model_.validate();
    filter_.emplace(kalman_sms::make_filter_model(model_, dt_), update_);
  } catch (const std::exception& e) {
    diag.add(p.error("believed_mass", std::string("invalid internal model: ") + e.what()));
  }
  if (Environment* env = environment()) {
    try {
      input_index_ = env->actuator_index(input_);
    } catch (const ConfigError& e) {
      diag.add(p.error("input", e.what()));
    }
    try {
      measurement_index_ = env->sensor_index(measurement_);
      if (!feedback_.empty()) feedback_index_ = env->sensor_index(feedback_);
    } catch (const ConfigError& e) {
      diag.add(p.error(feedback_.empty() ? "measurement" : "feedback", e.what()));
    }
  }
  if (!autostart_.empty() && !templates().count(autostart_))
    diag.add(p.error("autostart", "no motor plan template named '" + autostart_ + "'"));
}

void KalmanSensoryMotorSystem::begin_estimate() {
  filter_->reset(kalman_sms::HandFilter::State::Zero(), kalman_sms::initial_covariance(model_));
  last_u_ = 0.0;
  last_frame_ = -1;
  steps_ = 0;
  // η is fixed for the whole trial (the paper, Sect. 4.2).
  eta_ = policy_.eta_for_trial();
  if (ctx().log().enabled(spdlog::level::debug)) ctx().log().debug("trial start: {} → η={:.4f}", policy_.describe(), eta_);
  ctx().emit("trial_eta", [&](Json& d) { d["eta"] = eta_; });
}

void KalmanSensoryMotorSystem::start() {
  sms::SensoryMotorSystem::start();
  begin_estimate();
  started_ = true;
  if (!autostart_.empty()) {
    Behaviour b;
    b.scheme = "autostart";
    b.action = autostart_;
    b.instantiated_tick = ctx().tick();
    receive_action(b);
  }
}

void KalmanSensoryMotorSystem::stop() {
  // The trial's end: the policy learns from the error shown by the feedback, when there is one.
  if (started_ && !feedback_.empty() && policy_.learns()) {
    const SensoryFrame& frame = sensory_memory()->latest();
    if (frame.valid()) {
      const double error = estimate() - frame.values[feedback_index_];  // positive: overestimation
      policy_.end_trial(error);
      ctx().log().info("trial end: error {:.6f} m; {}; next η={:.4f}", error, policy_.describe(), policy_.eta_for_trial());
    }
  }
  started_ = false;
  sms::SensoryMotorSystem::stop();
}

void KalmanSensoryMotorSystem::reset() {
  sms::SensoryMotorSystem::reset();
  started_ = false;
}

void KalmanSensoryMotorSystem::efference_copy(const SensoryFrame& frame, const sms::MotorCommands& sent) {
  // Predict with the command that acted since the last step, then correct with the
  // proprioceptive sample if sensory memory holds a new one.
  kalman_sms::HandFilter::Input u;
  u << last_u_;
  filter_->predict(u);
  double z = std::nan("");
  if (frame.valid() && frame.tick != last_frame_) {
    z = frame.values[measurement_index_];
    kalman_sms::HandFilter::Measurement zm;
    zm << z;
    filter_->correct(zm, eta_);
    last_frame_ = frame.tick;
  }
  if (sent.size() > input_index_ && sent.is_set(input_index_)) last_u_ = sent.value(input_index_);
  ++steps_;
  const auto& x = filter_->state();
  if (ctx().log().enabled(spdlog::level::debug))
    ctx().log().debug("MKF step {}: x⁻={:.6f} z={:.6f} K={:.5f} η={:.4f} x={:.6f}", steps_, filter_->predicted_state()(0),
                      z, filter_->gain()(0, 0), eta_, x(0));
  ctx().emit("estimate", [&](Json& d) {
    d[measurement_] = x(0);
    d["velocity"] = x(1);
    d["eta"] = eta_;
    d["gain"] = filter_->gain()(0, 0);
  });
}

std::string KalmanSensoryMotorSystem::summary() const {
  std::ostringstream os;
  os << sms::SensoryMotorSystem::summary() << " | MKF: η=" << eta_ << " estimate " << measurement_ << "="
     << filter_->state()(0) << " after " << steps_ << " steps";
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(kalman_sms, registry) {
  registry.add_module(lida::KalmanSensoryMotorSystem::manifest(), [] { return std::make_unique<lida::KalmanSensoryMotorSystem>(); });
}
