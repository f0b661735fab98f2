#include "bullet_scene.hpp"

#include "lida/youbot/kinematics.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <stdexcept>

namespace lida::youbot::detail {
namespace {

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

btQuaternion bt_quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(q.x(), q.y(), q.z(), q.w()).normalized();
}

btTransform bt(const Eigen::Isometry3d& t) { return btTransform(bt_quat(t.linear()), bt(t.translation())); }

// Bullet keeps each link's inertia diagonal in the link's own frame, so the
// Bullet frame of a link is its URDF inertial frame turned onto the principal
// axes of the inertia tensor.
struct PrincipalInertia {
  Eigen::Isometry3d frame;  // Bullet body frame in the URDF link frame
  Eigen::Vector3d diagonal;
};

PrincipalInertia principal_inertia(const LinkSpec& link) {
  PrincipalInertia result{link.inertial_origin, link.inertia.diagonal()};
  const Eigen::Matrix3d off = link.inertia - Eigen::Matrix3d(link.inertia.diagonal().asDiagonal());
  if (off.cwiseAbs().maxCoeff() > 0.0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.inertia);
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    result.frame.linear() = link.inertial_origin.linear() * axes;
    result.diagonal = eig.eigenvalues();
  }
  return result;
}

}  // namespace

BulletScene::BulletScene(const ArmModel& model, const WorldConfig& config, const std::vector<int>& finger_dofs,
                         const Eigen::VectorXd& q) {
  const double dt = config.physics.dt;
  // Bullet's default pools (4096 manifolds and 4096 collision algorithms, zeroed on
  // construction) cost more than a short trial's physics; this scene has a handful of
  // contact pairs, and a pool that runs out falls back to the heap.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 64;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  collision_config = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btMultiBodyConstraintSolver>();
  world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                     collision_config.get());
  world->setGravity(btVector3(config.physics.gravity[0], config.physics.gravity[1], config.physics.gravity[2]));
  world->getSolverInfo().m_numIterations = config.physics.solver_iterations;
  world->getSolverInfo().m_leastSquaresResidualThreshold = config.physics.solver_residual_threshold;

  // Which URDF links become Bullet bodies: the root (the fixed base), every
  // link moved by a joint, and fixed-jointed links with mass. Massless
  // fixed-jointed links (pure frames, sensor mounts) are merged into their parent.
  const std::vector<LinkSpec>& links = model.links();
  const std::vector<JointSpec>& joints = model.joints();
  const std::size_t n = links.size();
  link_body.assign(n, -1);
  link_in_body.assign(n, Eigen::Isometry3d::Identity());
  std::vector<PrincipalInertia> inertia(n);
  body_link.push_back(0);
  int bodies = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const LinkSpec& link = links[i];
    const bool owns_body = i == 0 || joints[static_cast<std::size_t>(link.parent_joint)].dof >= 0 || link.mass > 0.0;
    if (owns_body) {
      inertia[i] = principal_inertia(link);
      link_in_body[i] = inertia[i].frame.inverse();
      if (i > 0) {
        link_body[i] = bodies++;
        body_link.push_back(static_cast<int>(i));
      }
    } else {
      const JointSpec& joint = joints[static_cast<std::size_t>(link.parent_joint)];
      const auto parent = static_cast<std::size_t>(joint.parent_link);
      link_body[i] = link_body[parent];
      link_in_body[i] = link_in_body[parent] * joint.origin;
    }
  }

  const LinkSpec& root = links[0];
  arm = std::make_unique<btMultiBody>(bodies, root.mass, bt(inertia[0].diagonal), true, false);
  const Eigen::Isometry3d base = to_isometry(config.arm_base);
  arm->setBaseWorldTransform(bt(base * inertia[0].frame));

  dof_link.assign(static_cast<std::size_t>(model.num_dofs()), -1);
  for (std::size_t i = 1; i < n; ++i) {
    const LinkSpec& link = links[i];
    const JointSpec& joint = joints[static_cast<std::size_t>(link.parent_joint)];
    const bool owns_body = link_body[i] >= 0 && body_link[static_cast<std::size_t>(link_body[i] + 1)] == static_cast<int>(i);
    if (!owns_body) continue;
    const auto parent = static_cast<std::size_t>(joint.parent_link);
    // A: joint frame in the parent body's frame; B: this link's frame in its body's frame.
    const Eigen::Isometry3d a = link_in_body[parent] * joint.origin;
    const Eigen::Isometry3d& b = link_in_body[i];
    const btQuaternion rot_parent_to_this = bt_quat(b.linear() * a.linear().transpose());
    const btVector3 parent_com_to_pivot = bt(a.translation());
    const btVector3 pivot_to_com = bt(-b.translation());
    const btVector3 axis = bt(b.linear() * joint.axis);
    const int index = link_body[i];
    const int parent_index = link_body[parent];
    const btVector3 diag = bt(inertia[i].diagonal);
    switch (joint.type) {
      case JointType::Revolute:
      case JointType::Continuous:
        arm->setupRevolute(index, link.mass, diag, parent_index, rot_parent_to_this, axis, parent_com_to_pivot,
                           pivot_to_com, true);
        break;
      case JointType::Prismatic:
        arm->setupPrismatic(index, link.mass, diag, parent_index, rot_parent_to_this, axis, parent_com_to_pivot,
                            pivot_to_com, true);
        break;
      case JointType::Fixed:
        arm->setupFixed(index, link.mass, diag, parent_index, rot_parent_to_this, parent_com_to_pivot, pivot_to_com);
        break;
    }
    if (joint.dof >= 0) dof_link[static_cast<std::size_t>(joint.dof)] = index;
  }
  arm->finalizeMultiDof();
  // Bullet's default 0.04 link damping is a velocity drag in each link's frame
  // with no physical counterpart; joint damping comes from the URDF instead.
  arm->setLinearDamping(0.0);
  arm->setAngularDamping(0.0);
  arm->setHasSelfCollision(false);
  arm->setUseGyroTerm(true);
  for (int d = 0; d < model.num_dofs(); ++d) {
    arm->setJointPos(dof_link[static_cast<std::size_t>(d)], q[d]);
    arm->setJointVel(dof_link[static_cast<std::size_t>(d)], 0.0);
  }
  world->addMultiBody(arm.get());

  // One compound collider per body holding the boxes of every link merged into it.
  for (std::size_t finger = 0; finger < finger_dofs.size(); ++finger) {
    finger_bodies.push_back(dof_link[static_cast<std::size_t>(finger_dofs[finger])]);
  }
  for (int body = -1; body < bodies; ++body) {
    auto compound = std::make_unique<btCompoundShape>(false);
    for (std::size_t i = 0; i < n; ++i) {
      if (link_body[i] != body) continue;
      for (const BoxShape& box : links[i].boxes) {
        auto shape = std::make_unique<btBoxShape>(bt(0.5 * box.size));
        // Box margins are inside the box; the default 0.04 m exceeds the
        // half-width of the fingers.
        shape->setMargin(0.001);
        compound->addChildShape(bt(link_in_body[i] * box.origin), shape.get());
        shapes.push_back(std::move(shape));
      }
    }
    if (compound->getNumChildShapes() == 0) continue;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(arm.get(), body);
    collider->setCollisionShape(compound.get());
    bool finger = false;
    for (int f : finger_bodies) finger = finger || f == body;
    collider->setFriction(finger ? config.gripper.friction : config.link_friction);
    collider->setRestitution(0.0);
    collider->setUserIndex(static_cast<int>(BodyKind::Arm));
    collider->setUserIndex2(body);
    if (body < 0) {
      arm->setBaseCollider(collider.get());
      world->addCollisionObject(collider.get(), btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    } else {
      arm->getLink(body).m_collider = collider.get();
      world->addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    }
    shapes.push_back(std::move(compound));
    colliders.push_back(std::move(collider));
  }

  // Without these the first step integrates from stale link transforms.
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  arm->forwardKinematics(world_to_local, local_origin);
  arm->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

  // One motor per joint. It is the velocity servo in Velocity mode and the
  // Coulomb joint friction (zero target velocity, impulse ≤ friction × dt)
  // otherwise; YoubotWorld re-targets it every step. With JointFriction::Explicit
  // an arm joint's motor joins the solve only while it is a velocity servo.
  for (int d = 0; d < model.num_dofs(); ++d) {
    const JointSpec& joint = model.dof_joint(d);
    const int link = dof_link[static_cast<std::size_t>(d)];
    auto motor = std::make_unique<btMultiBodyJointMotor>(arm.get(), link, 0.0, joint.friction * dt);
    const bool finger = std::find(finger_dofs.begin(), finger_dofs.end(), d) != finger_dofs.end();
    const bool active = finger || config.physics.joint_friction == JointFriction::Constraint;
    motors.push_back(motor.get());
    motor_active_.push_back(active ? 1 : 0);
    if (active) world->addMultiBodyConstraint(motor.get());
    constraints.push_back(std::move(motor));
    if (joint.has_limits()) {
      auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(arm.get(), link, joint.lower, joint.upper);
      world->addMultiBodyConstraint(limit.get());
      constraints.push_back(std::move(limit));
    }
  }
  // Gears keep every finger at the first finger's position: q_0 - q_k = 0.
  for (std::size_t finger = 1; finger < finger_bodies.size(); ++finger) {
    auto gear = std::make_unique<btMultiBodyGearConstraint>(arm.get(), finger_bodies[0], arm.get(),
                                                            finger_bodies[finger], btVector3(0, 0, 0),
                                                            btVector3(0, 0, 0), btMatrix3x3::getIdentity(),
                                                            btMatrix3x3::getIdentity());
    gear->setGearRatio(-1.0);
    gear->setErp(1.0);
    world->addMultiBodyConstraint(gear.get());
    constraints.push_back(std::move(gear));
  }

  // Table: a static box.
  {
    auto shape = std::make_unique<btBoxShape>(btVector3(0.5 * config.table.size[0], 0.5 * config.table.size[1],
                                                        0.5 * config.table.size[2]));
    shape->setMargin(0.001);
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get());
    info.m_startWorldTransform = bt(to_isometry(config.table.pose));
    info.m_friction = config.table.friction;
    info.m_restitution = 0.0;
    table = std::make_unique<btRigidBody>(info);
    table->setUserIndex(static_cast<int>(BodyKind::Table));
    world->addRigidBody(table.get());
    shapes.push_back(std::move(shape));
    const Eigen::Isometry3d t = to_isometry(config.table.pose);
    table_top_z = (t * Eigen::Vector3d(0.0, 0.0, 0.5 * config.table.size[2])).z();
  }
  // Object: a free box.
  {
    auto shape = std::make_unique<btBoxShape>(btVector3(0.5 * config.object.size[0], 0.5 * config.object.size[1],
                                                        0.5 * config.object.size[2]));
    shape->setMargin(0.001);
    btVector3 local_inertia(0, 0, 0);
    shape->calculateLocalInertia(config.object.mass, local_inertia);
    btRigidBody::btRigidBodyConstructionInfo info(config.object.mass, nullptr, shape.get(), local_inertia);
    info.m_startWorldTransform = bt(to_isometry(config.object.pose));
    info.m_friction = config.object.friction;
    info.m_restitution = 0.0;
    info.m_linearDamping = 0.0;
    info.m_angularDamping = 0.0;
    object = std::make_unique<btRigidBody>(info);
    object->setActivationState(DISABLE_DEACTIVATION);
    object->setUserIndex(static_cast<int>(BodyKind::Object));
    world->addRigidBody(object.get());
    shapes.push_back(std::move(shape));
  }
}

BulletScene::~BulletScene() {
  // Everything must leave the world before it is destroyed: btCollisionWorld
  // touches its objects' broadphase proxies on removal and destruction.
  detach_object();
  for (auto& constraint : constraints) {
    bool in_world = true;
    for (std::size_t d = 0; d < motors.size(); ++d) {
      if (motors[d] == constraint.get()) in_world = motor_active_[d] != 0;
    }
    if (in_world) world->removeMultiBodyConstraint(constraint.get());
  }
  world->removeRigidBody(object.get());
  world->removeRigidBody(table.get());
  for (auto& collider : colliders) world->removeCollisionObject(collider.get());
  world->removeMultiBody(arm.get());
}

std::vector<btTransform> BulletScene::body_frames() const {
  const int n = arm->getNumLinks();
  std::vector<btTransform> frames(static_cast<std::size_t>(n + 1));
  std::vector<btQuaternion> world_to_local(static_cast<std::size_t>(n + 1));
  std::vector<btVector3> origin(static_cast<std::size_t>(n + 1));
  world_to_local[0] = arm->getWorldToBaseRot();
  origin[0] = arm->getBasePos();
  for (int k = 0; k < n; ++k) {
    const auto parent = static_cast<std::size_t>(arm->getParent(k) + 1);
    const auto self = static_cast<std::size_t>(k + 1);
    world_to_local[self] = arm->getParentToLocalRot(k) * world_to_local[parent];
    origin[self] = origin[parent] + quatRotate(world_to_local[self].inverse(), arm->getRVector(k));
  }
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i] = btTransform(world_to_local[i].inverse(), origin[i]);
  return frames;
}

void BulletScene::set_motor_active(int dof, bool active) {
  char& state = motor_active_[static_cast<std::size_t>(dof)];
  if ((state != 0) == active) return;
  state = active ? 1 : 0;
  btMultiBodyJointMotor* motor = motors[static_cast<std::size_t>(dof)];
  if (active) {
    world->addMultiBodyConstraint(motor);
  } else {
    world->removeMultiBodyConstraint(motor);
  }
}

void BulletScene::attach_object(int body) {
  if (grasp) return;
  const std::vector<btTransform> frames = body_frames();
  const btTransform body_world = frames[static_cast<std::size_t>(body + 1)];
  const btTransform object_in_body = body_world.inverse() * object->getCenterOfMassTransform();
  grasp = std::make_unique<btMultiBodyFixedConstraint>(arm.get(), body, object.get(), object_in_body.getOrigin(),
                                                       btVector3(0, 0, 0), object_in_body.getBasis(),
                                                       btMatrix3x3::getIdentity());
  world->addMultiBodyConstraint(grasp.get());
}

void BulletScene::detach_object() {
  if (!grasp) return;
  world->removeMultiBodyConstraint(grasp.get());
  grasp.reset();
}

}  // namespace lida::youbot::detail
