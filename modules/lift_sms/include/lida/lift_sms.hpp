#pragma once

// `lida.lift_sms`: the sensory-motor system of the paper's lifting agent (Dong, Franklin &
// Agrawal 2015) on the youBot arm. Its motor plans (reach, grip, lift, hold) drive the arm's
// joint servos; on every control step it estimates the gripper-tip height with the modified
// Kalman filter
//
//   x⁻ = x + u                 u = h(q_k) − h(q_{k−1}): the efference copy of the joint targets
//                                  through the internal model h (below)
//   x  = x⁻ + η K (z − x⁻)     z = the tip height of the sensed joint angles (forward kinematics)
//
// The internal (forward) model h is the agent's belief about its body and its own servos
// (internal_model: servo_dynamics, the default): the commanded tip (forward kinematics of the
// joint targets) pulls the tip through the servos' stiffness C(q)⁻¹ = (Σ_j (∂z/∂q_j)² / Kp_j)⁻¹
// and damping, against the weight of the load the agent believes it carries
// (believed_load_kg, default 0.2 kg) and the inertia of its arm and that load; the table carries
// the object until the servos pull it up with more than its weight. `quasi_static` drops the
// dynamics: the tip sags by the carried weight times C, the load handed over as the commanded
// rise takes up the sag. Neither knows the true object mass, joint friction or the arm's
// other modes, so every estimation bias comes from the gap between this model and the
// physics, never from a term added by hand. docs/modules/lift_sms.md.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <lida/estimation/kalman_filter.hpp>
#include <lida/eta/selection.hpp>
#include <lida/sensory_motor/sensory_motor_system.hpp>
#include <lida/youbot/kinematics.hpp>

namespace lida {

// The agent's model of its arm: forward kinematics, servo compliance and the believed load,
// and (internal_model: servo_dynamics) how its own servos move the tip under that load.
class ArmLiftModel {
 public:
  // servo_kd: the believed damping of each servo (N m s/rad); empty for a model without
  // dynamics (predicted_height only).
  ArmLiftModel(youbot::ArmKinematics kinematics, std::vector<double> servo_kp, double believed_load_kg,
               double gravity = 9.81, std::vector<double> servo_kd = {});

  // Height of the tip for joint angles q (forward kinematics).
  double tip_height(const std::vector<double>& q) const;
  // Vertical compliance of the tip at q: metres of sag per newton of load.
  double compliance(const std::vector<double>& q) const;
  // The believed tip height for commanded angles q during a lift that started with the
  // commanded tip at `lift_start_height` (NaN: no lift yet, nothing carried): quasi-static.
  double predicted_height(const std::vector<double>& q, double lift_start_height) const;
  // The weight (N) the model believes the arm carries at q (quasi-static).
  double carried_load(const std::vector<double>& q, double lift_start_height) const;

  // The believed motion of the arm during a lift (internal_model: servo_dynamics): joint
  // angles and rates, and whether the table still carries the object.
  struct Motion {
    std::vector<double> q, qdot;
    double rest_z = 0.0;  // the tip height at which the object rests on the table
    bool on_table = true;
    double z = 0.0;       // the tip height at q
  };
  // At the lift's start: at rest at the joint targets q (the object on the table).
  Motion begin_lift(const std::vector<double>& q) const;
  // One control step of `dt` with the servo targets q_c and velocity feed-forward q̇_c held, as
  // the world holds a command for one tick, in `substeps` semi-implicit Euler steps of
  //   M(q) q̈ = Kp (q_c − q) + Kd (q̇_c − q̇) + J_zᵀ (N − m_b g)
  // with M the body schema's mass matrix with the believed load m_b at the tip, J_z = ∂z/∂q of
  // the tip height, and N ≥ 0 the table's support, which keeps the tip from going below
  // rest_z while the object is on the table. The arm's own weight is compensated, as the
  // world's servos do; Coriolis forces are neglected (the lift is slow).
  void advance(Motion& m, const std::vector<double>& q_c, const std::vector<double>& qdot_c, double dt,
               int substeps) const;
  bool has_dynamics() const { return !kd_.empty(); }

  const youbot::ArmKinematics& kinematics() const { return kinematics_; }
  double believed_load_kg() const { return load_kg_; }

 private:
  // The tip height at q, and (once something is carried) the compliance there and the load.
  struct Load {
    double tip = 0.0;
    double compliance = 0.0;
    double carried = 0.0;
  };
  Load load(const std::vector<double>& q, double lift_start_height) const;
  double compliance_at(const std::vector<double>& q, double tip_height) const;
  std::vector<double> vertical_jacobian(const std::vector<double>& q, double tip_height) const;

  youbot::ArmKinematics kinematics_;
  std::vector<double> kp_;
  double load_kg_;
  double g_;
  std::vector<double> kd_;
};

class LiftSensoryMotorSystem final : public sms::SensoryMotorSystem {
 public:
  using Filter = estimation::KalmanFilter<1, 1, 1>;
  static Manifest manifest();
  void configure(const Params& p, Diagnostics& diag) override;
  void start() override;
  void stop() override;
  void reset() override;
  void receive_action(const Behaviour& selected) override;
  std::string summary() const override;

  double eta() const { return eta_; }
  double estimate() const { return filter_ ? filter_->state()(0) : 0.0; }
  std::int64_t lift_ticks() const { return lift_ticks_; }
  const ArmLiftModel& model() const { return *model_; }

 protected:
  void efference_copy(const SensoryFrame& frame, const sms::MotorCommands& sent) override;

 private:
  friend class ArmPlan;
  void begin_trial_estimate();
  std::vector<double> commanded_q(const sms::MotorCommands& sent) const;
  std::vector<double> sensed_q(const SensoryFrame& frame) const;
  std::vector<double> commanded_qdot(const sms::MotorCommands& sent) const;
  // The internal model's tip height after the command just sent has acted for one tick.
  double model_height(const std::vector<double>& q_cmd, const std::vector<double>& qdot_cmd);

  std::unique_ptr<ArmLiftModel> model_;
  std::optional<Filter> filter_;
  estimation::CovarianceUpdate update_ = estimation::CovarianceUpdate::kPaper;
  double q_ = 1e-4, r_ = 3e-3, p0_ = 1e-4;
  eta::Selection policy_;  // memory_of_errors keeps n, s, c in long-term memory
  double eta_ = 1.0;

  // Plan geometry (joint waypoints from inverse kinematics on the believed object pose).
  std::vector<double> q_pregrasp_, q_grasp_, q_lift_;
  std::int64_t reach_ticks_ = 120, descend_ticks_ = 60, settle_ticks_ = 15, grip_ticks_ = 45, lift_full_ticks_ = 100;

  // Channels.
  std::vector<std::size_t> pos_sensor_, pos_cmd_, vel_cmd_, mode_cmd_;
  std::size_t grip_cmd_ = 0;
  std::vector<std::size_t> finger_contact_;
  std::string tone_channel_, feedback_channel_;
  std::optional<std::size_t> tone_index_, feedback_index_;

  // Per trial.
  bool started_ = false;
  bool have_estimate_ = false;
  double model_prev_ = 0.0;      // h of the command in force during the last advance
  double model_pending_ = 0.0;   // h of the command just sent (acts in the next advance)
  bool dynamics_ = true;         // internal_model: servo_dynamics (else quasi_static)
  int model_substeps_ = 4;
  bool first_sample_r_ = true;   // initial_estimate: sample (P = R at the trial's first sample)
  double tick_s_ = 1.0 / 60.0;
  ArmLiftModel::Motion motion_;  // the believed tip motion since the lift started (servo_dynamics)
  std::vector<double> q_prev_cmd_;
  std::vector<double> plan_origin_;  // the joint targets the running plan started from
  double lift_start_height_ = std::nan("");
  std::int64_t lift_ticks_ = -1;
  std::int64_t steps_ = 0;
  std::int64_t last_frame_ = -1;
  bool tone_heard_ = false;
  double tone_estimate_ = 0.0;
  double last_tone_ = 0.0;
};

}  // namespace lida
