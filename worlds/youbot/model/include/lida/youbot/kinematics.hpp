#pragma once

#include "lida/youbot/arm_model.hpp"
#include "lida/youbot/config.hpp"
#include "lida/youbot/types.hpp"

#include <string>
#include <vector>

namespace lida::youbot {

/// Forward and inverse kinematics of the arm as the agent's proprioception
/// sees it: the chain of the URDF, the arm base pose and the gripper tip of a
/// WorldConfig. Computed with ArmModel, independently of the physics engine.
///
/// "Arm joints" are the movable joints that are not fingers, in URDF
/// depth-first order; arm joint vectors have num_arm_joints() entries.
class ArmKinematics {
 public:
  /// Throws std::invalid_argument if the tip link or a finger joint is not in the model.
  ArmKinematics(ArmModel model, const WorldConfig& config);

  const ArmModel& model() const { return model_; }
  int num_arm_joints() const { return static_cast<int>(arm_dofs_.size()); }
  const std::vector<int>& arm_dofs() const { return arm_dofs_; }
  const std::vector<int>& finger_dofs() const { return finger_dofs_; }
  std::vector<std::string> arm_joint_names() const;
  const Eigen::Isometry3d& base() const { return base_; }
  int tip_link() const { return tip_link_; }
  const Eigen::Isometry3d& tip_offset() const { return tip_offset_; }

  /// The model's full joint vector: arm joints from arm_q, every finger at finger_q.
  Eigen::VectorXd full_q(const std::vector<double>& arm_q, double finger_q = 0.0) const;

  /// World pose of the gripper tip (midpoint between the fingertips; z along
  /// the fingers, y along their closing axis) for the given arm joint angles.
  Eigen::Isometry3d tip_pose(const std::vector<double>& arm_q) const;

  /// World poses of all URDF link frames.
  std::vector<LinkFrame> link_frames(const std::vector<double>& arm_q, double finger_q = 0.0) const;

  /// Arm joint angles placing the tip at `target`, starting from `seed`.
  IkResult solve_tip_ik(const Eigen::Isometry3d& target, const std::vector<double>& seed) const;

 private:
  ArmModel model_;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
  int tip_link_ = -1;
  Eigen::Isometry3d tip_offset_ = Eigen::Isometry3d::Identity();
  std::vector<int> arm_dofs_;
  std::vector<int> finger_dofs_;
};

/// Each arm joint's damping ratio ζ = (Kd + b) / (2 √(Kp I)) at `arm_q`, with Kp, Kd the
/// servo gains, b the URDF joint damping and I the joint's inertia about its axis with the
/// other joints held (ArmModel::joint_inertia), a payload of `payload_kg` at the tip.
/// ζ < 1: the joint rings when the load comes on; ζ ≥ 1: it settles without overshoot.
std::vector<double> servo_damping_ratios(const ArmKinematics& kinematics, const WorldConfig& config,
                                         const std::vector<double>& arm_q, double payload_kg);

/// Isometry from a PoseConfig (URDF roll-pitch-yaw convention: R = Rz(y) Ry(p) Rx(r)).
Eigen::Isometry3d to_isometry(const PoseConfig& pose);

}  // namespace lida::youbot
