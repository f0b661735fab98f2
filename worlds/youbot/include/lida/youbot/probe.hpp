#pragma once

#include "lida/youbot/config.hpp"
#include "lida/youbot/kinematics.hpp"
#include "lida/youbot/probe_plan.hpp"
#include "lida/youbot/types.hpp"
#include "lida/youbot/youbot_world.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lida::youbot {

/// One tick of the lift: where the servos are told to put the tip and where it is.
struct LiftSample {
  std::int64_t tick = 0;         ///< ticks the lift has acted (1 … response_ticks)
  double commanded_tip_z = 0.0;  ///< m, forward kinematics of the commanded joint angles
  double tip_z = 0.0;            ///< m, the true tip height
  double object_z = 0.0;         ///< m, the object's centre
};

struct ProbeResult {
  double mass = 0.0;              ///< kg
  double object_height = 0.0;     ///< m, object centre z at the end of the hold
  double object_lift = 0.0;       ///< m, rise of the object centre above its resting height
  double tip_height = 0.0;        ///< m, gripper tip z at the end of the hold
  double slip = 0.0;              ///< m, object displacement in the tip frame, lift start → end of hold
  double max_joint_torque = 0.0;  ///< N m, largest |τ| of any arm joint during lift and hold
  std::vector<double> max_joint_torques;  ///< per arm joint
  double steps_per_second = 0.0;  ///< physics steps per wall-clock second over the script
  std::vector<double> damping_ratios;     ///< servo_damping_ratios at the grasp pose with this mass
  std::vector<LiftSample> lift_response;  ///< the first plan.response_ticks ticks of the lift
  std::vector<double> joint_positions_at_top;  ///< rad
  std::vector<LinkFrame> link_frames_at_top;   ///< Bullet link frames at the end of the hold
  Pose tip_at_top;
  Pose object_at_top;
};

struct ProbeReport {
  ProbePlan plan;
  std::vector<ProbeResult> results;
  std::vector<std::string> arm_joint_names;
  std::vector<std::string> link_names;    ///< URDF links, depth-first
  std::vector<std::string> link_parents;  ///< parent link of each, "" for the root
  Vec3 object_size{0.0, 0.0, 0.0};        ///< m
  double table_top_z = 0.0;               ///< m
};

/// Runs the plan once per mass in a freshly built world (config with
/// object.mass replaced).
ProbeReport run_probe(const WorldConfig& config, std::vector<double> masses);

/// Writes the report as JSON (see docs/youbot_world.md for the layout).
void write_probe_json(const ProbeReport& report, const std::string& path);

/// A fixed-width text table of the results.
std::string format_probe_table(const ProbeReport& report);

}  // namespace lida::youbot
