#pragma once

#include <Eigen/Geometry>

#include <string>

namespace lida::youbot {

/// A rigid-body pose in the world frame (m; unit quaternion).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  static Pose from_isometry(const Eigen::Isometry3d& t) {
    return Pose{t.translation(), Eigen::Quaterniond(t.linear()).normalized()};
  }
  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = orientation.toRotationMatrix();
    t.translation() = position;
    return t;
  }
};

/// The world pose of one URDF link frame.
struct LinkFrame {
  std::string name;
  Pose pose;
};

}  // namespace lida::youbot
