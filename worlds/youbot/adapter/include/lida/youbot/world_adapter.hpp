#pragma once

// The youBot world behind the framework's world/motor-plant interface (lida::World), type
// name `youbot`. Channels, parameters and trial settings: docs/youbot_world.md.

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <lida/world.hpp>

#include "lida/youbot/config.hpp"
#include "lida/youbot/youbot_world.hpp"

namespace lida::youbot {

// Reads a WorldConfig from the validated parameters of a `youbot` world: the structured
// parameters are read with lida::Fields, the URDF path is resolved (see resolve_urdf_path),
// and lida::youbot::validate's messages become diagnostics pointing at the parameter (and the
// position inside it) they are about. Problems go to `diag`; the result is only meaningful
// when none were added.
WorldConfig world_config_from_params(const Params& params, Diagnostics& diag);

// Where the bundled files (youbot_arm.urdf, plot_pose.py) are: the source tree's
// worlds/youbot/{urdf,scripts} in a build tree, <prefix>/share/lida/youbot for an installed
// lida (found from the framework library's location, lida::bundled_path, so an installed lida
// never reads its source tree). Existing directories only.
std::vector<std::string> youbot_data_dirs();
// The first existing `name` in youbot_data_dirs(), or "".
std::string find_youbot_data_file(const std::string& name);

// Resolves a URDF reference: empty gives the bundled youbot_arm.urdf; an absolute path is
// used as it is; a relative one is looked up against `base_dir` (the directory of the file
// that set it), the current directory, then youbot_data_dirs(). Returns "" when nothing
// exists and lists what was tried in `tried`.
std::string resolve_urdf_path(const std::string& ref, const std::string& base_dir,
                              std::vector<std::string>& tried);

// The lida::World adapter. Sensors: what the body senses; actuators: the MotorCommand as flat
// channels, applied every tick; truths: the experimenter's view; signals: what the experimenter
// shows the agent (the stop tone, the result of a trial). A SimulationFault surfaces as
// lida::RuntimeError naming the trial and the tick.
//
// The trial setting `start.grasped` = 1 starts the trial from the state at the end of the
// scripted reach and grasp of make_probe_plan(trial config) (ticks [0, lift_start_tick)),
// computed once per object mass, friction and pose and restored with
// YoubotWorld::restore_state.
class YoubotLidaWorld final : public World {
 public:
  static Manifest manifest();
  // Trial settings (TrialSettings::values) that reset() understands.
  static const std::vector<std::string>& trial_setting_names();

  void configure(const Params& params, Diagnostics& diag) override;
  void reset(const TrialSettings& trial) override;
  void advance() override;
  const std::vector<Channel>& sensors() const override { return sensors_; }
  const std::vector<Channel>& actuators() const override { return actuators_; }
  const std::vector<Channel>& truths() const override { return truths_; }
  void sense(std::vector<double>& out) const override;
  void command(std::size_t index, double value) override;
  void truth(std::vector<double>& out) const override;
  std::string summary() const override;
  const std::vector<Channel>& signals() const override { return signals_; }
  void signal(std::size_t index, double value) override;
  // The Bullet scene (YoubotWorld::scene_bodies): the arm's links, the table and the object.
  std::vector<lida::SceneBody> scene() const override;
  void scene_poses(std::vector<lida::ScenePose>& out) const override;

  // The configuration read by configure() (before trial overrides).
  const WorldConfig& config() const { return config_; }
  // The value each actuator channel holds (as last sent, or as reset() left it), one per actuators().
  const std::vector<double>& actuator_values() const { return actuator_values_; }
  // The simulation of the current trial (null before the first reset or after a failed configure).
  const YoubotWorld* simulation() const { return world_.get(); }

 private:
  void build_channels();
  void reset_command();
  void set_command_values(const MotorCommand& command);

  // The post-grasp start of one trial configuration: the state after the scripted reach and
  // grasp, and the object's resting height at a normal reset.
  struct GraspedStart {
    WorldState state;
    double rest_z = 0.0;
  };
  // Shared by every world of the process with the same parameters (units on other threads
  // included): the scripted grasp is a pure function of the configuration.
  std::shared_ptr<const GraspedStart> grasped_start(const WorldConfig& c);
  static std::shared_ptr<const GraspedStart> script_grasp(const WorldConfig& c);
  void update_cache();
  [[noreturn]] void fail(const std::string& what) const;

  WorldConfig config_;
  bool ready_ = false;
  std::unique_ptr<YoubotWorld> world_;
  WorldConfig trial_config_;
  std::uint64_t trial_seed_ = 0;
  std::uint64_t trials_ = 0;

  std::vector<std::string> arm_joint_names_;
  std::vector<double> efforts_;            // per arm joint, N m
  std::vector<std::string> finger_links_;  // URDF link moved by each finger joint
  std::vector<Channel> sensors_, actuators_, truths_, signals_;

  MotorCommand command_;
  std::vector<double> actuator_values_;
  std::vector<double> sensor_values_;
  std::vector<double> truth_values_;
  mutable std::vector<Eigen::Isometry3d> pose_scratch_;

  double object_rest_z_ = 0.0;
  bool grasped_ = false;
  Eigen::Vector3d grasp_ref_ = Eigen::Vector3d::Zero();  // object position in the tip frame at grasp
  double slip_ = 0.0;

  std::int64_t tone_tick_ = 0;    // param tone_tick: the scheduled tone of a stand-alone run
  std::int64_t trial_ticks_ = 0;  // advances since the last reset
  double tone_ = 0.0;                                                // the `tone` signal
  double feedback_tip_z_ = std::numeric_limits<double>::quiet_NaN();  // the `feedback.tip_z` signal
  // Every parameter that reaches the physics, as text (set by configure()); with the trial's
  // object settings it keys the process-wide cache of grasped starts.
  std::string physics_key_;
};

}  // namespace lida::youbot
