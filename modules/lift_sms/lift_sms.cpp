#include "lida/lift_sms.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <lida/bundled_files.hpp>
#include <lida/plugin.hpp>
#include <lida/youbot/body_schema.hpp>
#include <lida/youbot/probe_plan.hpp>
#include <lida/youbot/urdf_lookup.hpp>

namespace lida {

// ---------------------------------------------------------------------------------------------
// The internal model

ArmLiftModel::ArmLiftModel(youbot::ArmKinematics kinematics, std::vector<double> servo_kp, double believed_load_kg,
                           double gravity, std::vector<double> servo_kd)
    : kinematics_(std::move(kinematics)),
      kp_(std::move(servo_kp)),
      load_kg_(believed_load_kg),
      g_(gravity),
      kd_(std::move(servo_kd)) {
  if (static_cast<int>(kp_.size()) != kinematics_.num_arm_joints())
    throw std::invalid_argument("servo_kp needs one stiffness per arm joint (" +
                                std::to_string(kinematics_.num_arm_joints()) + "), got " + std::to_string(kp_.size()));
  for (double k : kp_)
    if (!(k > 0.0) || !std::isfinite(k)) throw std::invalid_argument("servo_kp: every stiffness must be > 0");
  if (!kd_.empty() && kd_.size() != kp_.size())
    throw std::invalid_argument("servo_kd needs one damping per arm joint (" + std::to_string(kp_.size()) + "), got " +
                                std::to_string(kd_.size()));
  for (double k : kd_)
    if (!(k > 0.0) || !std::isfinite(k)) throw std::invalid_argument("servo_kd: every damping must be > 0");
}

double ArmLiftModel::tip_height(const std::vector<double>& q) const { return kinematics_.tip_pose(q).translation().z(); }

double ArmLiftModel::compliance(const std::vector<double>& q) const { return compliance_at(q, tip_height(q)); }

std::vector<double> ArmLiftModel::vertical_jacobian(const std::vector<double>& q, double z0) const {
  constexpr double kStep = 1e-6;
  std::vector<double> jz(q.size());
  std::vector<double> qq = q;
  for (std::size_t j = 0; j < q.size(); ++j) {
    qq[j] = q[j] + kStep;
    jz[j] = (tip_height(qq) - z0) / kStep;
    qq[j] = q[j];
  }
  return jz;
}

double ArmLiftModel::compliance_at(const std::vector<double>& q, double z0) const {
  // Δz = Σ_j J_zj Δq_j and Δq_j = J_zj F / Kp_j for a vertical force F at the tip.
  const std::vector<double> jz = vertical_jacobian(q, z0);
  double c = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j) c += jz[j] * jz[j] / kp_[j];
  return c;
}

ArmLiftModel::Motion ArmLiftModel::begin_lift(const std::vector<double>& q) const {
  Motion m;
  m.q = q;
  m.qdot.assign(q.size(), 0.0);
  m.z = tip_height(q);
  m.rest_z = m.z;
  return m;
}

void ArmLiftModel::advance(Motion& m, const std::vector<double>& q_c, const std::vector<double>& qdot_c, double dt,
                           int substeps) const {
  if (kd_.empty()) throw std::logic_error("ArmLiftModel::advance: the model has no servo_kd");
  const youbot::ArmModel& body = kinematics_.model();
  const std::vector<int>& dofs = kinematics_.arm_dofs();
  const std::size_t n = m.q.size();
  const double weight = load_kg_ * g_;
  const double h = dt / static_cast<double>(std::max(1, substeps));
  // The mass matrix and the tip's vertical Jacobian change little within a tick: taken once.
  const std::vector<Eigen::Isometry3d> poses = body.link_poses(kinematics_.base(), kinematics_.full_q(m.q));
  const Eigen::Vector3d tip = kinematics_.tip_pose(m.q).translation();
  const Eigen::MatrixXd full = body.mass_matrix(poses, kinematics_.tip_link(), load_kg_, tip);
  Eigen::MatrixXd mass(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) mass(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = full(dofs[i], dofs[j]);
  // ∂z_tip/∂q_j from the joint axes: (a_j × (tip − p_j))_z for a revolute joint, a_j,z for a
  // prismatic one.
  Eigen::VectorXd jz(static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const youbot::JointSpec& joint = body.dof_joint(dofs[j]);
    const Eigen::Isometry3d& child = poses[static_cast<std::size_t>(joint.child_link)];
    const Eigen::Vector3d axis = child.linear() * joint.axis;
    jz[static_cast<Eigen::Index>(j)] =
        joint.type == youbot::JointType::Prismatic ? axis.z() : axis.cross(tip - child.translation()).z();
  }
  const Eigen::LDLT<Eigen::MatrixXd> solver(mass);
  const Eigen::VectorXd minv_jz = solver.solve(jz);
  const double jz_minv_jz = jz.dot(minv_jz);
  Eigen::VectorXd tau(static_cast<Eigen::Index>(n));
  for (int step = 0; step < std::max(1, substeps); ++step) {
    for (std::size_t j = 0; j < n; ++j)
      tau[static_cast<Eigen::Index>(j)] = kp_[j] * (q_c[j] - m.q[j]) + kd_[j] * (qdot_c[j] - m.qdot[j]) -
                                       jz[static_cast<Eigen::Index>(j)] * weight;
    Eigen::VectorXd qdot = Eigen::Map<const Eigen::VectorXd>(m.qdot.data(), static_cast<Eigen::Index>(n)) + h * solver.solve(tau);
    const double rate = jz.dot(qdot);
    const bool touching = m.z <= m.rest_z + 1e-9;
    if (touching && rate < 0.0 && jz_minv_jz > 0.0) {
      // The table pushes up just enough that the tip does not go down: N h = −rate / (J_z M⁻¹ J_zᵀ).
      qdot -= minv_jz * (rate / jz_minv_jz);
      m.on_table = true;
    } else if (rate > 0.0) {
      m.on_table = false;
    }
    for (std::size_t j = 0; j < n; ++j) {
      m.qdot[j] = qdot[static_cast<Eigen::Index>(j)];
      m.q[j] += h * m.qdot[j];
    }
    m.z += h * jz.dot(qdot);
  }
  m.z = tip_height(m.q);
  if (m.z < m.rest_z) m.z = m.rest_z;
}

ArmLiftModel::Load ArmLiftModel::load(const std::vector<double>& q, double lift_start_height) const {
  Load out;
  out.tip = tip_height(q);
  if (std::isnan(lift_start_height)) return out;
  const double rise = out.tip - lift_start_height;
  if (rise <= 0.0) return out;
  out.compliance = compliance_at(q, out.tip);
  const double weight = load_kg_ * g_;
  out.carried = out.compliance > 0.0 ? std::min(weight, rise / out.compliance) : weight;
  return out;
}

double ArmLiftModel::carried_load(const std::vector<double>& q, double lift_start_height) const {
  return load(q, lift_start_height).carried;
}

double ArmLiftModel::predicted_height(const std::vector<double>& q, double lift_start_height) const {
  const Load l = load(q, lift_start_height);
  return l.tip - l.carried * l.compliance;
}

// ---------------------------------------------------------------------------------------------
// Motor plans: joint-space trajectories for the position servos, each a small state machine;
// the lift has a guard layer above it that suppresses the rise when the grip is lost.

class ArmPlan final : public sms::MotorPlan {
  using MotorCommands = sms::MotorCommands;
 public:
  enum class Kind { Reach, Grip, Lift, Hold };
  ArmPlan(LiftSensoryMotorSystem& sms, Kind kind, double tick_s) : sms_(sms), kind_(kind), tick_s_(tick_s) {}

  void step(const SensoryFrame& frame, MotorCommands& out) override {
    if (first_) {
      first_ = false;
      from_ = sms_.commanded_q(sms_.held_commands());
      if (from_.empty()) {
        // The trial's first plan starts where proprioception puts the arm, or at the grasp
        // pose when the arm is there (a trial that starts gripping the object).
        from_ = frame.valid() ? sms_.sensed_q(frame) : sms_.q_grasp_;
        bool at_grasp = true;
        for (std::size_t j = 0; j < from_.size(); ++j)
          at_grasp = at_grasp && std::abs(from_[j] - sms_.q_grasp_[j]) <= kAlignTolerance;
        if (at_grasp) from_ = sms_.q_grasp_;
      }
      sms_.plan_origin_ = from_;
      state_ = kind_ == Kind::Reach ? "approach" : kind_ == Kind::Grip ? "closing" : kind_ == Kind::Lift ? "rise" : "hold";
    }
    ++k_;
    switch (kind_) {
      case Kind::Reach: reach(out); break;
      case Kind::Grip: grip(frame, out); break;
      case Kind::Lift: lift(frame, out); break;
      case Kind::Hold:
        send(out, from_, nullptr, 1.0);
        done_ = true;
        break;
    }
  }
  bool done() const override { return done_; }
  std::string describe() const override {
    return std::string(kind_name()) + ": " + state_ + (guard_ ? " (guard: grip lost)" : "") + " after " + std::to_string(k_) + " steps";
  }
  std::vector<std::pair<std::string, std::string>> layer_states() const override {
    if (kind_ == Kind::Lift) return {{"rise", state_}, {"guard", guard_ ? "lost" : "check"}};
    return {{kind_name(), state_}};
  }

 private:
  const char* kind_name() const {
    return kind_ == Kind::Reach ? "reach" : kind_ == Kind::Grip ? "grip" : kind_ == Kind::Lift ? "lift" : "hold";
  }
  void send(MotorCommands& out, const std::vector<double>& q, const std::vector<double>* qdot, double grip) const {
    for (std::size_t j = 0; j < q.size(); ++j) {
      out.set(sms_.mode_cmd_[j], 0.0);
      out.set(sms_.pos_cmd_[j], q[j]);
      out.set(sms_.vel_cmd_[j], qdot != nullptr ? (*qdot)[j] : 0.0);
    }
    out.set(sms_.grip_cmd_, grip);
  }
  // Minimum-jerk blend from a to b over n ticks, at step i (1-based), with its rate.
  void blend(const std::vector<double>& a, const std::vector<double>& b, std::int64_t i, std::int64_t n,
             MotorCommands& out, double grip) const {
    const double tau = std::min(1.0, static_cast<double>(i) / static_cast<double>(n));
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / (static_cast<double>(n) * tick_s_);
    std::vector<double> q(a.size()), qd(a.size());
    for (std::size_t j = 0; j < a.size(); ++j) {
      q[j] = a[j] + (b[j] - a[j]) * s;
      qd[j] = (b[j] - a[j]) * ds;
    }
    send(out, q, &qd, grip);
  }
  void reach(MotorCommands& out) {
    const auto r = sms_.reach_ticks_, d = sms_.descend_ticks_, w = sms_.settle_ticks_;
    if (k_ <= r) {
      blend(from_, sms_.q_pregrasp_, k_, r, out, 0.0);
    } else if (k_ <= r + d) {
      state_ = "descend";
      blend(sms_.q_pregrasp_, sms_.q_grasp_, k_ - r, d, out, 0.0);
    } else {
      state_ = "settle";
      send(out, sms_.q_grasp_, nullptr, 0.0);
      if (k_ >= r + d + w) {
        state_ = "at object";
        done_ = true;
      }
    }
  }
  bool gripped(const SensoryFrame& frame) const {
    if (!frame.valid()) return false;
    for (std::size_t f : sms_.finger_contact_)
      if (!(frame.values[f] > 0.5)) return false;
    return true;
  }
  void grip(const SensoryFrame& frame, MotorCommands& out) {
    // Align (open, at the grasp pose) until proprioception says the hand is there, then close.
    if (state_ == "closing" && k_ == 1) state_ = "align";
    if (state_ == "align") {
      double worst = 0.0;
      if (frame.valid()) {
        const std::vector<double> q = sms_.sensed_q(frame);
        for (std::size_t j = 0; j < q.size(); ++j) worst = std::max(worst, std::abs(q[j] - sms_.q_grasp_[j]));
      }
      if ((frame.valid() && worst <= kAlignTolerance) || k_ > sms_.grip_ticks_ / 2) {
        state_ = "closing";
      } else {
        send(out, sms_.q_grasp_, nullptr, 0.0);
        return;
      }
    }
    send(out, sms_.q_grasp_, nullptr, 1.0);
    held_ = gripped(frame) ? held_ + 1 : 0;
    if (held_ >= 3) {
      state_ = "held";
      done_ = true;
    } else if (k_ >= sms_.grip_ticks_) {
      state_ = "missed";
      done_ = true;
    }
  }
  void lift(const SensoryFrame& frame, MotorCommands& out) {
    // Guard (top layer): once the fingers lose the object, suppress the rise and hold.
    lost_ = gripped(frame) ? 0 : lost_ + 1;
    if (!guard_ && k_ > 1 && lost_ >= 3) {
      guard_ = true;
      hold_q_ = last_q_;
    }
    if (guard_) {
      state_ = "suppressed";
      send(out, hold_q_, nullptr, 1.0);
      return;
    }
    // Rise (bottom layer): constant joint speeds from the start towards the lift pose.
    const double n = static_cast<double>(sms_.lift_full_ticks_);
    const double s = std::min(1.0, static_cast<double>(k_) / n);
    std::vector<double> q(from_.size()), qd(from_.size());
    for (std::size_t j = 0; j < from_.size(); ++j) {
      q[j] = from_[j] + (sms_.q_lift_[j] - from_[j]) * s;
      qd[j] = s < 1.0 ? (sms_.q_lift_[j] - from_[j]) / (n * tick_s_) : 0.0;
    }
    last_q_ = q;
    if (s >= 1.0) {
      state_ = "top";
      done_ = true;
    }
    send(out, q, &qd, 1.0);
  }

  static constexpr double kAlignTolerance = 0.004;  // rad, a few times the joint-angle noise
  LiftSensoryMotorSystem& sms_;
  Kind kind_;
  double tick_s_;
  bool first_ = true, done_ = false, guard_ = false;
  std::int64_t k_ = 0, held_ = 0, lost_ = 0;
  std::vector<double> from_, last_q_, hold_q_;
  std::string state_;
};

// ---------------------------------------------------------------------------------------------

Manifest LiftSensoryMotorSystem::manifest() {
  // The body schema's defaults are the youBot world's.
  const youbot::BodySchema body = youbot::body_schema(youbot::WorldConfig{});
  const auto list = [](const youbot::Vec3& v) { return std::vector<double>(v.begin(), v.end()); };
  return sms::SensoryMotorSystem::manifest_builder(
             "lida.lift_sms",
             "Sensory-motor system of the paper's lifting agent on the youBot: reach, grip, lift and hold plans on "
             "the joint servos, and the gripper-tip height estimated every tick with the modified Kalman filter "
             "through an internal model of the arm (docs/modules/lift_sms.md).")
      .param_double("believed_load_kg", 0.2, 0.0, 100.0, "the object mass the internal model believes the arm lifts", "kg")
      .param_double("gravity", 9.81, 0.0, 100.0, "the gravity the internal model believes in", "m/s²")
      .param_double("motor_noise", 1e-4, 0.0, 1.0, "believed noise of the tip's response per control step (sets Q)", "m")
      .param_double("sensor_noise", 3e-3, 1e-9, 1.0, "believed noise of the proprioceptive tip height (sets R)", "m")
      .param_double("initial_sd", 1e-4, 0.0, 1.0, "uncertainty of the tip height when a lift starts from rest (P0)", "m")
      .param_choice("covariance_update", "paper", {"paper", "joseph"},
                    "P = (1 − K) P⁻ (the paper's Eq. 5) or the Joseph form for the gain ηK")
      .param_string("eta_policy", "memory_of_errors",
                    "η for a trial: a lida.eta_policy type: fixed (param eta), standard (1), from the memory of "
                    "errors n, s (Eqs. 6–7), sign_agreement, fading_memory, or a plugin's")
      .param_yaml("eta_params", false,
                  "parameters of the eta_policy other than eta, theta and error_threshold (e.g. {sign_step: 0.2})")
      .param_double("eta", 1.0, 0.01, 10.0, "η for eta_policy: fixed")
      .param_double("theta", 6.0, 0.0, 100.0, "θ of Eq. 6")
      .param_double("error_threshold", 0.0, 0.0, 1.0, "errors at most this large are not counted in the memory", "m")
      .param_string("urdf", "",
                    "the agent's body schema: the arm's URDF (\"\": the bundled youBot arm; a relative path is looked "
                    "up as the youbot world's urdf is)")
      .param_doubles("arm_base", list(body.arm_base), -100.0, 100.0, "believed arm base position", "m")
      .param_string("tip_link", body.tip_link, "the link the tip is fixed to")
      .param_doubles("tip_offset", list(body.tip_offset), -10.0, 10.0, "the tip in the tip link", "m")
      .param_doubles("servo_kp", body.servo_kp, 1e-9, 1e9,
                     "believed stiffness of each joint servo", "N·m/rad")
      .param_choice("internal_model", "servo_dynamics", {"servo_dynamics", "quasi_static"},
                    "servo_dynamics: the tip follows the command through the servos' stiffness, damping and the "
                    "arm's and believed load's inertia; quasi_static: it sags by the carried weight at once")
      .param_doubles("servo_kd", body.servo_kd, 1e-9, 1e9,
                     "believed damping of each joint servo (internal_model: servo_dynamics)", "N·m·s/rad")
      .param_choice("initial_estimate", "sample", {"sample", "initial_sd"},
                    "the trial's first estimate: one proprioceptive sample with its believed noise (P = R; the "
                    "filter then averages the samples while the hand rests) or with P = initial_sd²")
      .param_int("model_substeps", 4, 1, 1000, "integration steps of the servo dynamics per control step")
      .param_doubles("object_xyz", list(body.object_xyz), -100.0, 100.0,
                     "where the experimenter places the object (its centre)", "m")
      .param_doubles("object_size", list(body.object_size), 1e-6, 10.0, "the object's size", "m")
      .param_double("tick_s", 1.0 / 60.0, 1e-6, 10.0, "time of one control step (one agent tick)", "s")
      .param_int("reach_ticks", 120, 1, 1000000, "reach: to the pre-grasp pose above the object", "ticks")
      .param_int("descend_ticks", 60, 1, 1000000, "reach: down to the grasp pose", "ticks")
      .param_int("settle_ticks", 15, 0, 1000000, "reach: hold at the grasp pose before it is done", "ticks")
      .param_int("grip_ticks", 45, 1, 1000000, "grip: give up when both fingers have not touched by then", "ticks")
      .param_int("lift_ticks", 100, 1, 1000000, "lift: ticks from the grasp pose to the top (sets the lift speed)",
                 "ticks")
      .param_string("tone", "tone", "sensor channel of the stop tone; the estimate when it starts is the trial's")
      .param_string("feedback", "feedback.tip_z",
                    "sensor channel showing the actual tip height after a trial (\"\": no memory update)")
      .connection("long_term_memory", LongTermMemory::kInterface, false, false,
                  "where n, s, c live (eta_policy: memory_of_errors)")
      .build();
}

void LiftSensoryMotorSystem::configure(const Params& p, Diagnostics& diag) {
  sms::SensoryMotorSystem::configure(p, diag);
  q_ = p.get_double("motor_noise");
  r_ = p.get_double("sensor_noise");
  p0_ = p.get_double("initial_sd");
  update_ = p.get_string("covariance_update") == "joseph" ? estimation::CovarianceUpdate::kJoseph
                                                          : estimation::CovarianceUpdate::kPaper;
  reach_ticks_ = p.get_int("reach_ticks");
  descend_ticks_ = p.get_int("descend_ticks");
  settle_ticks_ = p.get_int("settle_ticks");
  grip_ticks_ = p.get_int("grip_ticks");
  lift_full_ticks_ = p.get_int("lift_ticks");
  tone_channel_ = p.get_string("tone");
  feedback_channel_ = p.get_string("feedback");
  const double tick_s = p.get_double("tick_s");
  policy_.configure(p, ctx(), !feedback_channel_.empty(), diag);

  // The body schema and the plan waypoints.
  const auto vec3 = [&](const std::string& key) {
    const auto& v = p.get_doubles(key);
    if (v.size() != 3) {
      diag.add(p.error(key, "expected [x, y, z], got " + std::to_string(v.size()) + " numbers"));
      return youbot::Vec3{0.0, 0.0, 0.0};
    }
    return youbot::Vec3{v[0], v[1], v[2]};
  };
  youbot::BodySchema schema;
  {
    // "" is the bundled arm; a relative path is looked up as the youbot world's `urdf` is.
    const std::string ref = p.get_string("urdf");
    // The file that set it; for an override (a mark with no line: its "file" is the --set
    // text), the file being loaded.
    const SourceMark set_by = p.mark("urdf");
    std::string file = set_by.line > 0 ? set_by.file : std::string();
    if (file.empty() && p.origin().line > 0) file = p.origin().file;
    std::string base;
    if (!file.empty()) base = std::filesystem::path(file).parent_path().string();
    if (!file.empty() && base.empty()) base = ".";
    const std::string bundled = bundled_path(youbot::kInstalledDataFolder, youbot::kSourceUrdfFolder);
    std::vector<std::string> tried;
    schema.urdf_path =
        youbot::find_urdf(ref, base, bundled.empty() ? std::vector<std::string>{} : std::vector<std::string>{bundled}, tried);
    if (schema.urdf_path.empty()) {
      std::string list;
      for (const std::string& t : tried) list += (list.empty() ? "" : ", ") + t;
      const std::string where =
          !list.empty() ? "tried " + list
                        : "the bundled youBot files' folder " +
                              (bundled.empty() ? std::string("share/lida/youbot") : bundled) + " is missing";
      diag.add(p.error("urdf", "no URDF file '" + (ref.empty() ? std::string(youbot::kBundledUrdfName) : ref) + "' (" +
                                   where + ")"));
    }
  }
  schema.arm_base = vec3("arm_base");
  schema.tip_link = p.get_string("tip_link");
  schema.tip_offset = vec3("tip_offset");
  schema.object_xyz = vec3("object_xyz");
  schema.object_size = vec3("object_size");
  schema.servo_kp = p.get_doubles("servo_kp");
  schema.servo_kd = p.get_doubles("servo_kd");
  const youbot::WorldConfig body = youbot::world_config(schema);
  dynamics_ = p.get_string("internal_model") == "servo_dynamics";
  first_sample_r_ = p.get_string("initial_estimate") == "sample";
  model_substeps_ = static_cast<int>(p.get_int("model_substeps"));
  tick_s_ = tick_s;
  if (body.servo.kd.size() != body.servo.kp.size())
    diag.add(p.error("servo_kd", "needs as many entries as servo_kp (" + std::to_string(body.servo.kp.size()) + "), got " +
                                     std::to_string(body.servo.kd.size())));
  if (!diag.empty()) return;
  try {
    youbot::ArmKinematics kin(youbot::ArmModel::from_urdf_file(body.urdf_path), body);
    model_ = std::make_unique<ArmLiftModel>(kin, body.servo.kp, p.get_double("believed_load_kg"), p.get_double("gravity"),
                                            dynamics_ ? body.servo.kd : std::vector<double>{});
    const youbot::ProbePlan plan = youbot::make_probe_plan(body);
    q_pregrasp_ = plan.q_pregrasp;
    q_grasp_ = plan.q_grasp;
    q_lift_ = plan.q_lift;
  } catch (const std::exception& e) {
    diag.add(p.error("urdf", std::string("the body schema does not give a lift plan: ") + e.what()));
    return;
  }
  Filter::Model m;
  m.A << 1.0;
  m.B << 1.0;
  m.H << 1.0;
  m.Q << q_ * q_;
  m.R << r_ * r_;
  filter_.emplace(m, update_);

  if (Environment* env = environment()) {
    const std::size_t joints = static_cast<std::size_t>(model_->kinematics().num_arm_joints());
    pos_sensor_.clear();
    pos_cmd_.clear();
    vel_cmd_.clear();
    mode_cmd_.clear();
    finger_contact_.clear();
    try {
      for (std::size_t j = 0; j < joints; ++j) {
        const std::string name = "j" + std::to_string(j + 1);
        pos_sensor_.push_back(env->sensor_index(name + ".position"));
        pos_cmd_.push_back(env->actuator_index(name + ".position"));
        vel_cmd_.push_back(env->actuator_index(name + ".velocity"));
        mode_cmd_.push_back(env->actuator_index(name + ".mode"));
      }
      grip_cmd_ = env->actuator_index("gripper.close");
      for (std::size_t k = 1; k <= 2; ++k) finger_contact_.push_back(env->sensor_index("finger" + std::to_string(k) + ".contact"));
    } catch (const ConfigError& e) {
      diag.add(p.error("urdf", std::string("the world is not a youBot arm the body schema fits: ") + e.what()));
    }
    tone_index_.reset();
    feedback_index_.reset();
    try {
      if (!tone_channel_.empty()) tone_index_ = env->sensor_index(tone_channel_);
    } catch (const ConfigError& e) {
      diag.add(p.error("tone", e.what()));
    }
    try {
      if (!feedback_channel_.empty()) feedback_index_ = env->sensor_index(feedback_channel_);
    } catch (const ConfigError& e) {
      diag.add(p.error("feedback", e.what()));
    }
  }
  using Kind = ArmPlan::Kind;
  for (const auto& [action, kind] : std::vector<std::pair<std::string, Kind>>{
           {"reach", Kind::Reach}, {"grip", Kind::Grip}, {"lift", Kind::Lift}, {"hold", Kind::Hold}}) {
    const Kind k = kind;
    add_plan(action, [this, k, tick_s](const Behaviour&) { return std::make_unique<ArmPlan>(*this, k, tick_s); });
  }
}

std::vector<double> LiftSensoryMotorSystem::commanded_q(const sms::MotorCommands& sent) const {
  std::vector<double> q;
  for (std::size_t idx : pos_cmd_) {
    if (idx >= sent.size() || !sent.is_set(idx)) return {};
    q.push_back(sent.value(idx));
  }
  return q;
}

std::vector<double> LiftSensoryMotorSystem::commanded_qdot(const sms::MotorCommands& sent) const {
  std::vector<double> qd;
  for (std::size_t idx : vel_cmd_) qd.push_back(idx < sent.size() && sent.is_set(idx) ? sent.value(idx) : 0.0);
  return qd;
}

double LiftSensoryMotorSystem::model_height(const std::vector<double>& q_cmd, const std::vector<double>& qdot_cmd) {
  if (!dynamics_ || std::isnan(lift_start_height_) || motion_.q.empty())
    return model_->predicted_height(q_cmd, lift_start_height_);
  model_->advance(motion_, q_cmd, qdot_cmd, tick_s_, model_substeps_);
  return motion_.z;
}

std::vector<double> LiftSensoryMotorSystem::sensed_q(const SensoryFrame& frame) const {
  std::vector<double> q;
  q.reserve(pos_sensor_.size());
  for (std::size_t idx : pos_sensor_) q.push_back(frame.values.at(idx));
  return q;
}

void LiftSensoryMotorSystem::begin_trial_estimate() {
  have_estimate_ = false;
  lift_start_height_ = std::nan("");
  motion_ = ArmLiftModel::Motion{};
  lift_ticks_ = -1;
  q_prev_cmd_.clear();
  steps_ = 0;
  last_frame_ = -1;
  tone_heard_ = false;
  tone_estimate_ = 0.0;
  last_tone_ = 0.0;
  // η is fixed for the whole trial from the policy's state now (the paper, Sect. 4.2).
  eta_ = policy_.eta_for_trial();
  const double n = policy_.state_value("n", 0.0), s = policy_.state_value("s", 0.0);
  if (ctx().log().enabled(spdlog::level::debug)) ctx().log().debug("trial start: {} → η={:.4f}", policy_.describe(), eta_);
  ctx().emit("trial_eta", [&](Json& d) {
    d["eta"] = eta_;
    d["n"] = n;
    d["s"] = s;
    d["policy"] = policy_.name();
  });
}

void LiftSensoryMotorSystem::start() {
  sms::SensoryMotorSystem::start();
  begin_trial_estimate();
  started_ = true;
}

void LiftSensoryMotorSystem::reset() {
  sms::SensoryMotorSystem::reset();
  started_ = false;
}

void LiftSensoryMotorSystem::receive_action(const Behaviour& selected) {
  // A behaviour whose plan is already running continues it (a lasting situation is broadcast
  // again and again; restarting the lift each time would restart its trajectory).
  if (current_plan() != nullptr && selected.action == current_action()) {
    ctx().log().debug("behaviour '{}' selected again: its plan continues", selected.action);
    return;
  }
  if (selected.action == "lift" && lift_ticks_ >= 0) {
    ctx().log().debug("behaviour 'lift' selected again after the lift: ignored");
    return;
  }
  sms::SensoryMotorSystem::receive_action(selected);
}

void LiftSensoryMotorSystem::efference_copy(const SensoryFrame& frame, const sms::MotorCommands& sent) {
  if (!frame.valid() || !filter_) return;
  const std::vector<double> q_cmd_sent = commanded_q(sent);
  const std::vector<double> q_meas = sensed_q(frame);
  const double z = model_->tip_height(q_meas);
  const bool lift_now = current_action() == "lift" && lift_ticks_ < 0;
  ++steps_;
  if (!have_estimate_) {
    // The first sample of the trial: the hand is at rest where proprioception puts it, as
    // uncertain as one sample (R); while it stays at rest the filter averages the samples.
    Filter::State x0;
    x0 << z;
    Filter::StateMatrix P0;
    P0 << (first_sample_r_ ? r_ * r_ : p0_ * p0_);
    filter_->reset(x0, P0);
    have_estimate_ = true;
    model_prev_ = model_pending_ = q_cmd_sent.empty() ? z : model_->predicted_height(q_cmd_sent, lift_start_height_);
  } else {
    if (lift_ticks_ >= 0) ++lift_ticks_;
    // Predict with the command that acted during the last advance, through the model.
    Filter::Input u;
    u << model_pending_ - model_prev_;
    filter_->predict(u);
    if (frame.tick != last_frame_) {
      Filter::Measurement zm;
      zm << z;
      filter_->correct(zm, eta_);
    }
  }
  last_frame_ = frame.tick;
  if (lift_now) {
    // The lift starts from rest: the table still carries the object (the model hands the
    // load over as the commanded rise takes up the sag), and the agent is as sure of its hand
    // as initial_sd says.
    lift_ticks_ = 0;
    lift_start_height_ = model_->tip_height(plan_origin_.empty() ? q_meas : plan_origin_);
    if (dynamics_) motion_ = model_->begin_lift(plan_origin_.empty() ? q_meas : plan_origin_);
    const Filter::State x0 = filter_->state();
    Filter::StateMatrix P0;
    P0 << p0_ * p0_;
    filter_->reset(x0, P0);
  }
  // The command just sent acts during the next advance.
  model_prev_ = model_pending_;
  if (!q_cmd_sent.empty()) {
    model_pending_ = model_height(q_cmd_sent, commanded_qdot(sent));
    // The trial's first command starts from the sensed pose: nothing has moved yet.
    if (q_prev_cmd_.empty()) model_prev_ = model_pending_;
    q_prev_cmd_ = q_cmd_sent;
  }
  const double x = filter_->state()(0);
  if (tone_index_) {
    const double tone = frame.values[*tone_index_];
    if (tone > 0.5 && !(last_tone_ > 0.5) && !tone_heard_) {
      tone_heard_ = true;
      tone_estimate_ = x;
      ctx().log().debug("tone heard: estimate {:.6f} m after {} lift ticks", x, lift_ticks_);
    }
    last_tone_ = tone;
  }
  if (ctx().log().enabled(spdlog::level::debug))
    ctx().log().debug("MKF step {}: lift tick {} x⁻={:.6f} z={:.6f} K={:.5f} η={:.4f} x={:.6f}", steps_, lift_ticks_,
                      filter_->predicted_state()(0), z, filter_->gain()(0, 0), eta_, x);
  ctx().emit("estimate", [&](Json& d) {
    d["tip_z"] = x;
    d["measured_z"] = z;
    d["eta"] = eta_;
    d["gain"] = filter_->gain()(0, 0);
    d["lift_ticks"] = lift_ticks_;
    d["plan"] = current_action();
  });
}

void LiftSensoryMotorSystem::stop() {
  // The trial's end: the policy learns from the error at the tone, when the experimenter has
  // shown the actual tip height.
  if (started_ && policy_.learns() && feedback_index_ && tone_heard_) {
    const SensoryFrame& frame = sensory_memory()->latest();
    const double actual = frame.valid() ? frame.values[*feedback_index_] : std::nan("");
    if (std::isfinite(actual)) {
      const double error = tone_estimate_ - actual;  // positive: overestimation
      policy_.end_trial(error);
      const double next = policy_.eta_for_trial();
      ctx().log().info("trial end: error {:.6f} m; {}; next η={:.4f}", error, policy_.describe(), next);
      ctx().emit("memory_update", [&](Json& d) {
        d["error_m"] = error;
        for (const auto& [key, value] : policy_.state()) d[key] = value;
        d["next_eta"] = next;
      });
    } else {
      ctx().log().debug("trial end: no feedback shown, the {} policy is unchanged", policy_.name());
    }
  }
  started_ = false;
  sms::SensoryMotorSystem::stop();
}

std::string LiftSensoryMotorSystem::summary() const {
  std::ostringstream os;
  os << sms::SensoryMotorSystem::summary() << " | MKF: η=" << eta_ << " tip estimate " << estimate() << " m, lift tick "
     << lift_ticks_;
  return os.str();
}

}  // namespace lida

LIDA_PLUGIN(lift_sms, registry) {
  registry.add_module(lida::LiftSensoryMotorSystem::manifest(), [] { return std::make_unique<lida::LiftSensoryMotorSystem>(); });
}
