#include "lida/youbot/probe.hpp"

#include "lida/youbot/arm_model.hpp"
#include "lida/youbot/kinematics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lida::youbot {
namespace {

nlohmann::json pose_json(const Pose& pose) {
  return {{"position", {pose.position.x(), pose.position.y(), pose.position.z()}},
          {"orientation_wxyz", {pose.orientation.w(), pose.orientation.x(), pose.orientation.y(), pose.orientation.z()}}};
}

nlohmann::json response_json(const std::vector<LiftSample>& samples) {
  nlohmann::json out = nlohmann::json::array();
  for (const LiftSample& s : samples)
    out.push_back({{"tick", s.tick}, {"commanded_tip_z_m", s.commanded_tip_z}, {"tip_z_m", s.tip_z},
                   {"object_z_m", s.object_z}, {"response_m", s.tip_z - s.commanded_tip_z}});
  return out;
}

nlohmann::json frames_json(const std::vector<LinkFrame>& frames) {
  nlohmann::json out = nlohmann::json::array();
  for (const LinkFrame& f : frames) {
    nlohmann::json frame = pose_json(f.pose);
    frame["name"] = f.name;
    out.push_back(frame);
  }
  return out;
}

}  // namespace

ProbeReport run_probe(const WorldConfig& config, std::vector<double> masses) {
  ProbeReport report;
  report.plan = make_probe_plan(config);
  const ProbePlan& plan = report.plan;
  for (double mass : masses) {
    WorldConfig trial = config;
    trial.object.mass = mass;
    YoubotWorld world(trial);
    if (report.arm_joint_names.empty()) {
      const ArmModel& model = world.kinematics().model();
      report.arm_joint_names = world.kinematics().arm_joint_names();
      for (const LinkSpec& link : model.links()) {
        report.link_names.push_back(link.name);
        report.link_parents.push_back(
            link.parent_joint < 0
                ? std::string()
                : model.links()[static_cast<std::size_t>(model.joints()[static_cast<std::size_t>(link.parent_joint)].parent_link)].name);
      }
      report.object_size = trial.object.size;
      report.table_top_z = world.table_top_z();
    }

    ProbeResult result;
    result.mass = mass;
    result.max_joint_torques.assign(static_cast<std::size_t>(world.num_arm_joints()), 0.0);
    const double rest_z = world.ground_truth().object.position.z();
    Eigen::Vector3d object_in_tip_at_lift = Eigen::Vector3d::Zero();

    result.damping_ratios = servo_damping_ratios(world.kinematics(), trial, plan.q_grasp, mass);

    const auto begin = std::chrono::steady_clock::now();
    for (std::uint64_t tick = 0; tick < plan.total_ticks; ++tick) {
      if (tick == plan.lift_start_tick) {
        const GroundTruth g = world.ground_truth();
        object_in_tip_at_lift = g.tip.isometry().inverse() * g.object.position;
      }
      const MotorCommand command = plan.command(tick);
      world.set_command(command);
      world.advance();
      if (tick >= plan.lift_start_tick && tick < plan.lift_start_tick + plan.response_ticks) {
        // After advance() number tick+1 the lift has acted for tick - lift_start_tick + 1 ticks.
        std::vector<double> q_cmd;
        for (const JointCommand& j : command.joints) q_cmd.push_back(j.position);
        const GroundTruth g = world.ground_truth();
        LiftSample sample;
        sample.tick = static_cast<std::int64_t>(tick - plan.lift_start_tick) + 1;
        sample.commanded_tip_z = world.kinematics().tip_pose(q_cmd).translation().z();
        sample.tip_z = g.tip.position.z();
        sample.object_z = g.object.position.z();
        result.lift_response.push_back(sample);
      }
      if (tick >= plan.lift_start_tick) {
        for (std::size_t k = 0; k < result.max_joint_torques.size(); ++k) {
          result.max_joint_torques[k] = std::max(result.max_joint_torques[k], world.tick_peak_torques()[k]);
        }
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();

    const GroundTruth g = world.ground_truth();
    result.object_height = g.object.position.z();
    result.object_lift = g.object.position.z() - rest_z;
    result.tip_height = g.tip.position.z();
    result.slip = (g.tip.isometry().inverse() * g.object.position - object_in_tip_at_lift).norm();
    result.max_joint_torque = *std::max_element(result.max_joint_torques.begin(), result.max_joint_torques.end());
    result.steps_per_second = static_cast<double>(world.physics_steps()) / seconds;
    result.joint_positions_at_top = g.joint_positions;
    result.link_frames_at_top = g.link_frames;
    result.tip_at_top = g.tip;
    result.object_at_top = g.object;
    report.results.push_back(result);
  }
  return report;
}

void write_probe_json(const ProbeReport& report, const std::string& path) {
  const ProbePlan& p = report.plan;
  nlohmann::json plan = {{"tick_s", p.tick_s},
                         {"settle_s", p.settle_s},
                         {"reach_s", p.reach_s},
                         {"descend_s", p.descend_s},
                         {"pre_close_s", p.pre_close_s},
                         {"close_s", p.close_s},
                         {"lift_s", p.lift_s},
                         {"lift_profile", "constant joint speed"},
                         {"response_ticks", p.response_ticks},
                         {"hold_s", p.hold_s},
                         {"approach_height_m", p.approach_height},
                         {"lift_height_m", p.lift_height},
                         {"q_start", p.q_start},
                         {"q_pregrasp", p.q_pregrasp},
                         {"q_grasp", p.q_grasp},
                         {"q_lift", p.q_lift}};
  nlohmann::json results = nlohmann::json::array();
  for (const ProbeResult& r : report.results) {
    results.push_back({{"mass_kg", r.mass},
                       {"object_height_m", r.object_height},
                       {"object_lift_m", r.object_lift},
                       {"tip_height_m", r.tip_height},
                       {"slip_m", r.slip},
                       {"max_joint_torque_Nm", r.max_joint_torque},
                       {"max_joint_torques_Nm", r.max_joint_torques},
                       {"steps_per_second", r.steps_per_second},
                       {"servo_damping_ratios", r.damping_ratios},
                       {"lift_response", response_json(r.lift_response)},
                       {"joint_positions_at_top_rad", r.joint_positions_at_top},
                       {"link_frames_at_top", frames_json(r.link_frames_at_top)},
                       {"tip_at_top", pose_json(r.tip_at_top)},
                       {"object_at_top", pose_json(r.object_at_top)}});
  }
  nlohmann::json parents = nlohmann::json::object();
  for (std::size_t i = 0; i < report.link_names.size(); ++i) parents[report.link_names[i]] = report.link_parents[i];
  const nlohmann::json doc = {{"arm_joint_names", report.arm_joint_names},
                              {"link_parents", parents},
                              {"object_size_m", report.object_size},
                              {"table_top_z_m", report.table_top_z},
                              {"plan", plan},
                              {"results", results}};
  std::ofstream out(path);
  if (!out) throw std::runtime_error("write_probe_json: cannot write " + path);
  out << doc.dump(2) << '\n';
}

std::string format_probe_table(const ProbeReport& report) {
  std::ostringstream out;
  out << std::fixed;
  out << std::setw(8) << "mass_kg" << std::setw(14) << "obj_lift_mm" << std::setw(12) << "obj_z_mm" << std::setw(11)
      << "tip_z_mm" << std::setw(10) << "slip_mm" << std::setw(14) << "max_tau_Nm" << std::setw(13) << "steps_per_s"
      << '\n';
  for (const ProbeResult& r : report.results) {
    out << std::setprecision(3) << std::setw(8) << r.mass << std::setw(14) << 1000.0 * r.object_lift
        << std::setw(12) << 1000.0 * r.object_height << std::setw(11) << 1000.0 * r.tip_height << std::setw(10)
        << 1000.0 * r.slip << std::setw(14) << r.max_joint_torque << std::setprecision(0) << std::setw(13)
        << r.steps_per_second << '\n';
  }
  if (!report.results.empty() && !report.results.front().damping_ratios.empty()) {
    out << "servo damping ratio at the grasp pose, (Kd + b) / (2 sqrt(Kp I)), per arm joint:\n" << std::setw(8) << "mass_kg";
    for (std::size_t k = 0; k < report.results.front().damping_ratios.size(); ++k)
      out << std::setw(9) << (k < report.arm_joint_names.size() ? "zeta_" + std::to_string(k + 1) : std::string("?"));
    out << '\n';
    for (const ProbeResult& r : report.results) {
      out << std::setprecision(3) << std::setw(8) << r.mass;
      for (double z : r.damping_ratios) out << std::setw(9) << z;
      out << '\n';
    }
  }
  if (!report.results.empty() && !report.results.front().lift_response.empty()) {
    // The tip's response to the load: true height minus where the servos are told to put it.
    const std::vector<std::int64_t> at = {1, 5, 10, 15, 20, 25, 30, 40, 50, 65};
    out << "lift response (tip z - commanded tip z, mm) after t ticks of the lift:\n" << std::setw(8) << "mass_kg";
    for (std::int64_t t : at) out << std::setw(8) << ("t=" + std::to_string(t));
    out << '\n';
    for (const ProbeResult& r : report.results) {
      out << std::setprecision(3) << std::setw(8) << r.mass << std::setprecision(2);
      for (std::int64_t t : at) {
        const auto it = std::find_if(r.lift_response.begin(), r.lift_response.end(),
                                     [t](const LiftSample& s) { return s.tick == t; });
        if (it == r.lift_response.end()) {
          out << std::setw(8) << "-";
        } else {
          out << std::setw(8) << 1000.0 * (it->tip_z - it->commanded_tip_z);
        }
      }
      out << '\n';
    }
  }
  return out.str();
}

}  // namespace lida::youbot
