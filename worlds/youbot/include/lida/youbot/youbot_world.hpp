#pragma once

#include "lida/youbot/config.hpp"
#include "lida/youbot/kinematics.hpp"
#include "lida/youbot/motor_command.hpp"
#include "lida/youbot/types.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace lida::youbot {

namespace detail {
struct BulletScene;
}

/// The simulation reached a state it cannot continue from (non-finite
/// numbers, joints faster than the hardware can move, the object below the
/// table top). what() names the tick and the cause.
class SimulationFault : public std::runtime_error {
 public:
  SimulationFault(std::uint64_t tick, const std::string& what);
  std::uint64_t tick() const { return tick_; }

 private:
  std::uint64_t tick_;
};

struct FingerContact {
  bool in_contact = false;    ///< touching something other than the arm
  double normal_force = 0.0;  ///< N, ≥ 0
};

/// What the body senses, as of the end of the last tick. Noisy channels carry
/// independent Gaussian noise (NoiseConfig), drawn once per tick.
struct SensorReading {
  std::uint64_t tick = 0;
  double time = 0.0;                     ///< s
  std::vector<double> joint_positions;   ///< rad, arm joints, noisy
  std::vector<double> joint_velocities;  ///< rad/s, arm joints, noisy
  double gripper_opening = 0.0;          ///< m between the finger pads, noisy
  std::vector<FingerContact> fingers;    ///< one per finger joint, force noisy
};

struct Contact {
  std::string body_a;  ///< URDF link name, "table" or "object"
  std::string body_b;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, midpoint of the two witness points
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();    ///< unit, on body_b towards body_a
  double distance = 0.0;                               ///< m, negative when penetrating
  double normal_force = 0.0;                           ///< N, over the last physics step
};

/// The true state, for the experimenter and for logs; an agent must not read it.
struct GroundTruth {
  std::uint64_t tick = 0;
  double time = 0.0;
  std::vector<double> joint_positions;   ///< rad, arm joints
  std::vector<double> joint_velocities;  ///< rad/s
  std::vector<double> joint_torques;     ///< N m, actuator torque in the last physics step
  std::vector<double> finger_positions;  ///< m
  Pose tip;                              ///< gripper tip from Bullet's link transforms
  Pose object;
  Eigen::Vector3d object_linear_velocity = Eigen::Vector3d::Zero();
  bool object_attached = false;          ///< fixed-constraint grasp active
  std::vector<Contact> contacts;
  std::vector<LinkFrame> link_frames;    ///< every URDF link, from Bullet's link transforms
};

/// One rigid body of the Bullet scene as it is built, for drawing it: its collider's boxes.
/// An arm body's frame is the URDF frame of the link it was made for (the links merged into
/// it bring their boxes); the table's and the object's frames are their centres.
struct BodyShape {
  enum class Kind { Base, Link, Finger, Table, Object };
  struct Box {
    Eigen::Vector3d size = Eigen::Vector3d::Zero();              ///< m, full edge lengths
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();   ///< in the body's frame
  };
  std::string name;  ///< the URDF link's name, "table" or "object"
  Kind kind = Kind::Link;
  std::vector<Box> boxes;
};

/// A snapshot of the simulation at the end of a tick, for starting trials from
/// the same state (YoubotWorld::save_state / restore_state). Everything is
/// copied bit for bit from Bullet's state; what Bullet caches between steps
/// (contact manifolds with their warm-start impulses) is not part of it.
struct WorldState {
  std::uint64_t tick = 0;             ///< agent ticks since reset
  double time = 0.0;                  ///< s, tick × tick duration (restore_state uses `tick`)
  std::uint64_t physics_steps = 0;
  std::vector<double> arm_positions;      ///< rad, arm joints
  std::vector<double> arm_velocities;     ///< rad/s
  std::vector<double> finger_positions;   ///< m, finger joints
  std::vector<double> finger_velocities;  ///< m/s
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  ///< object centre-of-mass frame
  Eigen::Vector3d object_linear_velocity = Eigen::Vector3d::Zero();   ///< m/s
  Eigen::Vector3d object_angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s
  MotorCommand command;  ///< the command in force
  /// What the last physics step left behind that the next step and the first
  /// readings after a restore use: which pads touch something (a closing
  /// finger on the object stays force-controlled), the pads' true normal
  /// forces, the actuator torques and their peaks over the tick, and the
  /// contact points (ground_truth() reports these until the next advance()).
  std::vector<bool> finger_touching;
  std::vector<double> finger_forces;       ///< N
  std::vector<double> joint_torques;       ///< N m
  std::vector<double> tick_peak_torques;   ///< N m
  std::vector<Contact> contacts;
  /// The fixed-constraint grasp (GripperConfig::fixed_constraint_grasp): active,
  /// and the object's frame in the tip link's Bullet body when it attached.
  bool object_attached = false;
  Eigen::Vector3d attach_pivot = Eigen::Vector3d::Zero();
  Eigen::Matrix3d attach_frame = Eigen::Matrix3d::Identity();
};

/// A youBot arm on a fixed base beside a table with a box on it, simulated
/// by Bullet (btMultiBody, double precision) with a fixed step.
///
/// Each advance() is one agent tick: PhysicsConfig::substeps_per_tick
/// physics steps under the current MotorCommand. The world is deterministic:
/// the same config, seed and command sequence give bit-identical states.
class YoubotWorld {
 public:
  /// Throws std::invalid_argument listing every configuration error, or
  /// std::runtime_error if the URDF cannot be loaded.
  explicit YoubotWorld(WorldConfig config);
  ~YoubotWorld();
  YoubotWorld(const YoubotWorld&) = delete;
  YoubotWorld& operator=(const YoubotWorld&) = delete;

  /// Rebuilds the physics world from scratch (resetting Bullet in place can
  /// diverge through its warm-start caches), puts the arm at its initial
  /// joint positions with the gripper open, reseeds the sensor noise and
  /// restores the hold command.
  void reset(std::uint64_t seed);

  /// The state at the end of the last tick (throws SimulationFault after a fault).
  WorldState save_state() const;
  /// Rebuilds the physics world from scratch (as reset() does), then sets the
  /// saved joint, object and command state, the tick and the clock, reseeds
  /// the sensor noise with `seed` and refreshes the sensors. Restoring one
  /// state with one seed and replaying the same commands gives bit-identical
  /// sensors and ground truth every time. Until the next advance() the finger
  /// contacts, forces and contact points read as saved (Bullet's contact
  /// caches start empty and fill in the first physics step). Throws
  /// std::invalid_argument when the state does not fit this world (joint or
  /// finger counts, non-finite numbers).
  void restore_state(const WorldState& state, std::uint64_t seed);

  /// Validates and stores a command (std::invalid_argument on a wrong joint
  /// count or non-finite numbers).
  void set_command(const MotorCommand& command);
  const MotorCommand& command() const { return command_; }
  /// Position targets at the given arm joint angles, gripper unchanged.
  MotorCommand hold_command(const std::vector<double>& arm_q) const;

  /// One agent tick. Throws SimulationFault on a fault; afterwards advance()
  /// and ground_truth() throw until reset(), and sensors() keeps the reading
  /// of the last good tick.
  void advance();

  const SensorReading& sensors() const { return sensors_; }
  /// Throws SimulationFault after a fault.
  GroundTruth ground_truth() const;

  /// The scene's bodies as Bullet holds them (box sizes and placements read from the
  /// colliders): the arm's bodies from the base out, then the table and the object.
  std::vector<BodyShape> scene_bodies() const;
  /// The world frame of each of scene_bodies(), in its order, into `out` (resized), as of the
  /// end of the last tick.
  void scene_poses(std::vector<Eigen::Isometry3d>& out) const;

  /// Actuator torque peaks (|τ|, N m) per arm joint over the last tick.
  const std::vector<double>& tick_peak_torques() const { return tick_peak_torques_; }

  const ArmKinematics& kinematics() const { return kinematics_; }
  const WorldConfig& config() const { return config_; }
  int num_arm_joints() const { return kinematics_.num_arm_joints(); }
  std::uint64_t tick() const { return tick_; }
  double time() const;
  double tick_duration() const { return config_.physics.dt * config_.physics.substeps_per_tick; }
  bool faulted() const { return !fault_message_.empty(); }
  double table_top_z() const;
  std::uint64_t physics_steps() const { return physics_steps_; }

 private:
  void physics_substep();
  void apply_gripper();
  void update_finger_contacts();
  void update_fixed_grasp();
  void check_faults(int substep);
  void update_sensors();
  double gaussian(double stddev);
  double finger_normal_force(std::size_t finger) const;
  std::vector<Contact> scene_contacts() const;
  void check_command(const MotorCommand& command) const;

  WorldConfig config_;
  ArmKinematics kinematics_;
  std::unique_ptr<detail::BulletScene> scene_;
  MotorCommand command_;
  SensorReading sensors_;
  std::vector<double> tick_peak_torques_;
  std::vector<double> last_torques_;
  std::uint64_t tick_ = 0;
  std::uint64_t physics_steps_ = 0;
  std::mt19937_64 rng_;
  std::string fault_message_;
  Eigen::VectorXd q_scratch_;
  /// Per model dof: v_s of JointFriction::Explicit (config.hpp).
  std::vector<double> friction_speed_;
  std::vector<bool> finger_touching_;  ///< per finger, after the last physics step
  /// After restore_state() until the next advance(): the saved contacts and
  /// pad forces, reported instead of Bullet's (still empty) contact manifolds.
  bool restored_contacts_ = false;
  std::vector<Contact> saved_contacts_;
  std::vector<double> saved_finger_forces_;
};

}  // namespace lida::youbot
