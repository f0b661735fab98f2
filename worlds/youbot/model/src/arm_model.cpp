#include "lida/youbot/arm_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace lida::youbot {
namespace {

Eigen::Isometry3d to_eigen(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  return t;
}

Eigen::Isometry3d joint_motion(const JointSpec& joint, double q) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case JointType::Revolute:
    case JointType::Continuous:
      m.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
      break;
    case JointType::Prismatic:
      m.translation() = q * joint.axis;
      break;
    case JointType::Fixed:
      break;
  }
  return m;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

// urdfdom reports what it cannot read through console_bridge, which prints to stderr and lets
// the parse go on without the element. The errors of a parse are collected here instead (per
// thread: worlds are built on several) and become the parse's error; warnings are dropped.
thread_local std::vector<std::string>* t_urdf_errors = nullptr;

class CollectUrdfErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && t_urdf_errors != nullptr) t_urdf_errors->push_back(text);
  }
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  static CollectUrdfErrors handler;
  static std::once_flag installed;
  std::call_once(installed, [] { console_bridge::useOutputHandler(&handler); });
  std::vector<std::string> errors;
  t_urdf_errors = &errors;
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    t_urdf_errors = nullptr;
    throw;
  }
  t_urdf_errors = nullptr;
  if (!errors.empty()) {
    std::string text;
    for (const std::string& e : errors) text += (text.empty() ? "" : "; ") + e;
    fail(source, "not a valid URDF document: " + text);
  }
  if (!model) fail(source, "not a valid URDF document");
  return model;
}

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// urdfdom reads any number: a negative or NaN mass or inertia would reach the dynamics.
void check_inertial(const std::string& source, const std::string& link, const urdf::Inertial& in) {
  const auto check = [&](const char* what, double v) {
    if (!(std::isfinite(v) && v >= 0.0))
      fail(source, "link '" + link + "': " + what + " must be a finite number >= 0, got " + number_text(v));
  };
  check("mass", in.mass);
  check("inertia ixx", in.ixx);
  check("inertia iyy", in.iyy);
  check("inertia izz", in.izz);
  for (const auto& [what, v] : {std::pair<const char*, double>{"inertia ixy", in.ixy}, {"inertia ixz", in.ixz},
                                {"inertia iyz", in.iyz}})
    if (!std::isfinite(v)) fail(source, "link '" + link + "': " + what + " must be a finite number, got " + number_text(v));
}

}  // namespace

ArmModel ArmModel::from_urdf_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open URDF file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return from_urdf_string(buffer.str(), path);
}

ArmModel ArmModel::from_urdf_string(const std::string& xml, const std::string& source_name) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_urdf(xml, source_name);
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) fail(source_name, "URDF has no root link");

  ArmModel model;
  model.robot_name_ = urdf_model->getName();

  // Depth-first walk; each stack entry is a link and the joint that leads to it.
  struct Pending {
    urdf::LinkConstSharedPtr link;
    urdf::JointConstSharedPtr joint;
    int parent_index;
  };
  std::vector<Pending> stack{{root, nullptr, -1}};
  while (!stack.empty()) {
    const Pending item = stack.back();
    stack.pop_back();
    const urdf::Link& ulink = *item.link;

    LinkSpec link;
    link.name = ulink.name;
    if (ulink.inertial) {
      check_inertial(source_name, ulink.name, *ulink.inertial);
      link.mass = ulink.inertial->mass;
      link.inertial_origin = to_eigen(ulink.inertial->origin);
      const urdf::Inertial& in = *ulink.inertial;
      link.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    }
    for (const urdf::CollisionSharedPtr& collision : ulink.collision_array) {
      if (!collision || !collision->geometry) continue;
      if (collision->geometry->type != urdf::Geometry::BOX) {
        fail(source_name, "link '" + ulink.name + "': only box collision geometry is supported");
      }
      const auto& box = static_cast<const urdf::Box&>(*collision->geometry);
      BoxShape shape;
      shape.origin = to_eigen(collision->origin);
      shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      if ((shape.size.array() <= 0.0).any()) {
        fail(source_name, "link '" + ulink.name + "': box sizes must be positive");
      }
      link.boxes.push_back(shape);
    }

    const int link_index = static_cast<int>(model.links_.size());
    if (item.joint) {
      const urdf::Joint& ujoint = *item.joint;
      JointSpec joint;
      joint.name = ujoint.name;
      joint.parent_link = item.parent_index;
      joint.child_link = link_index;
      joint.origin = to_eigen(ujoint.parent_to_joint_origin_transform);
      switch (ujoint.type) {
        case urdf::Joint::REVOLUTE: joint.type = JointType::Revolute; break;
        case urdf::Joint::CONTINUOUS: joint.type = JointType::Continuous; break;
        case urdf::Joint::PRISMATIC: joint.type = JointType::Prismatic; break;
        case urdf::Joint::FIXED: joint.type = JointType::Fixed; break;
        default:
          fail(source_name, "joint '" + ujoint.name +
                                "': only revolute, continuous, prismatic and fixed joints are supported");
      }
      if (joint.type != JointType::Fixed) {
        const Eigen::Vector3d axis(ujoint.axis.x, ujoint.axis.y, ujoint.axis.z);
        if (!(axis.norm() > 0.0)) fail(source_name, "joint '" + ujoint.name + "': zero axis");
        joint.axis = axis.normalized();
        if (ujoint.limits) {
          joint.lower = ujoint.limits->lower;
          joint.upper = ujoint.limits->upper;
          joint.effort = ujoint.limits->effort;
          joint.velocity = ujoint.limits->velocity;
        }
        if (ujoint.dynamics) {
          joint.damping = ujoint.dynamics->damping;
          joint.friction = ujoint.dynamics->friction;
        }
        if (!(joint.effort > 0.0) || !(joint.velocity > 0.0)) {
          fail(source_name, "joint '" + ujoint.name + "': effort and velocity limits must be positive");
        }
        if (joint.has_limits() && !(joint.lower < joint.upper)) {
          fail(source_name, "joint '" + ujoint.name + "': lower limit must be below upper limit");
        }
        if (joint.damping < 0.0 || joint.friction < 0.0) {
          fail(source_name, "joint '" + ujoint.name + "': damping and friction must be non-negative");
        }
        if (!(link.mass > 0.0) || link.inertia.diagonal().minCoeff() <= 0.0) {
          fail(source_name, "link '" + ulink.name + "': a link moved by a joint needs positive mass and inertia");
        }
        joint.dof = static_cast<int>(model.dof_joints_.size());
        model.dof_joints_.push_back(static_cast<int>(model.joints_.size()));
      }
      link.parent_joint = static_cast<int>(model.joints_.size());
      model.joints_.push_back(joint);
    }
    model.links_.push_back(link);

    // Push children in reverse so they are visited in the order urdfdom lists them.
    for (auto it = ulink.child_joints.rbegin(); it != ulink.child_joints.rend(); ++it) {
      const urdf::JointSharedPtr& child_joint = *it;
      const urdf::LinkConstSharedPtr child = urdf_model->getLink(child_joint->child_link_name);
      if (!child) fail(source_name, "joint '" + child_joint->name + "' names a missing child link");
      stack.push_back({child, child_joint, link_index});
    }
  }
  return model;
}

int ArmModel::link_index(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int ArmModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<Eigen::Isometry3d> ArmModel::link_poses(const Eigen::Isometry3d& base,
                                                    const Eigen::VectorXd& q) const {
  if (q.size() != num_dofs()) {
    throw std::invalid_argument("ArmModel::link_poses: q has " + std::to_string(q.size()) +
                                " entries, the model has " + std::to_string(num_dofs()) + " degrees of freedom");
  }
  std::vector<Eigen::Isometry3d> poses(links_.size(), base);
  for (std::size_t i = 1; i < links_.size(); ++i) {
    const JointSpec& joint = joints_[static_cast<std::size_t>(links_[i].parent_joint)];
    const double qi = joint.dof >= 0 ? q[joint.dof] : 0.0;
    poses[i] = poses[static_cast<std::size_t>(joint.parent_link)] * joint.origin * joint_motion(joint, qi);
  }
  return poses;
}

Eigen::Isometry3d ArmModel::frame_pose(const Eigen::Isometry3d& base, const Eigen::VectorXd& q, int link,
                                       const Eigen::Isometry3d& offset) const {
  return link_poses(base, q)[static_cast<std::size_t>(link)] * offset;
}

Eigen::VectorXd ArmModel::gravity_compensation(const Eigen::Isometry3d& base, const Eigen::VectorXd& q,
                                               const Eigen::Vector3d& gravity) const {
  return gravity_compensation(link_poses(base, q), gravity);
}

Eigen::VectorXd ArmModel::gravity_compensation(const std::vector<Eigen::Isometry3d>& poses,
                                               const Eigen::Vector3d& gravity) const {
  // Accumulate subtree mass M and first moment S = Σ m c from the leaves up;
  // depth-first order puts every child after its parent.
  const std::size_t n = links_.size();
  std::vector<double> mass(n);
  std::vector<Eigen::Vector3d> moment(n);
  for (std::size_t i = 0; i < n; ++i) {
    mass[i] = links_[i].mass;
    moment[i] = links_[i].mass * (poses[i] * links_[i].inertial_origin.translation());
  }
  for (std::size_t i = n; i-- > 1;) {
    const auto parent = static_cast<std::size_t>(joints_[static_cast<std::size_t>(links_[i].parent_joint)].parent_link);
    mass[parent] += mass[i];
    moment[parent] += moment[i];
  }
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) {
    const JointSpec& joint = dof_joint(d);
    const auto c = static_cast<std::size_t>(joint.child_link);
    const Eigen::Vector3d axis = poses[c].linear() * joint.axis;
    if (joint.type == JointType::Prismatic) {
      tau[d] = -axis.dot(mass[c] * gravity);
    } else {
      // Σ (c_k - p) × m_k g = (S - M p) × g
      const Eigen::Vector3d p = poses[c].translation();
      tau[d] = -axis.dot((moment[c] - mass[c] * p).cross(gravity));
    }
  }
  return tau;
}

Eigen::MatrixXd ArmModel::mass_matrix(const std::vector<Eigen::Isometry3d>& poses, int payload_link, double payload_kg,
                                      const Eigen::Vector3d& payload_at) const {
  const int n = num_dofs();
  // Per degree of freedom: its world axis, a point on it, and whether it is prismatic.
  std::vector<Eigen::Vector3d> axis(static_cast<std::size_t>(n)), point(static_cast<std::size_t>(n));
  std::vector<bool> prismatic(static_cast<std::size_t>(n));
  for (int d = 0; d < n; ++d) {
    const JointSpec& joint = dof_joint(d);
    const auto c = static_cast<std::size_t>(joint.child_link);
    axis[static_cast<std::size_t>(d)] = poses[c].linear() * joint.axis;
    point[static_cast<std::size_t>(d)] = poses[c].translation();
    prismatic[static_cast<std::size_t>(d)] = joint.type == JointType::Prismatic;
  }
  // Linear and angular velocity of a body point x per unit rate of dof d.
  auto linear = [&](int d, const Eigen::Vector3d& x) -> Eigen::Vector3d {
    const auto i = static_cast<std::size_t>(d);
    return prismatic[i] ? axis[i] : Eigen::Vector3d(axis[i].cross(x - point[i]));
  };
  auto angular = [&](int d) -> Eigen::Vector3d {
    const auto i = static_cast<std::size_t>(d);
    return prismatic[i] ? Eigen::Vector3d::Zero() : axis[i];
  };
  // The dofs that move link k: those whose child link is k or one of its ancestors.
  auto moves = [&](int d, int link) { return in_subtree(dof_joint(d).child_link, link); };
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const LinkSpec& link = links_[k];
    if (!(link.mass > 0.0)) continue;
    const Eigen::Isometry3d frame = poses[k] * link.inertial_origin;
    const Eigen::Vector3d c = frame.translation();
    const Eigen::Matrix3d inertia = frame.linear() * link.inertia * frame.linear().transpose();
    for (int i = 0; i < n; ++i) {
      if (!moves(i, static_cast<int>(k))) continue;
      for (int j = i; j < n; ++j) {
        if (!moves(j, static_cast<int>(k))) continue;
        const double v = link.mass * linear(i, c).dot(linear(j, c)) + angular(i).dot(inertia * angular(j));
        m(i, j) += v;
        if (j != i) m(j, i) += v;
      }
    }
  }
  if (payload_link >= 0 && payload_kg > 0.0) {
    for (int i = 0; i < n; ++i) {
      if (!moves(i, payload_link)) continue;
      for (int j = i; j < n; ++j) {
        if (!moves(j, payload_link)) continue;
        const double v = payload_kg * linear(i, payload_at).dot(linear(j, payload_at));
        m(i, j) += v;
        if (j != i) m(j, i) += v;
      }
    }
  }
  return m;
}

Eigen::VectorXd ArmModel::joint_inertia(const std::vector<Eigen::Isometry3d>& poses, int payload_link,
                                        double payload_kg, const Eigen::Vector3d& payload_at) const {
  return mass_matrix(poses, payload_link, payload_kg, payload_at).diagonal();
}

bool ArmModel::in_subtree(int ancestor, int descendant) const {
  int link = descendant;
  while (link >= 0) {
    if (link == ancestor) return true;
    const int joint = links_[static_cast<std::size_t>(link)].parent_joint;
    link = joint < 0 ? -1 : joints_[static_cast<std::size_t>(joint)].parent_link;
  }
  return false;
}

namespace {

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current,
                                       double orientation_weight) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd rot(target.linear() * current.linear().transpose());
  e.tail<3>() = orientation_weight * rot.angle() * rot.axis();
  return e;
}

}  // namespace

IkResult solve_ik(const ArmModel& model, const IkRequest& request, const Eigen::VectorXd& seed) {
  if (request.link < 0 || request.link >= static_cast<int>(model.links().size())) {
    throw std::invalid_argument("solve_ik: link index out of range");
  }
  const auto clamp_to_limits = [&](Eigen::VectorXd& q) {
    for (int d : request.dofs) {
      const JointSpec& joint = model.dof_joint(d);
      if (joint.has_limits()) q[d] = std::clamp(q[d], joint.lower, joint.upper);
    }
  };
  const auto pose_of = [&](const Eigen::VectorXd& q) {
    return model.frame_pose(request.base, q, request.link, request.offset);
  };

  IkResult result;
  result.q = seed;
  clamp_to_limits(result.q);
  const auto m = static_cast<Eigen::Index>(request.dofs.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, m);
  constexpr double h = 1e-7;
  for (int iteration = 0; iteration < request.max_iterations; ++iteration) {
    const Eigen::Matrix<double, 6, 1> e = pose_error(request.target, pose_of(result.q), request.orientation_weight);
    if (e.norm() < request.tolerance) {
      result.converged = true;
      break;
    }
    for (Eigen::Index k = 0; k < m; ++k) {
      Eigen::VectorXd qp = result.q;
      Eigen::VectorXd qm = result.q;
      qp[request.dofs[static_cast<std::size_t>(k)]] += h;
      qm[request.dofs[static_cast<std::size_t>(k)]] -= h;
      // e = target - pose(q), so the pose Jacobian is J = -(e(q+h) - e(q-h)) / 2h.
      jacobian.col(k) = -(pose_error(request.target, pose_of(qp), request.orientation_weight) -
                          pose_error(request.target, pose_of(qm), request.orientation_weight)) /
                        (2.0 * h);
    }
    const Eigen::Matrix<double, 6, 6> jjt =
        jacobian * jacobian.transpose() +
        request.damping * request.damping * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::VectorXd step = jacobian.transpose() * jjt.ldlt().solve(e);
    for (Eigen::Index k = 0; k < m; ++k) result.q[request.dofs[static_cast<std::size_t>(k)]] += step[k];
    clamp_to_limits(result.q);
  }
  const Eigen::Isometry3d reached = pose_of(result.q);
  result.position_error = (request.target.translation() - reached.translation()).norm();
  result.orientation_error = Eigen::AngleAxisd(request.target.linear() * reached.linear().transpose()).angle();
  return result;
}

}  // namespace lida::youbot
