#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace lida::youbot {

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

/// A collision box attached to a link; `origin` is the box centre and
/// orientation in the link frame, `size` the full edge lengths (m).
struct BoxShape {
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

struct LinkSpec {
  std::string name;
  int parent_joint = -1;  ///< index into ArmModel::joints(); -1 for the root
  double mass = 0.0;      ///< kg
  /// Centre of mass and inertia frame in the link frame.
  Eigen::Isometry3d inertial_origin = Eigen::Isometry3d::Identity();
  /// Inertia tensor about the centre of mass, in the inertial frame (kg m²).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  std::vector<BoxShape> boxes;
};

struct JointSpec {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;  ///< index into ArmModel::links()
  int child_link = -1;
  /// Child link frame in the parent link frame at q = 0.
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the child frame
  double lower = 0.0;     ///< rad or m
  double upper = 0.0;     ///< rad or m
  double effort = 0.0;    ///< N m or N
  double velocity = 0.0;  ///< rad/s or m/s
  double damping = 0.0;   ///< N m s/rad or N s/m
  double friction = 0.0;  ///< N m or N (Coulomb)
  int dof = -1;           ///< index into the joint-position vector q; -1 if fixed
  bool has_limits() const { return type == JointType::Revolute || type == JointType::Prismatic; }
};

/// Kinematic and inertial description of a robot read from a URDF: a tree of
/// links joined by revolute, continuous, prismatic and fixed joints. Links
/// are stored in depth-first order from the root, so a link's parent always
/// precedes it; movable joints are numbered (their `dof`) in the same order.
///
/// All functions take q with one entry per movable joint (num_dofs()).
class ArmModel {
 public:
  /// Parses a URDF file; throws std::runtime_error naming the file and the
  /// problem (unreadable, not URDF, unsupported joint type, no positive mass
  /// on a link moved by a joint, non-box collision geometry).
  static ArmModel from_urdf_file(const std::string& path);
  static ArmModel from_urdf_string(const std::string& xml, const std::string& source_name);

  const std::string& robot_name() const { return robot_name_; }
  const std::vector<LinkSpec>& links() const { return links_; }
  const std::vector<JointSpec>& joints() const { return joints_; }
  int num_dofs() const { return static_cast<int>(dof_joints_.size()); }
  /// The joint driving degree of freedom `dof`.
  const JointSpec& dof_joint(int dof) const { return joints_[static_cast<std::size_t>(dof_joints_[static_cast<std::size_t>(dof)])]; }
  /// Index of a link/joint by name, -1 if absent.
  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;

  /// World pose of every link frame: T_i = T_parent · origin_j · M_j(q_j),
  /// where M_j is a rotation by q_j about the axis (revolute) or a
  /// translation by q_j along it (prismatic).
  std::vector<Eigen::Isometry3d> link_poses(const Eigen::Isometry3d& base,
                                            const Eigen::VectorXd& q) const;

  /// World pose of a frame rigidly attached to `link` at `offset`.
  Eigen::Isometry3d frame_pose(const Eigen::Isometry3d& base, const Eigen::VectorXd& q,
                               int link, const Eigen::Isometry3d& offset) const;

  /// Generalised forces that exactly cancel gravity on every link:
  ///   τ_i = -Σ_{k ∈ subtree(i)} a_i · ((c_k - p_i) × m_k g)   (revolute)
  ///   τ_i = -Σ_{k ∈ subtree(i)} a_i · (m_k g)                 (prismatic)
  /// with a_i the world joint axis, p_i a point on it and c_k the world
  /// centre of mass of link k.
  Eigen::VectorXd gravity_compensation(const Eigen::Isometry3d& base, const Eigen::VectorXd& q,
                                       const Eigen::Vector3d& gravity) const;

  /// The same, reusing link poses already computed for q.
  Eigen::VectorXd gravity_compensation(const std::vector<Eigen::Isometry3d>& poses,
                                       const Eigen::Vector3d& gravity) const;

  /// The joint-space mass matrix M(q) (kinetic energy ½ q̇ᵀ M q̇), every degree of freedom,
  /// with a point payload of `payload_kg` at world point `payload_at` carried by
  /// `payload_link` (-1: none): M_ij = Σ_k m_k v_kiᵀ v_kj + ω_kiᵀ I_k ω_kj over the links k
  /// that both dofs move, v_ki and ω_ki the velocity of k's centre of mass and its angular
  /// velocity per unit rate of dof i.
  Eigen::MatrixXd mass_matrix(const std::vector<Eigen::Isometry3d>& poses, int payload_link = -1,
                              double payload_kg = 0.0, const Eigen::Vector3d& payload_at = Eigen::Vector3d::Zero()) const;

  /// The diagonal of the joint-space mass matrix: each degree of freedom's inertia about
  /// (along) its own axis with every other joint held, i.e. what its servo alone drives:
  ///   I_i = Σ_{k ∈ subtree(i)} m_k |a_i × (c_k - p_i)|² + a_iᵀ R_k I_k R_kᵀ a_i   (revolute)
  ///   I_i = Σ_{k ∈ subtree(i)} m_k                                              (prismatic)
  /// plus a point payload of `payload_kg` at world point `payload_at`, carried by
  /// `payload_link` (-1: none). kg m² (revolute) or kg (prismatic).
  Eigen::VectorXd joint_inertia(const std::vector<Eigen::Isometry3d>& poses, int payload_link = -1,
                                double payload_kg = 0.0,
                                const Eigen::Vector3d& payload_at = Eigen::Vector3d::Zero()) const;

  /// True if `descendant` is `ancestor` or lies below it in the tree.
  bool in_subtree(int ancestor, int descendant) const;

 private:
  std::string robot_name_;
  std::vector<LinkSpec> links_;
  std::vector<JointSpec> joints_;
  std::vector<int> dof_joints_;
};

/// Damped-least-squares inverse kinematics for a frame on the robot.
struct IkRequest {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  int link = -1;                                             ///< link carrying the frame
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  ///< frame in that link
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  ///< desired world pose
  std::vector<int> dofs;         ///< degrees of freedom the solver may move
  double orientation_weight = 0.2;  ///< m per rad: trades orientation against position error
  double damping = 1e-3;
  int max_iterations = 500;
  double tolerance = 1e-9;  ///< on the weighted error norm (m)
};

struct IkResult {
  Eigen::VectorXd q;
  double position_error = 0.0;     ///< m
  double orientation_error = 0.0;  ///< rad
  bool converged = false;
};

/// Iterates q ← clamp(q + Jᵀ(J Jᵀ + λ² I)⁻¹ e) from `seed`, with e the 6-D
/// pose error (position, weighted rotation vector) and J its numerical
/// Jacobian; joints stay inside their limits.
IkResult solve_ik(const ArmModel& model, const IkRequest& request, const Eigen::VectorXd& seed);

}  // namespace lida::youbot
