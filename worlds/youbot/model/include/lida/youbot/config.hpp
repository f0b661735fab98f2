#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lida::youbot {

class ArmModel;

using Vec3 = std::array<double, 3>;

/// Position (m) and roll-pitch-yaw (rad, fixed axes X then Y then Z, as URDF).
struct PoseConfig {
  Vec3 xyz{0.0, 0.0, 0.0};
  Vec3 rpy{0.0, 0.0, 0.0};
};

/// How the URDF's Coulomb friction f (<dynamics friction>) of the arm joints enters
/// the dynamics (docs/youbot_world.md, "Joint friction"). The fingers always use the
/// constraint: their stiction is what keeps a squeezing pad from creeping back.
enum class JointFriction {
  /// A Bullet velocity motor per joint with target 0 and |impulse| ≤ f·dt: exact
  /// Coulomb friction with stiction, one more solver row per joint and step.
  Constraint,
  /// An applied torque τ_f = -f·clamp(q̇ / v_s, -1, 1) with no solver row: Coulomb
  /// friction above the regularisation speed v_s, viscous below it. In velocity mode
  /// the joint's motor is the servo, as with Constraint.
  Explicit,
};

/// v_s of JointFriction::Explicit for an arm joint: f / K_d, so that below v_s the
/// friction's slope equals the damping K_d of the joint's position servo (which the
/// step is already stable for); the joint's friction stays within f everywhere.
double joint_friction_speed(double friction, double kd);
/// τ_f = -f·clamp(q̇ / v_s, -1, 1); 0 when f is 0.
double explicit_joint_friction(double friction, double speed, double qd);

struct PhysicsConfig {
  double dt = 1.0 / 240.0;          ///< s; one Bullet step, must be in (0, 1/240]
  int substeps_per_tick = 4;        ///< physics steps per agent tick
  int solver_iterations = 50;       ///< sequential-impulse iterations per step
  /// The solver stops before solver_iterations once the squared impulse change of an
  /// iteration falls to this (N² s²); 0: always all iterations.
  double solver_residual_threshold = 0.0;
  JointFriction joint_friction = JointFriction::Constraint;
  Vec3 gravity{0.0, 0.0, -9.81};    ///< m/s²
};

/// Joint-level position servo of the arm (see docs/youbot_world.md):
///   τ = clamp(Kd (v* - q̇) + g(q), ±τ_max),  v* = clamp(q̇_d + (Kp/Kd)(q_d - q), ±v_max)
/// where g(q) cancels the weight of the arm's own links but not of anything
/// it carries. One entry per arm joint.
struct ServoConfig {
  std::vector<double> kp{25.0, 25.0, 15.0, 8.0, 0.3};     ///< N m/rad
  std::vector<double> kd{3.42, 3.15, 2.57, 0.971, 0.0134};  ///< N m s/rad: ζ = 1 at the grasp pose with 0.3 kg (docs/youbot_world.md)
  bool gravity_compensation = true;
};

struct GripperConfig {
  /// Prismatic joints of the fingers; all move together (gear constraints).
  std::vector<std::string> finger_joints{"gripper_finger_joint_l", "gripper_finger_joint_r"};
  double force = 10.0;      ///< N; default squeeze of each finger, at most the joint's effort
  double speed = 0.05;      ///< m/s; finger speed while opening/closing, at most the joint's velocity limit
  double friction = 1.0;    ///< finger-pad friction coefficient
  /// Attach the object rigidly to the palm once both fingers touch it while
  /// closing; off by default so grasps are held by friction alone.
  bool fixed_constraint_grasp = false;
};

struct TableConfig {
  Vec3 size{0.40, 0.60, 0.04};  ///< m, full edge lengths
  PoseConfig pose{{0.32, 0.0, -0.02}, {0.0, 0.0, 0.0}};  ///< box centre; top at z = 0
  double friction = 0.5;
};

struct ObjectConfig {
  Vec3 size{0.02, 0.02, 0.05};  ///< m, full edge lengths
  double mass = 0.2;            ///< kg
  double friction = 1.0;
  PoseConfig pose{{0.22, 0.0, 0.025}, {0.0, 0.0, 0.0}};  ///< box centre, resting on the table
};

/// Standard deviations of the zero-mean Gaussian noise added to each sensor
/// reading; zero switches a channel's noise off.
struct NoiseConfig {
  double joint_position = 0.0005;  ///< rad (or m for prismatic joints)
  double joint_velocity = 0.005;   ///< rad/s
  double gripper_opening = 0.0001; ///< m
  double finger_force = 0.05;      ///< N
};

struct FaultConfig {
  /// A joint moving faster than ratio × its URDF velocity limit is a fault.
  double max_joint_speed_ratio = 2.0;
  /// Finger speed fault bound (m/s). The 10 g fingers are force-controlled
  /// while they press on the object; if it slips out, a finger reaches about
  /// F dt / m (4 m/s at 10 N) for one step before speed control brakes it.
  double max_finger_speed = 10.0;
  /// The object's centre more than this far below the table top is a fault (m).
  double object_below_table_margin = 0.0;
};

struct WorldConfig {
  std::string urdf_path = default_urdf_path();
  PhysicsConfig physics;
  /// Pose of the URDF root link in the world: 0.10 m above the table top,
  /// as on the youBot platform, so a vertical gripper reaches the table.
  PoseConfig arm_base{{0.0, 0.0, 0.10}, {0.0, 0.0, 0.0}};
  std::string tip_link = "gripper_palm_link";
  Vec3 tip_offset{0.004, 0.0, 0.092};        ///< m, midpoint between the fingertips, in tip_link
  /// Arm joint positions at reset (rad), one per arm joint; the fingers start
  /// open. The default puts the tip at (0.20, 0, 0.12) m pointing down.
  std::vector<double> initial_joint_positions{2.9670597, 1.2172946, -0.85531322, 3.154857, 2.9234265};
  double link_friction = 0.5;                ///< friction of the arm's links other than the fingers
  ServoConfig servo;
  GripperConfig gripper;
  TableConfig table;
  ObjectConfig object;
  NoiseConfig noise;
  FaultConfig faults;
  std::uint64_t seed = 1;                    ///< seeds the sensor noise

  /// Absolute path of the bundled youBot URDF in the source tree this library was built from:
  /// the standalone library's default. lida's world and agents find the bundled arm with
  /// find_urdf (urdf_lookup.hpp), which an installed lida points at share/lida/youbot.
  static std::string default_urdf_path();
};

/// Checks every field that can be checked without reading the URDF; returns
/// one human-readable message per problem, naming the field, e.g.
/// "physics.dt: must be in (0, 1/240], got 0.01". Empty means valid.
std::vector<std::string> validate(const WorldConfig& config);

/// The checks that need the robot model (vector sizes, joint names, limits);
/// includes validate(config).
std::vector<std::string> validate(const WorldConfig& config, const ArmModel& model);

}  // namespace lida::youbot
