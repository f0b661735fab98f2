#include "lida/youbot/probe_plan.hpp"

#include "lida/youbot/arm_model.hpp"
#include "lida/youbot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lida::youbot {
namespace {

struct Segment {
  std::uint64_t ticks;
  const std::vector<double>* from;
  const std::vector<double>* to;
  GripperAction gripper;
  bool constant_speed = false;  ///< the lift: constant joint speeds (as the lifting agent's plan), else minimum jerk
};

std::uint64_t ticks_for(double seconds, double tick_s) {
  return static_cast<std::uint64_t>(std::max(1.0, std::round(seconds / tick_s)));
}

std::vector<Segment> segments(const ProbePlan& p) {
  return {
      {ticks_for(p.settle_s, p.tick_s), &p.q_start, &p.q_start, GripperAction::Open},
      {ticks_for(p.reach_s, p.tick_s), &p.q_start, &p.q_pregrasp, GripperAction::Open},
      {ticks_for(p.descend_s, p.tick_s), &p.q_pregrasp, &p.q_grasp, GripperAction::Open},
      {ticks_for(p.pre_close_s, p.tick_s), &p.q_grasp, &p.q_grasp, GripperAction::Open},
      {ticks_for(p.close_s, p.tick_s), &p.q_grasp, &p.q_grasp, GripperAction::Close},
      {ticks_for(p.lift_s, p.tick_s), &p.q_grasp, &p.q_lift, GripperAction::Close, true},
      {ticks_for(p.hold_s, p.tick_s), &p.q_lift, &p.q_lift, GripperAction::Close},
  };
}

constexpr std::size_t kLiftSegment = 5;

Eigen::Isometry3d tip_target(const Eigen::Vector3d& position, const Eigen::Matrix3d& object_axes, double side) {
  // Tip z (along the fingers) points down the object's z axis; the closing
  // axis (tip y) lies along the object's ±y axis.
  Eigen::Matrix3d r;
  r.col(2) = -object_axes.col(2);
  r.col(1) = side * object_axes.col(1);
  r.col(0) = r.col(1).cross(r.col(2));
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = position;
  return t;
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

MotorCommand ProbePlan::command(std::uint64_t tick) const {
  std::uint64_t start = 0;
  const std::vector<Segment> plan = segments(*this);
  for (const Segment& segment : plan) {
    if (tick < start + segment.ticks || &segment == &plan.back()) {
      const double n = static_cast<double>(segment.ticks);
      const double tau = std::min(1.0, static_cast<double>(tick - start + 1) / n);
      const double duration = n * tick_s;
      // Minimum-jerk blend s(τ) = 10τ³ - 15τ⁴ + 6τ⁵ and its rate ds/dt, or for the lift a
      // constant rate 1/duration (the lifting agent's `lift` plan: a step in joint speed).
      const bool linear = segment.constant_speed;
      const double s = linear ? tau : tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
      const double ds = linear ? (tau < 1.0 ? 1.0 / duration : 0.0)
                               : 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration;
      MotorCommand command;
      command.gripper.action = segment.gripper;
      for (std::size_t k = 0; k < segment.from->size(); ++k) {
        const double a = (*segment.from)[k];
        const double b = (*segment.to)[k];
        JointCommand joint;
        joint.mode = JointMode::Position;
        joint.position = a + (b - a) * s;
        joint.velocity = (b - a) * ds;
        command.joints.push_back(joint);
      }
      return command;
    }
    start += segment.ticks;
  }
  return MotorCommand{};
}

ProbePlan make_probe_plan(const WorldConfig& config) {
  const ArmKinematics kinematics(ArmModel::from_urdf_file(config.urdf_path), config);
  ProbePlan plan;
  plan.tick_s = config.physics.dt * config.physics.substeps_per_tick;
  plan.q_start = config.initial_joint_positions;

  const Eigen::Isometry3d object = to_isometry(config.object.pose);
  const Eigen::Matrix3d axes = object.linear();
  // Grasp the object with the fingertips 40 % of its height above its bottom face.
  const Eigen::Vector3d grasp = object * Eigen::Vector3d(0.0, 0.0, -0.1 * config.object.size[2]);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();

  const auto solve = [&](const Eigen::Isometry3d& target, const std::vector<double>& seed, IkResult& out) {
    out = kinematics.solve_tip_ik(target, seed);
    return out.position_error < 1e-5 && out.orientation_error < 1e-4;
  };
  bool found = false;
  for (double side : {1.0, -1.0}) {
    IkResult pre;
    IkResult at;
    IkResult lift;
    if (!solve(tip_target(grasp + plan.approach_height * up, axes, side), plan.q_start, pre)) continue;
    if (!solve(tip_target(grasp, axes, side), to_std(pre.q), at)) continue;
    if (!solve(tip_target(grasp + plan.lift_height * up, axes, side), to_std(at.q), lift)) continue;
    const std::vector<double> q_pre = to_std(pre.q);
    double travel = 0.0;
    for (std::size_t k = 0; k < q_pre.size(); ++k) travel += std::abs(q_pre[k] - plan.q_start[k]);
    double best_travel = 0.0;
    if (found) {
      for (std::size_t k = 0; k < q_pre.size(); ++k) best_travel += std::abs(plan.q_pregrasp[k] - plan.q_start[k]);
    }
    if (!found || travel < best_travel) {
      plan.q_pregrasp = q_pre;
      plan.q_grasp = to_std(at.q);
      plan.q_lift = to_std(lift.q);
      found = true;
    }
  }
  if (!found) {
    throw std::runtime_error("make_probe_plan: inverse kinematics cannot reach a top grasp of the object at (" +
                             std::to_string(grasp.x()) + ", " + std::to_string(grasp.y()) + ", " +
                             std::to_string(grasp.z()) + ")");
  }

  const std::vector<Segment> plan_segments = segments(plan);
  plan.lift_start_tick = 0;
  for (std::size_t i = 0; i < kLiftSegment; ++i) plan.lift_start_tick += plan_segments[i].ticks;
  plan.total_ticks = 0;
  for (const Segment& segment : plan_segments) plan.total_ticks += segment.ticks;
  return plan;
}

}  // namespace lida::youbot
