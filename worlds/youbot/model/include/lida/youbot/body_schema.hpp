#pragma once

#include "lida/youbot/config.hpp"

#include <string>
#include <vector>

namespace lida::youbot {

/// What an agent believes about the arm and the object it reaches for: the part of a
/// WorldConfig that forward kinematics (ArmKinematics), the servos' dynamics and the grasp
/// plan (make_probe_plan) read. An agent's parameters fill it; world_config() turns it into
/// the WorldConfig those functions take, with the world's defaults everywhere else.
struct BodySchema {
  std::string urdf_path;  ///< "": the bundled youBot arm (WorldConfig::default_urdf_path())
  Vec3 arm_base{0.0, 0.0, 0.0};     ///< m, position of the URDF root link (no rotation)
  std::string tip_link;
  Vec3 tip_offset{0.0, 0.0, 0.0};   ///< m, the tip in tip_link's frame
  std::vector<double> servo_kp;     ///< N m/rad, one per arm joint
  std::vector<double> servo_kd;     ///< N m s/rad, one per arm joint
  Vec3 object_xyz{0.0, 0.0, 0.0};   ///< m, the object's centre
  Vec3 object_size{0.0, 0.0, 0.0};  ///< m, full edge lengths
};

/// The schema of a world: `body_schema(WorldConfig{})` gives the youBot world's defaults.
/// urdf_path is the world's own (for WorldConfig{}, the bundled arm's absolute path).
BodySchema body_schema(const WorldConfig& world);

/// WorldConfig{} with the schema's fields in place (urdf_path only when not empty).
WorldConfig world_config(const BodySchema& schema);

}  // namespace lida::youbot
