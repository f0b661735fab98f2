#pragma once

#include "lida/youbot/config.hpp"
#include "lida/youbot/motor_command.hpp"

#include <cstdint>
#include <vector>

namespace lida::youbot {

/// A scripted reach, grasp and lift, identical for every object mass: joint
/// waypoints from inverse kinematics on the nominal object pose, joined by
/// minimum-jerk position-target trajectories, except the lift, which moves the
/// joints at constant speeds with velocity feed-forward as the lifting agent's
/// `lift` plan does (8 cm in 100 ticks).
struct ProbePlan {
  double settle_s = 0.25;       ///< hold the initial pose
  double reach_s = 2.0;         ///< initial pose → pre-grasp above the object
  double descend_s = 1.0;       ///< pre-grasp → grasp
  double pre_close_s = 0.5;     ///< settle at the grasp pose
  double close_s = 0.75;        ///< close the gripper and wait
  double lift_s = 100.0 / 60.0; ///< grasp → lift (the lifting agent's lift_ticks = 100)
  double hold_s = 1.0;          ///< hold at the top
  double approach_height = 0.06;  ///< m, pre-grasp tip height above the grasp point
  double lift_height = 0.08;      ///< m, commanded tip rise
  std::vector<double> q_start, q_pregrasp, q_grasp, q_lift;  ///< arm joint angles (rad)
  std::uint64_t response_ticks = 65;  ///< ticks of the lift recorded in ProbeResult::lift_response
  double tick_s = 0.0;
  std::uint64_t lift_start_tick = 0;  ///< first tick of the lift
  std::uint64_t total_ticks = 0;

  /// The command for agent tick `tick` (0-based: the command in force during advance() number tick+1).
  MotorCommand command(std::uint64_t tick) const;
};

/// Solves the waypoints for `config` (its object pose and arm); throws
/// std::runtime_error if inverse kinematics cannot reach them.
ProbePlan make_probe_plan(const WorldConfig& config);

}  // namespace lida::youbot
