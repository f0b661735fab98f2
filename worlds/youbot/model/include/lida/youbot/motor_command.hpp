#pragma once

#include <limits>
#include <vector>

namespace lida::youbot {

/// The arm's command interface: what one YoubotWorld tick carries out and what a
/// ProbePlan gives for each tick.
enum class JointMode {
  Position,  ///< compliant position servo (ServoConfig) tracking `position`, feed-forward `velocity`
  Velocity,  ///< stiff velocity servo: a Bullet joint motor holding `velocity`, at most `torque_limit`
  Torque,    ///< open loop: applies `torque`
};

struct JointCommand {
  JointMode mode = JointMode::Position;
  double position = 0.0;  ///< rad
  double velocity = 0.0;  ///< rad/s; the URDF velocity limit caps it
  double torque = 0.0;    ///< N m
  /// N m; the actuator never exceeds min(torque_limit, URDF effort).
  double torque_limit = std::numeric_limits<double>::infinity();
};

enum class GripperAction { Open, Close };

struct GripperCommand {
  GripperAction action = GripperAction::Open;
  /// N per finger; 0 uses GripperConfig::force. Capped by the finger effort.
  double force = 0.0;
};

/// One agent tick's motor command; it stays in force until replaced.
struct MotorCommand {
  std::vector<JointCommand> joints;  ///< one per arm joint
  GripperCommand gripper;
};

}  // namespace lida::youbot
