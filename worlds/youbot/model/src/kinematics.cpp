#include "lida/youbot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lida::youbot {

Eigen::Isometry3d to_isometry(const PoseConfig& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.xyz[0], pose.xyz[1], pose.xyz[2]);
  t.linear() = (Eigen::AngleAxisd(pose.rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pose.rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pose.rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

ArmKinematics::ArmKinematics(ArmModel model, const WorldConfig& config)
    : model_(std::move(model)), base_(to_isometry(config.arm_base)) {
  tip_link_ = model_.link_index(config.tip_link);
  if (tip_link_ < 0) throw std::invalid_argument("tip_link: no link '" + config.tip_link + "' in the model");
  tip_offset_.translation() = Eigen::Vector3d(config.tip_offset[0], config.tip_offset[1], config.tip_offset[2]);
  for (const std::string& name : config.gripper.finger_joints) {
    const int j = model_.joint_index(name);
    if (j < 0 || model_.joints()[static_cast<std::size_t>(j)].dof < 0) {
      throw std::invalid_argument("gripper.finger_joints: no movable joint '" + name + "' in the model");
    }
    finger_dofs_.push_back(model_.joints()[static_cast<std::size_t>(j)].dof);
  }
  for (int d = 0; d < model_.num_dofs(); ++d) {
    if (std::find(finger_dofs_.begin(), finger_dofs_.end(), d) == finger_dofs_.end()) arm_dofs_.push_back(d);
  }
}

std::vector<std::string> ArmKinematics::arm_joint_names() const {
  std::vector<std::string> names;
  for (int d : arm_dofs_) names.push_back(model_.dof_joint(d).name);
  return names;
}

Eigen::VectorXd ArmKinematics::full_q(const std::vector<double>& arm_q, double finger_q) const {
  if (arm_q.size() != arm_dofs_.size()) {
    throw std::invalid_argument("ArmKinematics: expected " + std::to_string(arm_dofs_.size()) +
                                " arm joint angles, got " + std::to_string(arm_q.size()));
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.num_dofs());
  for (std::size_t k = 0; k < arm_dofs_.size(); ++k) q[arm_dofs_[k]] = arm_q[k];
  for (int d : finger_dofs_) q[d] = finger_q;
  return q;
}

Eigen::Isometry3d ArmKinematics::tip_pose(const std::vector<double>& arm_q) const {
  return model_.frame_pose(base_, full_q(arm_q), tip_link_, tip_offset_);
}

std::vector<LinkFrame> ArmKinematics::link_frames(const std::vector<double>& arm_q, double finger_q) const {
  const std::vector<Eigen::Isometry3d> poses = model_.link_poses(base_, full_q(arm_q, finger_q));
  std::vector<LinkFrame> frames;
  for (std::size_t i = 0; i < poses.size(); ++i) frames.push_back({model_.links()[i].name, Pose::from_isometry(poses[i])});
  return frames;
}

IkResult ArmKinematics::solve_tip_ik(const Eigen::Isometry3d& target, const std::vector<double>& seed) const {
  IkRequest request;
  request.base = base_;
  request.link = tip_link_;
  request.offset = tip_offset_;
  request.target = target;
  request.dofs = arm_dofs_;
  IkResult full = solve_ik(model_, request, full_q(seed));
  IkResult arm = full;
  arm.q.resize(static_cast<Eigen::Index>(arm_dofs_.size()));
  for (std::size_t k = 0; k < arm_dofs_.size(); ++k) arm.q[static_cast<Eigen::Index>(k)] = full.q[arm_dofs_[k]];
  return arm;
}

std::vector<double> servo_damping_ratios(const ArmKinematics& kinematics, const WorldConfig& config,
                                         const std::vector<double>& arm_q, double payload_kg) {
  const ArmModel& model = kinematics.model();
  const std::vector<Eigen::Isometry3d> poses = model.link_poses(kinematics.base(), kinematics.full_q(arm_q));
  const Eigen::Vector3d payload_at = kinematics.tip_pose(arm_q).translation();
  const Eigen::VectorXd inertia = model.joint_inertia(poses, kinematics.tip_link(), payload_kg, payload_at);
  std::vector<double> zeta;
  const std::vector<int>& dofs = kinematics.arm_dofs();
  for (std::size_t k = 0; k < dofs.size() && k < config.servo.kp.size() && k < config.servo.kd.size(); ++k) {
    const double b = config.servo.kd[k] + model.dof_joint(dofs[k]).damping;
    const double stiffness_inertia = config.servo.kp[k] * inertia[dofs[k]];
    zeta.push_back(stiffness_inertia > 0.0 ? b / (2.0 * std::sqrt(stiffness_inertia))
                                           : std::numeric_limits<double>::infinity());
  }
  return zeta;
}

}  // namespace lida::youbot
