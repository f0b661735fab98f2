#pragma once

// The Bullet objects of one youBot world: the arm as a btMultiBody built from
// an ArmModel, the table, the object, joint motors, limits and finger gears.
// Internal to lida_youbot (the benchmark also uses it to step the bare scene).

#include "lida/youbot/arm_model.hpp"
#include "lida/youbot/config.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/BroadphaseCollision/btBroadphaseInterface.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Geometry>

#include <memory>
#include <vector>

namespace lida::youbot::detail {

/// btCollisionObject::getUserIndex() of every collider in the scene.
enum class BodyKind : int { Arm = 1, Table = 2, Object = 3 };

struct BulletScene {
  /// Builds the scene with the arm at `q` (one entry per model dof) at rest.
  BulletScene(const ArmModel& model, const WorldConfig& config, const std::vector<int>& finger_dofs,
              const Eigen::VectorXd& q);
  ~BulletScene();
  BulletScene(const BulletScene&) = delete;
  BulletScene& operator=(const BulletScene&) = delete;

  void step(double dt) { world->stepSimulation(dt, 0); }

  /// World frame of a Bullet body (index -1 is the base), from the same
  /// cached parent-to-child rotations and offsets Bullet uses for colliders.
  std::vector<btTransform> body_frames() const;

  double joint_position(int dof) const { return arm->getJointPos(dof_link[static_cast<std::size_t>(dof)]); }
  double joint_velocity(int dof) const { return arm->getJointVel(dof_link[static_cast<std::size_t>(dof)]); }

  /// Attaches the object rigidly to `body` where it is now; no-op if attached.
  void attach_object(int body);
  void detach_object();
  bool object_attached() const { return static_cast<bool>(grasp); }

  /// Puts the joint motor of `dof` into the solve or takes it out (no-op if it
  /// already is). With JointFriction::Explicit a motor is in the solve only while
  /// it is a velocity servo; re-entering puts it last in the constraint order.
  void set_motor_active(int dof, bool active);

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> arm;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<btMultiBodyJointMotor*> motors;  ///< one per model dof, owned by `constraints`
  std::unique_ptr<btRigidBody> table;
  std::unique_ptr<btRigidBody> object;
  std::unique_ptr<btMultiBodyFixedConstraint> grasp;

  std::vector<int> link_body;                   ///< per URDF link: Bullet body index (-1 = base)
  std::vector<Eigen::Isometry3d> link_in_body;  ///< per URDF link: its frame in its body's frame
  std::vector<int> body_link;                   ///< per Bullet body + 1: the URDF link it was made for
  std::vector<int> dof_link;                    ///< per model dof: Bullet link index
  std::vector<int> finger_bodies;               ///< per finger: Bullet link index
  double table_top_z = 0.0;

 private:
  std::vector<char> motor_active_;  ///< per model dof: the motor is in the world
};

}  // namespace lida::youbot::detail
