#include "lida/youbot/config.hpp"

#include "lida/youbot/arm_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace lida::youbot {
namespace {

std::string num(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

class Checker {
 public:
  explicit Checker(std::vector<std::string>& errors) : errors_(errors) {}

  void error(const std::string& field, const std::string& message) { errors_.push_back(field + ": " + message); }

  void finite(const std::string& field, double v) {
    if (!std::isfinite(v)) error(field, "must be finite, got " + num(v));
  }
  void positive(const std::string& field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) error(field, "must be positive, got " + num(v));
  }
  void non_negative(const std::string& field, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) error(field, "must be non-negative, got " + num(v));
  }
  void vec_finite(const std::string& field, const Vec3& v) {
    for (std::size_t i = 0; i < v.size(); ++i) finite(field + "[" + std::to_string(i) + "]", v[i]);
  }
  void vec_positive(const std::string& field, const Vec3& v) {
    for (std::size_t i = 0; i < v.size(); ++i) positive(field + "[" + std::to_string(i) + "]", v[i]);
  }
  void pose(const std::string& field, const PoseConfig& p) {
    vec_finite(field + ".xyz", p.xyz);
    vec_finite(field + ".rpy", p.rpy);
  }

 private:
  std::vector<std::string>& errors_;
};

}  // namespace

std::string WorldConfig::default_urdf_path() { return LIDA_YOUBOT_DEFAULT_URDF; }

double joint_friction_speed(double friction, double kd) { return friction / kd; }

double explicit_joint_friction(double friction, double speed, double qd) {
  if (friction == 0.0) return 0.0;
  return -friction * std::clamp(qd / speed, -1.0, 1.0);
}

std::vector<std::string> validate(const WorldConfig& c) {
  std::vector<std::string> errors;
  Checker check(errors);

  if (c.urdf_path.empty()) check.error("urdf_path", "must name a URDF file");

  constexpr double max_dt = 1.0 / 240.0;
  if (!(c.physics.dt > 0.0) || c.physics.dt > max_dt * (1.0 + 1e-12) || !std::isfinite(c.physics.dt)) {
    check.error("physics.dt", "must be in (0, 1/240], got " + num(c.physics.dt));
  }
  if (c.physics.substeps_per_tick < 1) {
    check.error("physics.substeps_per_tick", "must be at least 1, got " + std::to_string(c.physics.substeps_per_tick));
  }
  if (!(c.physics.solver_residual_threshold >= 0.0) || !std::isfinite(c.physics.solver_residual_threshold)) {
    check.error("physics.solver_residual_threshold",
                "must be a finite number >= 0, got " + num(c.physics.solver_residual_threshold));
  }
  if (c.physics.solver_iterations < 1) {
    check.error("physics.solver_iterations", "must be at least 1, got " + std::to_string(c.physics.solver_iterations));
  }
  check.vec_finite("physics.gravity", c.physics.gravity);

  check.pose("arm_base", c.arm_base);
  if (c.tip_link.empty()) check.error("tip_link", "must name a link");
  check.vec_finite("tip_offset", c.tip_offset);
  for (std::size_t i = 0; i < c.initial_joint_positions.size(); ++i) {
    check.finite("initial_joint_positions[" + std::to_string(i) + "]", c.initial_joint_positions[i]);
  }
  check.non_negative("link_friction", c.link_friction);

  if (c.servo.kp.size() != c.servo.kd.size()) {
    check.error("servo.kd", "must have as many entries as servo.kp (" + std::to_string(c.servo.kp.size()) +
                                "), got " + std::to_string(c.servo.kd.size()));
  }
  for (std::size_t i = 0; i < c.servo.kp.size(); ++i) check.non_negative("servo.kp[" + std::to_string(i) + "]", c.servo.kp[i]);
  for (std::size_t i = 0; i < c.servo.kd.size(); ++i) check.positive("servo.kd[" + std::to_string(i) + "]", c.servo.kd[i]);

  check.positive("gripper.force", c.gripper.force);
  check.positive("gripper.speed", c.gripper.speed);
  check.non_negative("gripper.friction", c.gripper.friction);

  check.vec_positive("table.size", c.table.size);
  check.pose("table.pose", c.table.pose);
  check.non_negative("table.friction", c.table.friction);

  check.vec_positive("object.size", c.object.size);
  check.positive("object.mass", c.object.mass);
  check.non_negative("object.friction", c.object.friction);
  check.pose("object.pose", c.object.pose);

  check.non_negative("noise.joint_position", c.noise.joint_position);
  check.non_negative("noise.joint_velocity", c.noise.joint_velocity);
  check.non_negative("noise.gripper_opening", c.noise.gripper_opening);
  check.non_negative("noise.finger_force", c.noise.finger_force);

  if (!(c.faults.max_joint_speed_ratio >= 1.0) || !std::isfinite(c.faults.max_joint_speed_ratio)) {
    check.error("faults.max_joint_speed_ratio", "must be at least 1, got " + num(c.faults.max_joint_speed_ratio));
  }
  check.positive("faults.max_finger_speed", c.faults.max_finger_speed);
  check.non_negative("faults.object_below_table_margin", c.faults.object_below_table_margin);
  return errors;
}

std::vector<std::string> validate(const WorldConfig& c, const ArmModel& model) {
  std::vector<std::string> errors = validate(c);
  Checker check(errors);

  if (model.link_index(c.tip_link) < 0) check.error("tip_link", "no link '" + c.tip_link + "' in " + c.urdf_path);

  double min_finger_effort = std::numeric_limits<double>::infinity();
  double min_finger_speed = std::numeric_limits<double>::infinity();
  std::size_t finger_dofs = 0;
  bool repeated = false;  // then the number of arm joints is not known
  for (std::size_t i = 0; i < c.gripper.finger_joints.size(); ++i) {
    const std::string field = "gripper.finger_joints[" + std::to_string(i) + "]";
    const auto first = std::find(c.gripper.finger_joints.begin(), c.gripper.finger_joints.begin() + static_cast<std::ptrdiff_t>(i),
                                 c.gripper.finger_joints[i]);
    if (first != c.gripper.finger_joints.begin() + static_cast<std::ptrdiff_t>(i)) {
      check.error(field, "joint '" + c.gripper.finger_joints[i] + "' is listed twice (also gripper.finger_joints[" +
                             std::to_string(first - c.gripper.finger_joints.begin()) + "])");
      repeated = true;
      continue;
    }
    ++finger_dofs;
    const int j = model.joint_index(c.gripper.finger_joints[i]);
    if (j < 0) {
      check.error(field, "no joint '" + c.gripper.finger_joints[i] + "' in " + c.urdf_path);
      continue;
    }
    const JointSpec& joint = model.joints()[static_cast<std::size_t>(j)];
    if (joint.type != JointType::Prismatic) check.error(field, "joint '" + joint.name + "' must be prismatic");
    min_finger_effort = std::min(min_finger_effort, joint.effort);
    min_finger_speed = std::min(min_finger_speed, joint.velocity);
  }
  if (c.gripper.force > min_finger_effort) {
    check.error("gripper.force", "must not exceed the finger effort limit " + num(min_finger_effort) + " N, got " +
                                     num(c.gripper.force));
  }
  if (c.gripper.speed > min_finger_speed) {
    check.error("gripper.speed", "must not exceed the finger velocity limit " + num(min_finger_speed) +
                                     " m/s, got " + num(c.gripper.speed));
  }

  if (repeated) return errors;
  const std::size_t arm_joints = static_cast<std::size_t>(model.num_dofs()) - finger_dofs;
  const auto sized = [&](const std::string& field, std::size_t size) {
    if (size != arm_joints) {
      check.error(field, "must have one entry per arm joint (" + std::to_string(arm_joints) + "), got " +
                             std::to_string(size));
    }
  };
  sized("initial_joint_positions", c.initial_joint_positions.size());
  sized("servo.kp", c.servo.kp.size());
  sized("servo.kd", c.servo.kd.size());

  if (c.initial_joint_positions.size() == arm_joints) {
    std::size_t k = 0;
    for (int d = 0; d < model.num_dofs(); ++d) {
      const JointSpec& joint = model.dof_joint(d);
      bool finger = false;
      for (const std::string& name : c.gripper.finger_joints) finger = finger || name == joint.name;
      if (finger) continue;
      // A misnamed finger joint leaves one more joint than arm_joints; it is reported above.
      if (k >= c.initial_joint_positions.size()) break;
      const double q = c.initial_joint_positions[k];
      if (joint.has_limits() && (q < joint.lower || q > joint.upper)) {
        check.error("initial_joint_positions[" + std::to_string(k) + "]",
                    "joint '" + joint.name + "' must start within [" + num(joint.lower) + ", " + num(joint.upper) +
                        "], got " + num(q));
      }
      ++k;
    }
  }
  return errors;
}

}  // namespace lida::youbot
