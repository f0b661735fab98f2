#include "lida/youbot/youbot_world.hpp"

#include "bullet_scene.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace lida::youbot {
namespace {

constexpr double kPi = 3.14159265358979323846;

ArmModel load_validated(const WorldConfig& config) {
  const auto report = [](const std::vector<std::string>& errors) {
    if (errors.empty()) return;
    std::string message = "invalid youBot world configuration:";
    for (const std::string& e : errors) message += "\n  " + e;
    throw std::invalid_argument(message);
  };
  report(validate(config));
  ArmModel model = ArmModel::from_urdf_file(config.urdf_path);
  report(validate(config, model));
  return model;
}

Eigen::Isometry3d to_eigen(const btTransform& t) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  const btQuaternion q = t.getRotation();
  e.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  e.translation() = Eigen::Vector3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
  return e;
}

Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

bool finite(const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::string fmt(double v, int precision = 4) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(precision);
  out << v;
  return out.str();
}

// The joint controllers never ask a joint to move past its stop: a target
// velocity is clamped so that one step ends at the limit at most. Bullet's
// joint-limit constraint cannot reliably overpower a joint motor pushing
// into the stop (the motor rows win the sequential-impulse iteration for
// some constraint orders), so the limit is respected where it is commanded.
double within_limits(const JointSpec& joint, double q, double v, double dt) {
  if (!joint.has_limits()) return v;
  return std::clamp(v, (joint.lower - q) / dt, (joint.upper - q) / dt);
}

bool is_finger_body(const btCollisionObject* body, int finger_body) {
  return body->getUserIndex() == static_cast<int>(detail::BodyKind::Arm) && body->getUserIndex2() == finger_body;
}

}  // namespace

SimulationFault::SimulationFault(std::uint64_t tick, const std::string& what)
    : std::runtime_error("simulation fault at tick " + std::to_string(tick) + ": " + what), tick_(tick) {}

YoubotWorld::YoubotWorld(WorldConfig config)
    : config_(std::move(config)), kinematics_(load_validated(config_), config_) {
  const ArmModel& model = kinematics_.model();
  friction_speed_.assign(static_cast<std::size_t>(model.num_dofs()), 1.0);
  const std::vector<int>& arm_dofs = kinematics_.arm_dofs();
  for (std::size_t k = 0; k < arm_dofs.size(); ++k) {
    friction_speed_[static_cast<std::size_t>(arm_dofs[k])] =
        joint_friction_speed(model.dof_joint(arm_dofs[k]).friction, config_.servo.kd[k]);
  }
  reset(config_.seed);
}

YoubotWorld::~YoubotWorld() = default;

double YoubotWorld::time() const { return static_cast<double>(tick_) * tick_duration(); }

double YoubotWorld::table_top_z() const { return scene_->table_top_z; }

void YoubotWorld::reset(std::uint64_t seed) {
  const ArmModel& model = kinematics_.model();
  Eigen::VectorXd q = kinematics_.full_q(config_.initial_joint_positions);
  for (int d : kinematics_.finger_dofs()) q[d] = model.dof_joint(d).upper;
  scene_.reset();
  scene_ = std::make_unique<detail::BulletScene>(model, config_, kinematics_.finger_dofs(), q);
  q_scratch_ = q;
  finger_touching_.assign(scene_->finger_bodies.size(), false);
  rng_.seed(seed);
  tick_ = 0;
  physics_steps_ = 0;
  fault_message_.clear();
  restored_contacts_ = false;
  saved_contacts_.clear();
  saved_finger_forces_.clear();
  const auto n = static_cast<std::size_t>(num_arm_joints());
  tick_peak_torques_.assign(n, 0.0);
  last_torques_.assign(n, 0.0);
  command_ = MotorCommand{};
  command_ = hold_command(config_.initial_joint_positions);
  update_sensors();
}

MotorCommand YoubotWorld::hold_command(const std::vector<double>& arm_q) const {
  if (arm_q.size() != static_cast<std::size_t>(num_arm_joints())) {
    throw std::invalid_argument("hold_command: expected " + std::to_string(num_arm_joints()) +
                                " joint angles, got " + std::to_string(arm_q.size()));
  }
  MotorCommand command;
  command.gripper = command_.gripper;
  for (double q : arm_q) {
    JointCommand joint;
    joint.mode = JointMode::Position;
    joint.position = q;
    command.joints.push_back(joint);
  }
  return command;
}

void YoubotWorld::set_command(const MotorCommand& command) {
  check_command(command);
  command_ = command;
}

void YoubotWorld::check_command(const MotorCommand& command) const {
  if (command.joints.size() != static_cast<std::size_t>(num_arm_joints())) {
    throw std::invalid_argument("MotorCommand: expected " + std::to_string(num_arm_joints()) +
                                " joint commands, got " + std::to_string(command.joints.size()));
  }
  const std::vector<std::string> names = kinematics_.arm_joint_names();
  for (std::size_t k = 0; k < command.joints.size(); ++k) {
    const JointCommand& j = command.joints[k];
    const std::string where = "MotorCommand joint '" + names[k] + "': ";
    if (!std::isfinite(j.position) || !std::isfinite(j.velocity) || !std::isfinite(j.torque)) {
      throw std::invalid_argument(where + "position, velocity and torque must be finite");
    }
    if (!(j.torque_limit >= 0.0)) throw std::invalid_argument(where + "torque_limit must be non-negative");
  }
  if (!std::isfinite(command.gripper.force) || command.gripper.force < 0.0) {
    throw std::invalid_argument("MotorCommand gripper: force must be finite and non-negative");
  }
}

WorldState YoubotWorld::save_state() const {
  if (faulted()) {
    throw SimulationFault(tick_ + 1, "no state to save: the world faulted and needs reset() (" + fault_message_ + ")");
  }
  WorldState s;
  s.tick = tick_;
  s.time = time();
  s.physics_steps = physics_steps_;
  for (int d : kinematics_.arm_dofs()) {
    s.arm_positions.push_back(scene_->joint_position(d));
    s.arm_velocities.push_back(scene_->joint_velocity(d));
  }
  for (int d : kinematics_.finger_dofs()) {
    s.finger_positions.push_back(scene_->joint_position(d));
    s.finger_velocities.push_back(scene_->joint_velocity(d));
  }
  // Bullet's own numbers, element by element (no round trip through a quaternion).
  const btRigidBody& object = *scene_->object;
  const btTransform& pose = object.getCenterOfMassTransform();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s.object_pose.matrix()(r, c) = pose.getBasis()[r][c];
  s.object_pose.translation() = to_eigen(pose.getOrigin());
  s.object_linear_velocity = to_eigen(object.getLinearVelocity());
  s.object_angular_velocity = to_eigen(object.getAngularVelocity());
  s.command = command_;
  s.finger_touching = finger_touching_;
  if (restored_contacts_) {
    s.finger_forces = saved_finger_forces_;
    s.contacts = saved_contacts_;
  } else {
    for (std::size_t f = 0; f < scene_->finger_bodies.size(); ++f) s.finger_forces.push_back(finger_normal_force(f));
    s.contacts = scene_contacts();
  }
  s.joint_torques = last_torques_;
  s.tick_peak_torques = tick_peak_torques_;
  s.object_attached = scene_->object_attached();
  if (s.object_attached) {
    s.attach_pivot = to_eigen(scene_->grasp->getPivotInA());
    const btMatrix3x3& frame = scene_->grasp->getFrameInA();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s.attach_frame(r, c) = frame[r][c];
  }
  return s;
}

void YoubotWorld::restore_state(const WorldState& state, std::uint64_t seed) {
  const ArmModel& model = kinematics_.model();
  const std::vector<int>& arm_dofs = kinematics_.arm_dofs();
  const std::vector<int>& finger_dofs = kinematics_.finger_dofs();
  const std::size_t arm_n = arm_dofs.size();
  const std::size_t finger_n = finger_dofs.size();
  const auto size_error = [](const std::string& what, std::size_t want, std::size_t got) {
    throw std::invalid_argument("restore_state: " + what + ": expected " + std::to_string(want) + " entries, got " +
                                std::to_string(got));
  };
  const auto check = [&](const std::vector<double>& v, std::size_t want, const std::string& what) {
    if (v.size() != want) size_error(what, want, v.size());
    for (double x : v)
      if (!std::isfinite(x)) throw std::invalid_argument("restore_state: " + what + " must be finite");
  };
  check(state.arm_positions, arm_n, "arm_positions");
  check(state.arm_velocities, arm_n, "arm_velocities");
  check(state.finger_positions, finger_n, "finger_positions");
  check(state.finger_velocities, finger_n, "finger_velocities");
  check(state.finger_forces, finger_n, "finger_forces");
  check(state.joint_torques, arm_n, "joint_torques");
  check(state.tick_peak_torques, arm_n, "tick_peak_torques");
  if (state.finger_touching.size() != finger_n) size_error("finger_touching", finger_n, state.finger_touching.size());
  if (!state.object_pose.matrix().allFinite() || !state.object_linear_velocity.allFinite() ||
      !state.object_angular_velocity.allFinite() || !state.attach_pivot.allFinite() || !state.attach_frame.allFinite()) {
    throw std::invalid_argument("restore_state: the object's pose and velocities must be finite");
  }
  check_command(state.command);

  // A new Bullet world, as reset() builds it, with the arm at the saved joint positions.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_dofs());
  for (std::size_t k = 0; k < arm_n; ++k) q[arm_dofs[k]] = state.arm_positions[k];
  for (std::size_t f = 0; f < finger_n; ++f) q[finger_dofs[f]] = state.finger_positions[f];
  scene_.reset();
  scene_ = std::make_unique<detail::BulletScene>(model, config_, finger_dofs, q);
  btMultiBody& arm = *scene_->arm;
  for (std::size_t k = 0; k < arm_n; ++k)
    arm.setJointVel(scene_->dof_link[static_cast<std::size_t>(arm_dofs[k])], state.arm_velocities[k]);
  for (std::size_t f = 0; f < finger_n; ++f)
    arm.setJointVel(scene_->dof_link[static_cast<std::size_t>(finger_dofs[f])], state.finger_velocities[f]);

  btRigidBody& object = *scene_->object;
  btMatrix3x3 basis;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) basis[r][c] = state.object_pose.matrix()(r, c);
  const Eigen::Vector3d p = state.object_pose.translation();
  object.setCenterOfMassTransform(btTransform(basis, btVector3(p.x(), p.y(), p.z())));
  object.setLinearVelocity(btVector3(state.object_linear_velocity.x(), state.object_linear_velocity.y(),
                                     state.object_linear_velocity.z()));
  object.setAngularVelocity(btVector3(state.object_angular_velocity.x(), state.object_angular_velocity.y(),
                                      state.object_angular_velocity.z()));
  if (state.object_attached) {
    btMatrix3x3 frame;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) frame[r][c] = state.attach_frame(r, c);
    const Eigen::Vector3d& a = state.attach_pivot;
    const int body = scene_->link_body[static_cast<std::size_t>(kinematics_.tip_link())];
    scene_->grasp = std::make_unique<btMultiBodyFixedConstraint>(&arm, body, &object, btVector3(a.x(), a.y(), a.z()),
                                                                 btVector3(0, 0, 0), frame, btMatrix3x3::getIdentity());
    scene_->world->addMultiBodyConstraint(scene_->grasp.get());
  }
  // As at reset: link and collider transforms from the restored joint positions.
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  arm.forwardKinematics(world_to_local, local_origin);
  arm.updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  scene_->world->updateSingleAabb(&object);

  q_scratch_ = q;
  finger_touching_ = state.finger_touching;
  rng_.seed(seed);
  tick_ = state.tick;
  physics_steps_ = state.physics_steps;
  fault_message_.clear();
  last_torques_ = state.joint_torques;
  tick_peak_torques_ = state.tick_peak_torques;
  command_ = state.command;
  restored_contacts_ = true;
  saved_contacts_ = state.contacts;
  saved_finger_forces_ = state.finger_forces;
  update_sensors();
}

void YoubotWorld::advance() {
  if (faulted()) {
    throw SimulationFault(tick_ + 1, "the world faulted earlier and needs reset() (" + fault_message_ + ")");
  }
  restored_contacts_ = false;  // from the first physics step on, Bullet's manifolds are the contacts
  saved_contacts_.clear();
  saved_finger_forces_.clear();
  std::fill(tick_peak_torques_.begin(), tick_peak_torques_.end(), 0.0);
  for (int s = 0; s < config_.physics.substeps_per_tick; ++s) {
    physics_substep();
    ++physics_steps_;
    check_faults(s);
  }
  ++tick_;
  update_sensors();
}

void YoubotWorld::physics_substep() {
  const ArmModel& model = kinematics_.model();
  const double dt = config_.physics.dt;
  btMultiBody& arm = *scene_->arm;
  for (int d = 0; d < model.num_dofs(); ++d) q_scratch_[d] = scene_->joint_position(d);

  Eigen::VectorXd gravity_torque;
  if (config_.servo.gravity_compensation) {
    const Eigen::Vector3d g(config_.physics.gravity[0], config_.physics.gravity[1], config_.physics.gravity[2]);
    gravity_torque = model.gravity_compensation(kinematics_.base(), q_scratch_, g);
  } else {
    gravity_torque = Eigen::VectorXd::Zero(model.num_dofs());
  }

  const bool explicit_friction = config_.physics.joint_friction == JointFriction::Explicit;
  const std::vector<int>& arm_dofs = kinematics_.arm_dofs();
  for (std::size_t k = 0; k < arm_dofs.size(); ++k) {
    const int d = arm_dofs[k];
    const JointSpec& joint = model.dof_joint(d);
    const JointCommand& cmd = command_.joints[k];
    const int link = scene_->dof_link[static_cast<std::size_t>(d)];
    btMultiBodyJointMotor& motor = *scene_->motors[static_cast<std::size_t>(d)];
    const double q = q_scratch_[d];
    const double qd = scene_->joint_velocity(d);
    const double tau_max = std::min(cmd.torque_limit, joint.effort);
    const double v_max = joint.velocity;
    double tau = 0.0;
    // Velocity mode: the motor is the servo. Otherwise it is the constraint friction, or
    // leaves the solve for an applied friction torque.
    scene_->set_motor_active(d, cmd.mode == JointMode::Velocity || !explicit_friction);
    const double friction =
        explicit_friction && cmd.mode != JointMode::Velocity
            ? explicit_joint_friction(joint.friction, friction_speed_[static_cast<std::size_t>(d)], qd)
            : 0.0;
    switch (cmd.mode) {
      case JointMode::Position: {
        const double kp = config_.servo.kp[k];
        const double kd = config_.servo.kd[k];
        // Kp (q_d - q) + Kd (q̇_d - q̇) written as a velocity loop so the joint
        // never demands more than its rated speed.
        const double v_ff = std::clamp(cmd.velocity, -v_max, v_max);
        const double v_star =
            within_limits(joint, q, std::clamp(v_ff + (kp / kd) * (cmd.position - q), -v_max, v_max), dt);
        tau = std::clamp(kd * (v_star - qd) + gravity_torque[d], -tau_max, tau_max);
        motor.setVelocityTarget(0.0, 1.0);
        motor.setMaxAppliedImpulse(joint.friction * dt);
        break;
      }
      case JointMode::Velocity:
        motor.setVelocityTarget(within_limits(joint, q, std::clamp(cmd.velocity, -v_max, v_max), dt), 1.0);
        motor.setMaxAppliedImpulse(tau_max * dt);
        break;
      case JointMode::Torque:
        tau = std::clamp(cmd.torque, -tau_max, tau_max);
        motor.setVelocityTarget(0.0, 1.0);
        motor.setMaxAppliedImpulse(joint.friction * dt);
        break;
    }
    last_torques_[k] = tau;
    arm.addJointTorque(link, tau + friction - joint.damping * qd);
  }
  apply_gripper();
  if (config_.gripper.fixed_constraint_grasp) update_fixed_grasp();

  scene_->step(dt);
  update_finger_contacts();

  for (std::size_t k = 0; k < arm_dofs.size(); ++k) {
    if (command_.joints[k].mode == JointMode::Velocity) {
      last_torques_[k] = scene_->motors[static_cast<std::size_t>(arm_dofs[k])]->getAppliedImpulse(0) / dt;
    }
    tick_peak_torques_[k] = std::max(tick_peak_torques_[k], std::abs(last_torques_[k]));
  }
}

void YoubotWorld::apply_gripper() {
  const ArmModel& model = kinematics_.model();
  const double dt = config_.physics.dt;
  const double requested = command_.gripper.force > 0.0 ? command_.gripper.force : config_.gripper.force;
  const bool closing = command_.gripper.action == GripperAction::Close;
  const std::vector<int>& fingers = kinematics_.finger_dofs();
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    const int d = fingers[f];
    const JointSpec& joint = model.dof_joint(d);
    const int link = scene_->dof_link[static_cast<std::size_t>(d)];
    btMultiBodyJointMotor& motor = *scene_->motors[static_cast<std::size_t>(d)];
    const double q = scene_->joint_position(d);
    const double qd = scene_->joint_velocity(d);
    const double force = std::min(requested, joint.effort);
    if (closing && finger_touching_[f]) {
      // Pad on the object: force control. An applied joint force enters the
      // contact solve exactly, so the pad presses with `force`; a saturated
      // velocity motor would reach its bound only after many solver
      // iterations (each adds about m_finger × v to its impulse). If the
      // object slips out, the next step is back under speed control.
      motor.setVelocityTarget(0.0, 1.0);
      motor.setMaxAppliedImpulse(joint.friction * dt);
      scene_->arm->addJointTorque(link, -force - joint.damping * qd);
    } else {
      // Free travel: velocity control at the gripper speed, force-capped.
      const double direction = closing ? -1.0 : 1.0;
      motor.setVelocityTarget(within_limits(joint, q, direction * config_.gripper.speed, dt), 1.0);
      motor.setMaxAppliedImpulse(force * dt);
      scene_->arm->addJointTorque(link, -joint.damping * qd);
    }
  }
}

void YoubotWorld::update_finger_contacts() {
  std::fill(finger_touching_.begin(), finger_touching_.end(), false);
  const int n = scene_->dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = scene_->dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool a_arm = a->getUserIndex() == static_cast<int>(detail::BodyKind::Arm);
    const bool b_arm = b->getUserIndex() == static_cast<int>(detail::BodyKind::Arm);
    if (a_arm == b_arm) continue;
    const int body = a_arm ? a->getUserIndex2() : b->getUserIndex2();
    for (std::size_t f = 0; f < scene_->finger_bodies.size(); ++f) {
      if (scene_->finger_bodies[f] != body) continue;
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        finger_touching_[f] = finger_touching_[f] || manifold->getContactPoint(p).getDistance() <= 0.0;
      }
    }
  }
}

void YoubotWorld::update_fixed_grasp() {
  if (command_.gripper.action == GripperAction::Open) {
    scene_->detach_object();
    return;
  }
  if (scene_->object_attached() || scene_->finger_bodies.empty()) return;
  for (std::size_t f = 0; f < scene_->finger_bodies.size(); ++f) {
    bool touching = false;
    const int n = scene_->dispatcher->getNumManifolds();
    for (int m = 0; m < n && !touching; ++m) {
      const btPersistentManifold* manifold = scene_->dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = manifold->getBody0();
      const btCollisionObject* b = manifold->getBody1();
      const bool pair = (is_finger_body(a, scene_->finger_bodies[f]) && b == scene_->object.get()) ||
                        (is_finger_body(b, scene_->finger_bodies[f]) && a == scene_->object.get());
      if (!pair) continue;
      for (int p = 0; p < manifold->getNumContacts(); ++p) touching = touching || manifold->getContactPoint(p).getDistance() <= 0.0;
    }
    if (!touching) return;
  }
  scene_->attach_object(scene_->link_body[static_cast<std::size_t>(kinematics_.tip_link())]);
}

void YoubotWorld::check_faults(int substep) {
  const ArmModel& model = kinematics_.model();
  const std::uint64_t tick = tick_ + 1;
  const auto fault = [&](const std::string& what) {
    // Formatted only on a fault: this runs after every physics step.
    const double t = static_cast<double>(physics_steps_) * config_.physics.dt;
    const std::string where = "t = " + fmt(t) + " s, physics step " + std::to_string(substep + 1) + " of " +
                              std::to_string(config_.physics.substeps_per_tick) + ": ";
    fault_message_ = where + what;
    throw SimulationFault(tick, where + what);
  };
  const std::vector<int>& fingers = kinematics_.finger_dofs();
  for (int d = 0; d < model.num_dofs(); ++d) {
    const JointSpec& joint = model.dof_joint(d);
    const double q = scene_->joint_position(d);
    const double qd = scene_->joint_velocity(d);
    if (!std::isfinite(q) || !std::isfinite(qd)) {
      fault("non-finite state: joint '" + joint.name + "' position " + fmt(q) + ", velocity " + fmt(qd));
    }
    const bool finger = std::find(fingers.begin(), fingers.end(), d) != fingers.end();
    const char* unit = joint.type == JointType::Prismatic ? " m/s" : " rad/s";
    if (finger) {
      if (std::abs(qd) > config_.faults.max_finger_speed) {
        fault("finger joint '" + joint.name + "' moves at " + fmt(qd, 3) + unit + ", beyond the bound " +
              fmt(config_.faults.max_finger_speed, 3) + unit + "; the simulation is unstable");
      }
      continue;
    }
    const double bound = config_.faults.max_joint_speed_ratio * joint.velocity;
    if (std::abs(qd) > bound) {
      fault("joint '" + joint.name + "' moves at " + fmt(qd, 3) + unit + ", beyond the physical bound " +
            fmt(bound, 3) + unit + " (" + fmt(config_.faults.max_joint_speed_ratio, 2) + " x its URDF limit " +
            fmt(joint.velocity, 3) + unit +
            "); the arm is out of control or the simulation is unstable (check commands, servo gains and dt)");
    }
  }
  const btRigidBody& object = *scene_->object;
  const btTransform& pose = object.getCenterOfMassTransform();
  if (!finite(pose.getOrigin()) || !finite(object.getLinearVelocity()) || !finite(object.getAngularVelocity()) ||
      !std::isfinite(pose.getRotation().w())) {
    fault("non-finite state: object pose or velocity");
  }
  const double z = pose.getOrigin().z();
  const double floor = scene_->table_top_z - config_.faults.object_below_table_margin;
  if (z < floor) {
    fault("object centre z = " + fmt(z) + " m is below the table top z = " + fmt(scene_->table_top_z) +
          " m by more than " + fmt(config_.faults.object_below_table_margin) +
          " m; it fell off or through the table");
  }
}

double YoubotWorld::gaussian(double stddev) {
  // Box-Muller on 53-bit uniforms, so a seed gives the same numbers with any
  // standard library: z = sqrt(-2 ln u1) cos(2 pi u2), u1 in (0, 1].
  const double u1 = 1.0 - static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  return stddev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

double YoubotWorld::finger_normal_force(std::size_t finger) const {
  const int body = scene_->finger_bodies[finger];
  double impulse = 0.0;
  const int n = scene_->dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = scene_->dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool a_finger = is_finger_body(a, body);
    const bool b_finger = is_finger_body(b, body);
    if (!a_finger && !b_finger) continue;
    const btCollisionObject* other = a_finger ? b : a;
    if (other->getUserIndex() == static_cast<int>(detail::BodyKind::Arm)) continue;
    for (int p = 0; p < manifold->getNumContacts(); ++p) impulse += manifold->getContactPoint(p).getAppliedImpulse();
  }
  return impulse / config_.physics.dt;
}

void YoubotWorld::update_sensors() {
  const std::vector<int>& arm_dofs = kinematics_.arm_dofs();
  SensorReading& s = sensors_;
  s.tick = tick_;
  s.time = time();
  s.joint_positions.resize(arm_dofs.size());
  s.joint_velocities.resize(arm_dofs.size());
  for (std::size_t k = 0; k < arm_dofs.size(); ++k) {
    s.joint_positions[k] = scene_->joint_position(arm_dofs[k]) + gaussian(config_.noise.joint_position);
    s.joint_velocities[k] = scene_->joint_velocity(arm_dofs[k]) + gaussian(config_.noise.joint_velocity);
  }
  double opening = 0.0;
  for (int d : kinematics_.finger_dofs()) opening += scene_->joint_position(d);
  s.gripper_opening = opening + gaussian(config_.noise.gripper_opening);
  s.fingers.resize(scene_->finger_bodies.size());
  for (std::size_t f = 0; f < s.fingers.size(); ++f) {
    const double force = restored_contacts_ ? saved_finger_forces_[f] : finger_normal_force(f);
    s.fingers[f].in_contact = force > 0.0;
    s.fingers[f].normal_force = std::max(0.0, force + gaussian(config_.noise.finger_force));
  }
}

GroundTruth YoubotWorld::ground_truth() const {
  if (faulted()) {
    throw SimulationFault(tick_ + 1, "no ground truth: the world faulted and needs reset() (" + fault_message_ + ")");
  }
  const ArmModel& model = kinematics_.model();
  GroundTruth g;
  g.tick = tick_;
  g.time = time();
  for (int d : kinematics_.arm_dofs()) {
    g.joint_positions.push_back(scene_->joint_position(d));
    g.joint_velocities.push_back(scene_->joint_velocity(d));
  }
  g.joint_torques = last_torques_;
  for (int d : kinematics_.finger_dofs()) g.finger_positions.push_back(scene_->joint_position(d));

  const std::vector<btTransform> bodies = scene_->body_frames();
  std::vector<Eigen::Isometry3d> link_world(model.links().size());
  for (std::size_t i = 0; i < model.links().size(); ++i) {
    link_world[i] = to_eigen(bodies[static_cast<std::size_t>(scene_->link_body[i] + 1)]) * scene_->link_in_body[i];
    g.link_frames.push_back({model.links()[i].name, Pose::from_isometry(link_world[i])});
  }
  g.tip = Pose::from_isometry(link_world[static_cast<std::size_t>(kinematics_.tip_link())] * kinematics_.tip_offset());

  const btRigidBody& object = *scene_->object;
  g.object = Pose::from_isometry(to_eigen(object.getCenterOfMassTransform()));
  g.object_linear_velocity = to_eigen(object.getLinearVelocity());
  g.object_attached = scene_->object_attached();
  g.contacts = restored_contacts_ ? saved_contacts_ : scene_contacts();
  return g;
}

namespace {
BodyShape::Box box_of(const btCollisionShape& shape, const Eigen::Isometry3d& origin) {
  // A btBoxShape keeps its margin inside the half extents it was built with.
  const auto& box = static_cast<const btBoxShape&>(shape);
  return BodyShape::Box{2.0 * to_eigen(box.getHalfExtentsWithMargin()), origin};
}
}  // namespace

std::vector<BodyShape> YoubotWorld::scene_bodies() const {
  const ArmModel& model = kinematics_.model();
  std::vector<BodyShape> bodies;
  for (const auto& collider : scene_->colliders) {
    const int body = collider->getUserIndex2();
    const auto link = static_cast<std::size_t>(scene_->body_link[static_cast<std::size_t>(body + 1)]);
    const bool finger = std::find(scene_->finger_bodies.begin(), scene_->finger_bodies.end(), body) !=
                        scene_->finger_bodies.end();
    BodyShape b;
    b.name = model.links()[link].name;
    b.kind = body < 0 ? BodyShape::Kind::Base : finger ? BodyShape::Kind::Finger : BodyShape::Kind::Link;
    // The compound's children are placed in the Bullet body's frame; the link's frame in it
    // is link_in_body.
    const Eigen::Isometry3d body_in_link = scene_->link_in_body[link].inverse();
    const auto& compound = static_cast<const btCompoundShape&>(*collider->getCollisionShape());
    for (int k = 0; k < compound.getNumChildShapes(); ++k)
      b.boxes.push_back(box_of(*compound.getChildShape(k), body_in_link * to_eigen(compound.getChildTransform(k))));
    bodies.push_back(std::move(b));
  }
  bodies.push_back({"table", BodyShape::Kind::Table, {box_of(*scene_->table->getCollisionShape(), Eigen::Isometry3d::Identity())}});
  bodies.push_back({"object", BodyShape::Kind::Object, {box_of(*scene_->object->getCollisionShape(), Eigen::Isometry3d::Identity())}});
  return bodies;
}

void YoubotWorld::scene_poses(std::vector<Eigen::Isometry3d>& out) const {
  const std::vector<btTransform> frames = scene_->body_frames();
  out.clear();
  for (const auto& collider : scene_->colliders) {
    const int body = collider->getUserIndex2();
    const auto link = static_cast<std::size_t>(scene_->body_link[static_cast<std::size_t>(body + 1)]);
    out.push_back(to_eigen(frames[static_cast<std::size_t>(body + 1)]) * scene_->link_in_body[link]);
  }
  out.push_back(to_eigen(scene_->table->getWorldTransform()));
  out.push_back(to_eigen(scene_->object->getCenterOfMassTransform()));
}

std::vector<Contact> YoubotWorld::scene_contacts() const {
  const ArmModel& model = kinematics_.model();
  std::vector<Contact> contacts;
  const auto name_of = [&](const btCollisionObject* body) -> std::string {
    switch (static_cast<detail::BodyKind>(body->getUserIndex())) {
      case detail::BodyKind::Arm:
        return model.links()[static_cast<std::size_t>(scene_->body_link[static_cast<std::size_t>(body->getUserIndex2() + 1)])].name;
      case detail::BodyKind::Table: return "table";
      case detail::BodyKind::Object: return "object";
    }
    return "unknown";
  };
  const int n = scene_->dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = scene_->dispatcher->getManifoldByIndexInternal(m);
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      Contact c;
      c.body_a = name_of(manifold->getBody0());
      c.body_b = name_of(manifold->getBody1());
      c.position = 0.5 * (to_eigen(point.getPositionWorldOnA()) + to_eigen(point.getPositionWorldOnB()));
      c.normal = to_eigen(point.m_normalWorldOnB);
      c.distance = point.getDistance();
      c.normal_force = point.getAppliedImpulse() / config_.physics.dt;
      contacts.push_back(c);
    }
  }
  return contacts;
}

}  // namespace lida::youbot
