#include "lida/youbot/world_adapter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <variant>

#include <lida/fields.hpp>
#include <lida/format.hpp>
#include <lida/messages.hpp>
#include <lida/plugin.hpp>
#include <lida/random.hpp>

#include "lida/youbot/arm_model.hpp"
#include "lida/youbot/probe.hpp"
#include "lida/youbot/probe_tool.hpp"

namespace lida::youbot {
namespace {

constexpr double kMaxDt = 1.0 / 240.0;

// The actuator channels of one arm joint, jN.<name>, in channel order: arm joint i's channel k
// has index i * kJointChannels.size() + k. The one place the order is written.
enum class JointChannel { Mode, Position, Velocity, Torque, TorqueLimit };
struct JointChannelSpec {
  JointChannel channel;
  const char* name;
  const char* unit;
  const char* description;  // after "<URDF joint>: "
};
constexpr std::array<JointChannelSpec, 5> kJointChannels{{
    {JointChannel::Mode, "mode", "", "0 position servo, 1 velocity motor, 2 torque (default 0)"},
    {JointChannel::Position, "position", "rad", "position-servo target (default: the initial angle)"},
    {JointChannel::Velocity, "velocity", "rad/s", "velocity-motor target, or the servo's feed-forward speed (default 0)"},
    {JointChannel::Torque, "torque", "N m", "torque in mode 2 (default 0)"},
    {JointChannel::TorqueLimit, "torque_limit", "N m",
     "actuator torque cap, ≥ 0; the URDF effort caps it too (default: the effort)"},
}};

double channel_value(const JointCommand& j, JointChannel channel) {
  switch (channel) {
    case JointChannel::Mode: return j.mode == JointMode::Position ? 0.0 : j.mode == JointMode::Velocity ? 1.0 : 2.0;
    case JointChannel::Position: return j.position;
    case JointChannel::Velocity: return j.velocity;
    case JointChannel::Torque: return j.torque;
    case JointChannel::TorqueLimit: return j.torque_limit;
  }
  return 0.0;
}

std::uint64_t noise_seed(std::uint64_t world_seed, std::uint64_t trial_seed) {
  std::uint64_t state = world_seed ^ hash_name("youbot.sensor_noise");
  state = splitmix64(state) ^ trial_seed;
  return splitmix64(state);
}

}  // namespace

Manifest YoubotLidaWorld::manifest() {
  const WorldConfig d;
  return ManifestBuilder("youbot", TypeKind::World,
                         "A KUKA youBot arm with a two-finger gripper on a fixed base beside a table with a box "
                         "to grasp and lift, simulated by Bullet (btMultiBody, double precision); the robot comes "
                         "from a URDF. Channels: docs/youbot_world.md.")
      .param_string("urdf", std::string(),
                    "robot description (URDF); a relative path is looked up against the directory of the file "
                    "that sets it, the current directory, then the bundled files (worlds/youbot/urdf in the source tree, "
                    "share/lida/youbot installed); empty: the bundled youbot_arm.urdf")
      .param_double("dt", d.physics.dt, 0.0, kMaxDt, "physics step; must be in (0, 1/240]", "s")
      .param_int("substeps_per_tick", d.physics.substeps_per_tick, 1, 1000,
                 "physics steps per agent tick (one tick lasts dt × substeps_per_tick)", "steps")
      .param_int("solver_iterations", d.physics.solver_iterations, 1, 1000,
                 "sequential-impulse solver iterations per step (the probe's slip of a 0.3 kg box: 0.09 mm at 50, "
                 "0.17 mm at 20, 0.5 mm at 10)")
      .param_double("solver_residual_threshold", d.physics.solver_residual_threshold, 0.0, 1.0,
                    "the solver stops early once an iteration's squared impulse change falls to this (0: never)",
                    "N^2 s^2")
      .param_choice("joint_friction", "constraint", {"constraint", "explicit"},
                    "the URDF's Coulomb friction f of the arm joints: constraint (a solver row per joint, |impulse| "
                    "<= f dt, exact stiction) or explicit (an applied torque -f clamp(qdot / v_s, -1, 1), v_s = f / "
                    "servo kd, no solver row); the fingers always use the constraint")
      .param_doubles("gravity", std::vector<double>(d.physics.gravity.begin(), d.physics.gravity.end()), -100.0,
                     100.0, "gravity vector (x, y, z), world z up", "m/s^2")
      .param_yaml("arm_base", false,
                  "pose of the URDF root link: {xyz: [x, y, z] m (default [0, 0, 0.1]), rpy: [roll, pitch, yaw] "
                  "rad (default [0, 0, 0])}")
      .param_string("tip_link", d.tip_link, "URDF link that carries the gripper tip frame")
      .param_doubles("tip_offset", std::vector<double>(d.tip_offset.begin(), d.tip_offset.end()), -10.0, 10.0,
                     "gripper tip (midpoint between the fingertips) in tip_link's frame", "m")
      .param_doubles("initial_joint_positions", d.initial_joint_positions, -100.0, 100.0,
                     "arm joint angles at reset, one per arm joint, inside the URDF limits (the default puts the "
                     "tip at (0.20, 0, 0.12) m pointing down)",
                     "rad")
      .param_double("link_friction", d.link_friction, 0.0, 10.0,
                    "friction coefficient of the arm's links other than the finger pads")
      .param_yaml("servo", false,
                  "position servo per arm joint: {kp: [N m/rad, ≥ 0] (default [25, 25, 15, 8, 0.3]), kd: "
                  "[N m s/rad, > 0] (default [3.42, 3.15, 2.57, 0.971, 0.0134]), gravity_compensation: bool (default "
                  "true; cancels the arm's own weight, not the payload's)}")
      .param_yaml("gripper", false,
                  "{finger_joints: [names] (default [gripper_finger_joint_l, gripper_finger_joint_r]), force: N "
                  "per finger in (0, finger effort] (default 10), speed: m/s in (0, finger velocity limit] "
                  "(default 0.05), friction: pad friction in [0, 10] (default 1), fixed_constraint_grasp: bool "
                  "(default false; attach the object rigidly once both fingers touch it)}")
      .param_yaml("table", false,
                  "static box: {size: [x, y, z] m (default [0.4, 0.6, 0.04]), pose: {xyz: m (default [0.32, 0, "
                  "-0.02]), rpy: rad}, friction: [0, 10] (default 0.5)}")
      .param_yaml("object", false,
                  "free box on the table: {size: [x, y, z] m (default [0.02, 0.02, 0.05]), mass: kg > 0 "
                  "(default 0.2; trial setting object.mass), friction: [0, 10] (default 1), pose: {xyz: m "
                  "(default [0.22, 0, 0.025]), rpy: rad}}")
      .param_yaml("noise", false,
                  "standard deviations of the sensor noise, 0 switches a channel's noise off: {joint_position: "
                  "rad (default 0.0005), joint_velocity: rad/s (0.005), gripper_opening: m (0.0001), "
                  "finger_force: N (0.05)}")
      .param_yaml("faults", false,
                  "what stops a trial: {max_joint_speed_ratio: ≥ 1 × URDF speed (default 2), max_finger_speed: "
                  "m/s (default 10), object_below_table_margin: m (default 0)}")
      .param_int("seed", static_cast<std::int64_t>(d.seed), 0, std::numeric_limits<std::int64_t>::max(),
                 "seeds the sensor noise, together with the trial's seed")
      .param_int("tone_tick", 0, 0, std::numeric_limits<std::int64_t>::max(),
                 "a stand-alone run's stop tone: the sensor tone reads 1 from this many ticks after each reset on "
                 "(0: never; experiments sound it with the signal tone)",
                 "ticks")
      .build();
}

const std::vector<std::string>& YoubotLidaWorld::trial_setting_names() {
  static const std::vector<std::string> names{"object.mass", "object.friction", "object.x", "object.y",
                                              "start.grasped"};
  return names;
}

void YoubotLidaWorld::configure(const Params& params, Diagnostics& diag) {
  ready_ = false;
  world_.reset();
  tone_tick_ = params.get_int("tone_tick");
  // The sensor seed and the tone do not reach the physics of the scripted grasp.
  physics_key_.clear();
  for (const std::string& name : params.order()) {
    if (name == "seed" || name == "tone_tick") continue;
    const ParamValue& v = params.values().at(name);
    std::ostringstream text;
    text << std::hexfloat;  // numbers exactly: two worlds share a start only if nothing differs
    if (const auto* d = std::get_if<double>(&v)) {
      text << *d;
    } else if (const auto* list = std::get_if<std::vector<double>>(&v)) {
      for (double x : *list) text << x << " ";
    } else {
      text << value_to_text(v);
    }
    physics_key_ += name + "=" + text.str() + "\n";
  }
  Diagnostics local;
  config_ = world_config_from_params(params, local);
  if (local.empty()) {
    try {
      world_ = std::make_unique<YoubotWorld>(config_);
    } catch (const std::exception& e) {
      local.add(params.error("", e.what()));
    }
  }
  diag.append(local);
  if (!local.empty()) return;

  const ArmKinematics& kin = world_->kinematics();
  const ArmModel& model = kin.model();
  arm_joint_names_ = kin.arm_joint_names();
  efforts_.clear();
  for (int dof : kin.arm_dofs()) efforts_.push_back(model.dof_joint(dof).effort);
  finger_links_.clear();
  for (const std::string& name : config_.gripper.finger_joints) {
    const JointSpec& j = model.joints()[static_cast<std::size_t>(model.joint_index(name))];
    finger_links_.push_back(model.links()[static_cast<std::size_t>(j.child_link)].name);
  }
  trial_config_ = config_;
  build_channels();
  ready_ = true;
}

void YoubotLidaWorld::build_channels() {
  sensors_.clear();
  actuators_.clear();
  truths_.clear();
  for (std::size_t i = 0; i < arm_joint_names_.size(); ++i) {
    const std::string j = "j" + std::to_string(i + 1);
    const std::string& urdf = arm_joint_names_[i];
    sensors_.push_back({j + ".position", "rad", "angle of " + urdf + " + noise.joint_position"});
    sensors_.push_back({j + ".velocity", "rad/s", "speed of " + urdf + " + noise.joint_velocity"});
  }
  sensors_.push_back({"gripper.opening", "m", "distance between the finger pads + noise.gripper_opening"});
  for (std::size_t k = 0; k < finger_links_.size(); ++k) {
    const std::string f = "finger" + std::to_string(k + 1);
    sensors_.push_back({f + ".contact", "", "1 when " + finger_links_[k] + " presses on something outside the arm, else 0"});
    sensors_.push_back({f + ".force", "N", "normal force on " + finger_links_[k] + " + noise.finger_force, at least 0"});
  }
  // What the experimenter shows (the signals below); last, so the body's indices stay put.
  sensors_.push_back({"tone", "", "1 while the experimenter's stop tone sounds, else 0"});
  sensors_.push_back({"feedback.tip_z", "m",
                      "the gripper-tip height the experimenter shows after a trial; NaN while nothing is shown"});
  signals_.clear();
  signals_.push_back({"tone", "", "1 sounds the stop tone, 0 stops it (sensor tone; 0 at reset)"});
  signals_.push_back({"feedback.tip_z", "m",
                      "shows the agent a gripper-tip height (sensor feedback.tip_z); NaN clears it (NaN at reset)"});

  for (std::size_t i = 0; i < arm_joint_names_.size(); ++i) {
    const std::string j = "j" + std::to_string(i + 1);
    for (const JointChannelSpec& c : kJointChannels)
      actuators_.push_back({j + "." + c.name, c.unit, arm_joint_names_[i] + ": " + c.description});
  }
  actuators_.push_back({"gripper.close", "", "1 closes the fingers, 0 opens them (≥ 0.5 counts as 1; default 0)"});
  actuators_.push_back({"gripper.force", "N", "squeeze per finger, ≥ 0; 0 uses gripper.force of the world (default 0)"});

  truths_.push_back({"time", "s", "simulated time since reset"});
  for (const char* a : {"x", "y", "z"}) truths_.push_back({std::string("tip.") + a, "m", "gripper tip position"});
  for (const char* a : {"qw", "qx", "qy", "qz"})
    truths_.push_back({std::string("tip.") + a, "", "gripper tip orientation (unit quaternion; z along the fingers)"});
  for (const char* a : {"x", "y", "z"}) truths_.push_back({std::string("object.") + a, "m", "object centre"});
  for (const char* a : {"qw", "qx", "qy", "qz"})
    truths_.push_back({std::string("object.") + a, "", "object orientation (unit quaternion)"});
  truths_.push_back({"object.lift", "m", "rise of the object centre above its height at reset"});
  truths_.push_back({"object.grasped", "", "1 while every finger presses on the object (or the fixed grasp holds it)"});
  truths_.push_back({"object.slip", "m",
                     "object displacement in the tip frame since the current grasp began (keeps its last value "
                     "once released)"});
  truths_.push_back({"object.table_contact", "", "1 while the object presses on the table"});
  truths_.push_back({"object.attached", "", "1 while the fixed-constraint grasp holds the object"});
  truths_.push_back({"gripper.opening", "m", "distance between the finger pads"});
  for (std::size_t k = 0; k < finger_links_.size(); ++k) {
    const std::string f = "finger" + std::to_string(k + 1);
    truths_.push_back({f + ".contact", "", "1 when " + finger_links_[k] + " presses on something outside the arm"});
    truths_.push_back({f + ".object_contact", "", "1 when " + finger_links_[k] + " presses on the object"});
    truths_.push_back({f + ".force", "N", "normal force on " + finger_links_[k] + " from outside the arm"});
  }
  truths_.push_back({"contacts", "", "number of contact points in the scene"});
  for (std::size_t i = 0; i < arm_joint_names_.size(); ++i) {
    const std::string j = "j" + std::to_string(i + 1);
    truths_.push_back({j + ".position", "rad", "true angle of " + arm_joint_names_[i]});
    truths_.push_back({j + ".velocity", "rad/s", "true speed of " + arm_joint_names_[i]});
    truths_.push_back({j + ".torque", "N m", "actuator torque of " + arm_joint_names_[i] + " in the last physics step"});
  }
}

void YoubotLidaWorld::reset(const TrialSettings& trial) {
  if (!ready_) return;  // configure() reported why
  WorldConfig c = config_;
  bool grasped = false;
  for (const auto& [name, value] : trial.values) {
    if (name == "object.mass") {
      c.object.mass = value;
    } else if (name == "object.friction") {
      c.object.friction = value;
    } else if (name == "object.x") {
      c.object.pose.xyz[0] = value;
    } else if (name == "object.y") {
      c.object.pose.xyz[1] = value;
    } else if (name == "start.grasped") {
      if (value != 0.0 && value != 1.0)
        throw ConfigError("youbot world: trial setting start.grasped must be 0 or 1, got " + format_short(value));
      grasped = value == 1.0;
    } else {
      const std::string hint = did_you_mean(name, trial_setting_names());
      std::string supported;
      for (const std::string& n : trial_setting_names()) supported += (supported.empty() ? "" : ", ") + n;
      throw ConfigError("youbot world: unknown trial setting '" + name + "'" + (hint.empty() ? "" : " " + hint) +
                        " (supported: " + supported + ")");
    }
  }
  if (const auto errors = validate(c); !errors.empty()) {
    std::string text;
    for (const std::string& e : errors) text += (text.empty() ? "" : "; ") + e;
    throw ConfigError("youbot world: the trial settings give an invalid world: " + text);
  }
  // Before the trial's world replaces the last one, so a failure leaves that one consistent.
  const std::shared_ptr<const GraspedStart> start = grasped ? grasped_start(c) : nullptr;
  const bool same = world_ && c.object.mass == trial_config_.object.mass &&
                    c.object.friction == trial_config_.object.friction &&
                    c.object.pose.xyz == trial_config_.object.pose.xyz;
  if (!same) {
    try {
      world_ = std::make_unique<YoubotWorld>(c);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("youbot world: the trial settings give an invalid world: ") + e.what());
    }
  }
  trial_config_ = c;
  trial_seed_ = trial.seed;
  const std::uint64_t seed = noise_seed(config_.seed, trial.seed);
  if (start != nullptr) {
    // A new Bullet world in the saved post-grasp state, holding the grasp.
    world_->restore_state(start->state, seed);
    set_command_values(start->state.command);
    object_rest_z_ = start->rest_z;
  } else {
    world_->reset(seed);  // rebuilds the Bullet world from scratch
    reset_command();
    object_rest_z_ = world_->ground_truth().object.position.z();
  }
  // object.slip is measured from the first tick at which every finger holds the object: for
  // start.grasped the restored state itself (the lift start, as the probe measures it).
  grasped_ = false;
  slip_ = 0.0;
  grasp_ref_.setZero();
  tone_ = 0.0;
  feedback_tip_z_ = std::numeric_limits<double>::quiet_NaN();
  trial_ticks_ = 0;
  update_cache();
}

std::shared_ptr<const YoubotLidaWorld::GraspedStart> YoubotLidaWorld::grasped_start(const WorldConfig& c) {
  // One entry per configuration, computed once: the first world to ask runs the script while
  // others asking for the same entry wait for it; other entries are not blocked meanwhile.
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const GraspedStart> start;
  };
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<Entry>> cache;
  std::ostringstream key;
  key << physics_key_ << "urdf_path=" << c.urdf_path << "\n";
  for (double v : {c.object.mass, c.object.friction, c.object.pose.xyz[0], c.object.pose.xyz[1], c.object.pose.xyz[2],
                   c.object.pose.rpy[0], c.object.pose.rpy[1], c.object.pose.rpy[2]})
    key << std::hexfloat << v << " ";
  std::shared_ptr<Entry> entry;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[key.str()];
    if (!slot) slot = std::make_shared<Entry>();
    entry = slot;
  }
  // A failure leaves the flag unset (call_once rethrows), so the next world tries again.
  std::call_once(entry->once, [&] { entry->start = script_grasp(c); });
  return entry->start;
}

std::shared_ptr<const YoubotLidaWorld::GraspedStart> YoubotLidaWorld::script_grasp(const WorldConfig& c) {
  ProbePlan plan;
  try {
    plan = make_probe_plan(c);
  } catch (const std::runtime_error& e) {
    throw ConfigError(std::string("youbot world: trial setting start.grasped: ") + e.what());
  }
  auto start = std::make_shared<GraspedStart>();
  try {
    // The probe's reach, descent, settling and closing in a world of its own; its sensor
    // noise does not reach the physics, so its seed does not matter.
    YoubotWorld script(c);
    start->rest_z = script.ground_truth().object.position.z();
    for (std::uint64_t tick = 0; tick < plan.lift_start_tick; ++tick) {
      script.set_command(plan.command(tick));
      script.advance();
    }
    start->state = script.save_state();
  } catch (const SimulationFault& e) {
    throw RuntimeError("youbot world (start.grasped, object.mass " + format_short(c.object.mass) +
                       " kg): the scripted reach and grasp failed: " + std::string(e.what()));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("youbot world: the trial settings give an invalid world: ") + e.what());
  }
  return start;
}

void YoubotLidaWorld::reset_command() {
  MotorCommand hold = world_->hold_command(config_.initial_joint_positions);
  hold.gripper = GripperCommand{GripperAction::Open, 0.0};
  set_command_values(hold);
}

// Makes `command` the one in force and the actuator channels its values. A torque limit above
// the URDF effort (e.g. the default infinity) becomes the effort, which caps it anyway.
void YoubotLidaWorld::set_command_values(const MotorCommand& command) {
  command_ = command;
  actuator_values_.assign(actuators_.size(), 0.0);
  for (std::size_t i = 0; i < command_.joints.size(); ++i) {
    JointCommand& j = command_.joints[i];
    j.torque_limit = std::min(j.torque_limit, efforts_[i]);
    for (std::size_t k = 0; k < kJointChannels.size(); ++k)
      actuator_values_[i * kJointChannels.size() + k] = channel_value(j, kJointChannels[k].channel);
  }
  const std::size_t arm = command_.joints.size() * kJointChannels.size();
  actuator_values_[arm] = command_.gripper.action == GripperAction::Close ? 1.0 : 0.0;
  actuator_values_[arm + 1] = command_.gripper.force;
}

void YoubotLidaWorld::signal(std::size_t index, double value) {
  if (!ready_) throw RuntimeError("youbot world: signal() before a successful configure()");
  if (index >= signals_.size()) {
    throw RuntimeError("youbot world: no signal " + std::to_string(index) + " (there are " +
                       std::to_string(signals_.size()) + ": tone, feedback.tip_z)");
  }
  if (index == 0) {
    if (value != 0.0 && value != 1.0) throw RuntimeError("youbot world: signal tone must be 0 or 1, got " + format_short(value));
    tone_ = value;
  } else {
    if (std::isinf(value))
      throw RuntimeError("youbot world: signal feedback.tip_z must be finite or NaN (clears it), got " + format_short(value));
    feedback_tip_z_ = value;
  }
  // The sensors show it from now on, not only from the next tick.
  if (sensor_values_.size() == sensors_.size()) {
    sensor_values_[sensors_.size() - 2] = tone_;
    sensor_values_[sensors_.size() - 1] = feedback_tip_z_;
  }
}

void YoubotLidaWorld::command(std::size_t index, double value) {
  if (!ready_) throw RuntimeError("youbot world: command() before a successful configure()");
  if (index >= actuators_.size()) {
    throw RuntimeError("youbot world: no actuator channel " + std::to_string(index) + " (there are " +
                       std::to_string(actuators_.size()) + ")");
  }
  const std::string& name = actuators_[index].name;
  if (!std::isfinite(value)) throw RuntimeError("youbot world: actuator " + name + " must be finite, got " + format_short(value));
  const std::size_t arm = command_.joints.size() * kJointChannels.size();
  if (index < arm) {
    JointCommand& j = command_.joints[index / kJointChannels.size()];
    switch (kJointChannels[index % kJointChannels.size()].channel) {
      case JointChannel::Mode: {
        const double r = std::round(value);
        if (std::abs(value - r) > 1e-9 || r < 0.0 || r > 2.0)
          throw RuntimeError("youbot world: actuator " + name +
                             " must be 0 (position), 1 (velocity) or 2 (torque), got " + format_short(value));
        j.mode = r == 0.0 ? JointMode::Position : r == 1.0 ? JointMode::Velocity : JointMode::Torque;
        value = r;
        break;
      }
      case JointChannel::Position: j.position = value; break;
      case JointChannel::Velocity: j.velocity = value; break;
      case JointChannel::Torque: j.torque = value; break;
      case JointChannel::TorqueLimit:
        if (value < 0.0) throw RuntimeError("youbot world: actuator " + name + " must be ≥ 0, got " + format_short(value));
        j.torque_limit = value;
        break;
    }
  } else if (index == arm) {
    command_.gripper.action = value >= 0.5 ? GripperAction::Close : GripperAction::Open;
  } else {
    if (value < 0.0) throw RuntimeError("youbot world: actuator " + name + " must be ≥ 0, got " + format_short(value));
    command_.gripper.force = value;
  }
  actuator_values_[index] = value;
}

void YoubotLidaWorld::fail(const std::string& what) const {
  throw RuntimeError("youbot world (trial seed " + std::to_string(trial_seed_) + ", object.mass " +
                     format_short(trial_config_.object.mass) + " kg): " + what);
}

void YoubotLidaWorld::advance() {
  if (!ready_ || !world_) throw RuntimeError("youbot world: advance() before a successful configure() and reset()");
  try {
    world_->set_command(command_);
    world_->advance();
  } catch (const SimulationFault& e) {
    fail(e.what());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  ++trial_ticks_;
  if (tone_tick_ > 0 && trial_ticks_ >= tone_tick_) tone_ = 1.0;
  update_cache();
}

void YoubotLidaWorld::update_cache() {
  const SensorReading& s = world_->sensors();
  sensor_values_.clear();
  for (std::size_t i = 0; i < s.joint_positions.size(); ++i) {
    sensor_values_.push_back(s.joint_positions[i]);
    sensor_values_.push_back(s.joint_velocities[i]);
  }
  sensor_values_.push_back(s.gripper_opening);
  for (const FingerContact& f : s.fingers) {
    sensor_values_.push_back(f.in_contact ? 1.0 : 0.0);
    sensor_values_.push_back(f.normal_force);
  }
  sensor_values_.push_back(tone_);
  sensor_values_.push_back(feedback_tip_z_);
  LIDA_ASSERT(sensor_values_.size() == sensors_.size(), "youbot sensor channels out of step");

  const GroundTruth g = world_->ground_truth();
  const std::size_t fingers = finger_links_.size();
  std::vector<bool> touching(fingers, false), on_object(fingers, false);
  std::vector<double> force(fingers, 0.0);
  bool on_table = false;
  const auto outside = [](const std::string& body) { return body == "object" || body == "table"; };
  for (const Contact& c : g.contacts) {
    const bool pressing = c.normal_force > 0.0;
    if (pressing && ((c.body_a == "object" && c.body_b == "table") || (c.body_a == "table" && c.body_b == "object")))
      on_table = true;
    for (std::size_t k = 0; k < fingers; ++k) {
      const bool a = c.body_a == finger_links_[k] && outside(c.body_b);
      const bool b = c.body_b == finger_links_[k] && outside(c.body_a);
      if (!a && !b) continue;
      force[k] += c.normal_force;
      if (!pressing) continue;
      touching[k] = true;
      if ((a && c.body_b == "object") || (b && c.body_a == "object")) on_object[k] = true;
    }
  }
  const bool grasped =
      g.object_attached || (fingers > 0 && std::all_of(on_object.begin(), on_object.end(), [](bool v) { return v; }));
  const Eigen::Vector3d in_tip = g.tip.orientation.conjugate() * (g.object.position - g.tip.position);
  if (grasped && !grasped_) {
    grasp_ref_ = in_tip;
    slip_ = 0.0;
  } else if (grasped) {
    slip_ = (in_tip - grasp_ref_).norm();
  }
  grasped_ = grasped;

  std::vector<double>& t = truth_values_;
  t.clear();
  t.push_back(g.time);
  for (int i = 0; i < 3; ++i) t.push_back(g.tip.position[i]);
  t.insert(t.end(), {g.tip.orientation.w(), g.tip.orientation.x(), g.tip.orientation.y(), g.tip.orientation.z()});
  for (int i = 0; i < 3; ++i) t.push_back(g.object.position[i]);
  t.insert(t.end(),
           {g.object.orientation.w(), g.object.orientation.x(), g.object.orientation.y(), g.object.orientation.z()});
  t.push_back(g.object.position.z() - object_rest_z_);
  t.push_back(grasped ? 1.0 : 0.0);
  t.push_back(slip_);
  t.push_back(on_table ? 1.0 : 0.0);
  t.push_back(g.object_attached ? 1.0 : 0.0);
  double opening = 0.0;
  for (double q : g.finger_positions) opening += q;
  t.push_back(opening);
  for (std::size_t k = 0; k < fingers; ++k) {
    t.push_back(touching[k] ? 1.0 : 0.0);
    t.push_back(on_object[k] ? 1.0 : 0.0);
    t.push_back(force[k]);
  }
  t.push_back(static_cast<double>(g.contacts.size()));
  for (std::size_t i = 0; i < g.joint_positions.size(); ++i) {
    t.push_back(g.joint_positions[i]);
    t.push_back(g.joint_velocities[i]);
    t.push_back(g.joint_torques[i]);
  }
  LIDA_ASSERT(truth_values_.size() == truths_.size(), "youbot truth channels out of step");
}

void YoubotLidaWorld::sense(std::vector<double>& out) const { out = sensor_values_; }

void YoubotLidaWorld::truth(std::vector<double>& out) const { out = truth_values_; }

namespace {
std::array<double, 3> position_of(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 4> rotation_of(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(r).normalized();
  return {q.w(), q.x(), q.y(), q.z()};
}
}  // namespace

std::vector<lida::SceneBody> YoubotLidaWorld::scene() const {
  std::vector<lida::SceneBody> out;
  if (!ready_ || !world_) return out;
  for (const BodyShape& b : world_->scene_bodies()) {
    lida::SceneBody body;
    body.name = b.name;
    // The youBot's orange links on a dark base, dark fingers, a wooden table, a blue box.
    switch (b.kind) {
      case BodyShape::Kind::Base: body.kind = "base", body.color = "#4a4f55"; break;
      case BodyShape::Kind::Link: body.kind = "link", body.color = "#f08a24"; break;
      case BodyShape::Kind::Finger: body.kind = "finger", body.color = "#2b2d30"; break;
      case BodyShape::Kind::Table: body.kind = "table", body.color = "#a77b4f"; break;
      case BodyShape::Kind::Object: body.kind = "object", body.color = "#2f7fd8"; break;
    }
    for (const auto& box : b.boxes)
      body.boxes.push_back({position_of(box.size), position_of(box.origin.translation()), rotation_of(box.origin.linear())});
    out.push_back(std::move(body));
  }
  return out;
}

void YoubotLidaWorld::scene_poses(std::vector<lida::ScenePose>& out) const {
  out.clear();
  if (!ready_ || !world_) return;
  world_->scene_poses(pose_scratch_);
  for (const Eigen::Isometry3d& t : pose_scratch_)
    out.push_back({position_of(t.translation()), rotation_of(t.linear())});
}

std::string YoubotLidaWorld::summary() const {
  if (!ready_ || !world_) return "youbot world: not configured";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(4);
  const auto truth_at = [&](const std::string& name) {
    for (std::size_t i = 0; i < truths_.size(); ++i)
      if (truths_[i].name == name) return truth_values_[i];
    return 0.0;
  };
  os << "youbot tick " << world_->tick() << " (t = " << world_->time() << " s" << (world_->faulted() ? ", faulted" : "")
     << "): tip at (" << truth_at("tip.x") << ", " << truth_at("tip.y") << ", " << truth_at("tip.z")
     << ") m; object (" << trial_config_.object.mass << " kg) at (" << truth_at("object.x") << ", "
     << truth_at("object.y") << ", " << truth_at("object.z") << ") m, lifted " << truth_at("object.lift") * 1000.0
     << " mm, " << (grasped_ ? "grasped" : "not grasped") << ", slip " << slip_ * 1000.0 << " mm; gripper "
     << (command_.gripper.action == GripperAction::Close ? "closing" : "open") << ", opening "
     << truth_at("gripper.opening") * 1000.0 << " mm";
  if (tone_ != 0.0) os << "; tone sounding";
  if (!std::isnan(feedback_tip_z_)) os << "; showing tip z " << feedback_tip_z_ << " m";
  return os.str();
}

}  // namespace lida::youbot

LIDA_PLUGIN(youbot_world, registry) {
  registry.add_world(lida::youbot::YoubotLidaWorld::manifest(),
                     [] { return std::make_unique<lida::youbot::YoubotLidaWorld>(); });
  lida::youbot::add_probe_tool(registry);
}
