#pragma once
// RobotModel: a serial arm read from URDF (urdfdom) into a KDL chain we build ourselves
// (no kdl_parser). Forward kinematics, Jacobians and the mass matrix (the composite-rigid-body
// algorithm) are our own code on that chain; C q̇, G and inverse dynamics are Orocos KDL's
// solvers.
//
// Model / Data (in the spirit of Pinocchio): a RobotModel is the description (links,
// joints, inertials, limits, base placement, gravity, tool offset). Every query is const
// and reads or writes a RobotData (robot_data.hpp), the per-user workspace: link poses,
// joint axes, KDL arrays and solvers. The model holds no configuration-dependent
// state, so one model serves several users at once, each with its own RobotData (also
// from several threads, as long as nobody calls a setter meanwhile).
//
// Sharing: a component that keeps a model for its lifetime (NavigationFunction, the
// controllers, OdePlant, Simulation) holds a std::shared_ptr<const RobotModel> and owns
// only its RobotData. Each also has a constructor taking `const RobotModel&`, which
// copies the model once into a new shared one (a convenience for one-off use; the
// Python bindings use it, so Python objects keep value semantics). Functions that use
// a model only for the call (IK, path lifting, ClearanceQuery) take `const RobotModel&`
// and keep nothing.
//
// Set-up vs. sharing: the setters (setBasePlacement, setGravity, scaleMasses, limits,
// tool offset) are for building the model before it is shared. Each change gives the
// model a new revision(); data built before is stale (RobotData::isFor, checkData).
//
// Real-time contract: construction of a model or a RobotData parses and pre-allocates
// everything; afterwards every query below marked "allocation-free" performs no heap
// allocation.
//
// Frames: `world` is the simulation frame; `base` is the URDF base link, placed in
// the world by basePlacement(). Every pose, point, axis and Jacobian returned here is
// in the world frame unless its name says otherwise.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "surfctl/model/robot_data.hpp"

namespace surfctl {

enum class JointType { Revolute, Continuous, Prismatic };

/// One collision primitive of a link, as written in the URDF <collision> block.
struct CollisionShape {
  enum class Type { Sphere, Box, Cylinder, Mesh };
  Type type = Type::Sphere;
  Eigen::Isometry3d link_T_shape = Eigen::Isometry3d::Identity();  ///< shape pose in its link frame
  /// Sphere: (radius, 0, 0). Box: full edge lengths (x, y, z). Cylinder: (radius, length, 0),
  /// axis along the shape frame's z. Mesh: the URDF's scale (x, y, z); the mesh file is read
  /// and covered by the geometry layer (mesh_sphere_covering.hpp).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_filename;
};

/// Mass properties of a link: COM in the link frame, inertia about the COM in link axes.
struct LinkInertial {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// A link of the chain from the base link (index 0) to the tool link (last index).
struct LinkInfo {
  std::string name;
  /// Number of actuated joints between the base and this link: columns of a point
  /// Jacobian on this link beyond this count are zero.
  int joints_before = 0;
  /// Index of the actuated joint whose motion moves this link directly relative to its
  /// parent link, or -1 when the link is attached by a fixed joint (or is the base).
  int joint_index = -1;
  bool has_inertial = false;  ///< the URDF gives this link an <inertial>
  LinkInertial inertial;       ///< the link's own URDF <inertial> (zero without one)
  /// The rigid body the dynamics (KDL and the ODE plant) move with this link's frame: its own
  /// <inertial> with those of the links it carries (attachedLinks(), placed at the passive
  /// joints' positions) lumped in. Equal to `inertial` when it carries no link with an
  /// <inertial> (docs/body-model.md, "Links off the chain").
  LinkInertial body_inertial;
  std::vector<CollisionShape> collisions;
  /// The URDF joint origin that attaches this link to its parent link (identity for the base).
  Eigen::Isometry3d parent_T_link_at_zero = Eigen::Isometry3d::Identity();
};

/// An actuated joint, in chain order.
struct JointInfo {
  std::string name;
  JointType type = JointType::Revolute;
  int link_index = 0;                  ///< the child link this joint moves
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the child link frame
  double lower = 0.0, upper = 0.0;     ///< position limits (rad or m); ±inf for continuous
  double velocity = 0.0;               ///< velocity limit (rad/s or m/s)
  double effort = 0.0;                 ///< effort limit (N·m or N)
};

/// A joint of the URDF tree that is not on the chain base → tool: it carries links that hang
/// off the chain (a gripper's finger joints). Nothing commands it; the body model places the
/// links behind it at `position` (robot.passive_joint_positions, docs/body-model.md).
struct PassiveJoint {
  std::string name;
  JointType type = JointType::Revolute;
  double lower = 0.0, upper = 0.0;  ///< URDF limits (±inf for continuous)
  /// A URDF <mimic> of another passive joint: position = multiplier · that joint's + offset.
  std::string mimics;
  double multiplier = 1.0, offset = 0.0;
  /// Where it is held: the scenario's value, else 0 clamped into [lower, upper].
  double position = 0.0;
};

/// A link of the URDF tree that is not on the chain but moves rigidly with a chain link: through
/// fixed joints and passive joints held at their positions (a hand below the tool link, its
/// fingers, a sensor on the forearm, a pedestal above the base).
struct AttachedLink {
  std::string name;
  int chain_link = 0;  ///< index in links() of the chain link that carries it
  /// Its frame in the carrying chain link's frame, at the passive joints' positions.
  Eigen::Isometry3d chain_T_link = Eigen::Isometry3d::Identity();
  std::vector<int> passive_joints;  ///< indices in passiveJoints() on the way from the chain link
  bool has_mass = false;            ///< a URDF <inertial> with mass > 0
  bool has_inertial = false;        ///< the URDF gives it an <inertial>
  LinkInertial inertial;            ///< its own <inertial>, in its own frame (zero without one)
  std::vector<CollisionShape> collisions;
  /// Non-empty when the link cannot be placed: a floating or planar joint lies on the way.
  std::string unplaceable;
};

class RobotModel {
 public:
  /// Parse a URDF file and build the chain base_link → tool_link. The tool point is
  /// `tool_offset` expressed in the tool link frame. Throws std::invalid_argument with a
  /// message naming the file, link, joint or field that is wrong.
  static RobotModel fromUrdfFile(const std::string& path, const std::string& base_link,
                                 const std::string& tool_link,
                                 const Eigen::Vector3d& tool_offset = Eigen::Vector3d::Zero());
  /// Same as fromUrdfFile, from the XML text itself.
  static RobotModel fromUrdfString(const std::string& xml, const std::string& base_link,
                                   const std::string& tool_link,
                                   const Eigen::Vector3d& tool_offset = Eigen::Vector3d::Zero());

  RobotModel(const RobotModel& other);
  RobotModel& operator=(const RobotModel& other);
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  // ---------------------------------------------------------------- description
  int dof() const;
  const std::string& name() const;
  const std::string& baseLink() const;
  const std::string& toolLink() const;
  const std::vector<LinkInfo>& links() const;
  const std::vector<JointInfo>& joints() const;
  /// Every other link of the URDF tree, each carried by a chain link (urdf tree order).
  const std::vector<AttachedLink>& attachedLinks() const;
  /// The joints on the way to the attached links that are not fixed.
  const std::vector<PassiveJoint>& passiveJoints() const;
  /// Hold the named passive joints at the given positions (the others at their defaults, 0
  /// clamped into their limits; a mimic joint follows its joint), re-place the attached links
  /// and re-lump their inertials into their carriers' (LinkInfo::body_inertial).
  /// Throws std::invalid_argument naming the joint: not a passive joint, a mimic joint, a
  /// value that is not finite or outside the joint's limits.
  void setPassiveJointPositions(const std::vector<std::pair<std::string, double>>& positions);
  /// Index in links() of a link of the chain; throws std::invalid_argument naming it.
  int linkIndex(const std::string& link_name) const;
  int toolLinkIndex() const;
  const Eigen::Vector3d& toolOffset() const;
  void setToolOffset(const Eigen::Vector3d& tool_offset);
  /// True when every moving link has an <inertial>; dynamics queries need it.
  bool hasDynamics() const;
  /// Total mass of the moving links (kg), with the links they carry.
  double movingMass() const;
  /// Multiply every link's mass and inertia (carried links' too) by `factor` (COMs unchanged): a model of the
  /// same arm that is `factor` times heavier, e.g. the plant of a model-mismatch test
  /// (docs/robustness.md). Throws std::invalid_argument unless factor is finite > 0.
  void scaleMasses(double factor);

  // ---------------------------------------------------------------- placement
  void setBasePlacement(const Eigen::Isometry3d& world_T_base);
  const Eigen::Isometry3d& basePlacement() const;
  /// Gravity in the world frame (default (0, 0, -9.81) m/s²).
  void setGravity(const Eigen::Vector3d& gravity_world);
  const Eigen::Vector3d& gravity() const;

  // ---------------------------------------------------------------- limits
  const Eigen::VectorXd& positionLower() const;
  const Eigen::VectorXd& positionUpper() const;
  const Eigen::VectorXd& velocityLimit() const;
  const Eigen::VectorXd& effortLimit() const;
  /// Override the URDF's limits (sizes dof; lower < upper; velocity > 0).
  void setPositionLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  void setVelocityLimits(const Eigen::VectorXd& velocity);
  /// Throws std::invalid_argument when q has the wrong size or a NaN/inf entry.
  void checkConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q, const char* what = "q") const;

  // ---------------------------------------------------------------- revision
  /// Changes with every setter call; unique across models (a copy gets its own). A
  /// RobotData remembers the revision it was built for.
  std::uint64_t revision() const;
  /// Throws std::logic_error, naming `who`, unless data.isFor(*this): the data was built
  /// for another model, or for this one before it changed. Cheap; for set-up boundaries.
  void checkData(const RobotData& data, const char* who = "RobotData") const;

  // ---------------------------------------------------------------- kinematics
  // q must have size dof() (checked by assertion only: this is the hot path; use
  // checkConfiguration at the boundary), and data must be for this model.
  /// Compute every link frame and joint axis at q into data. Allocation-free. The
  /// queries below read data as this left it.
  void forwardKinematics(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// world_T_link. Allocation-free.
  const Eigen::Isometry3d& linkPose(const RobotData& data, int link) const;
  /// The tool frame: the tool link frame moved to the tool point. Allocation-free.
  Eigen::Isometry3d toolPose(const RobotData& data) const;
  Eigen::Vector3d toolPoint(const RobotData& data) const;
  /// World position of a point fixed in a link. Allocation-free.
  Eigen::Vector3d pointPosition(const RobotData& data, int link, const Eigen::Vector3d& p_link) const;
  /// 3×dof linear Jacobian of a point fixed in a link, d(point)/dq. Allocation-free;
  /// J must be pre-sized 3×dof.
  void pointJacobian(const RobotData& data, int link, const Eigen::Vector3d& p_link,
                     Eigen::Ref<Eigen::MatrixXd> J) const;
  /// 6×dof geometric Jacobian of the tool point (rows 0–2 linear, 3–5 angular). Allocation-free.
  void toolJacobian(const RobotData& data, Eigen::Ref<Eigen::MatrixXd> J) const;
  /// Joint i's unit axis and a point on it, in the world frame.
  const Eigen::Vector3d& jointAxisWorld(const RobotData& data, int joint) const;
  const Eigen::Vector3d& jointOriginWorld(const RobotData& data, int joint) const;

  // ---------------------------------------------------------------- dynamics
  // All allocation-free, outputs pre-sized; they use data's dynamics scratch (KDL's solvers,
  // the mass matrix's own link poses) and leave its kinematics alone. They throw std::logic_error when the model has no
  // inertials (hasDynamics() is false) — a setup error, never a hot-path one for a
  // model that passed that check.
  /// Joint-space inertia matrix M(q), dof×dof, exactly symmetric: the composite-rigid-body
  /// algorithm in the world frame (model/composite_rigid_body.hpp; docs/dynamics.md).
  void massMatrix(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::MatrixXd> M) const;
  /// The same M at the q of the last forwardKinematics(kinematics, q), from those link poses
  /// instead of placing the links again (`workspace` holds the algorithm's scratch; both must
  /// be for this model). It works in the world frame about the base origin, so it differs from
  /// massMatrix(q) by rounding only (≈ 1e-15 relative near the origin, 2e-14 at 40 m).
  void massMatrixAtKinematics(const RobotData& kinematics, RobotData& workspace, Eigen::Ref<Eigen::MatrixXd> M) const;
  /// The Coriolis and centrifugal torques C(q, q̇) q̇.
  void coriolis(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> c) const;
  /// The gravity torques G(q) for the world gravity and the base placement.
  void gravityTorque(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> g) const;
  /// τ = M(q) q̈ + C(q, q̇) q̇ + G(q) by recursive Newton–Euler (our own, in the base frame;
  /// cpp/src/model/recursive_newton_euler.hpp). C and G above are KDL's ChainDynParam.
  void inverseDynamics(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                       Eigen::Ref<Eigen::VectorXd> tau) const;

 public:
  struct Impl;  ///< opaque: KDL objects stay out of the public header
 private:
  friend class RobotData;
  explicit RobotModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// *model; throws std::invalid_argument naming `who` when model is null. For the
/// constructors that take a shared model.
const RobotModel& requireModel(const std::shared_ptr<const RobotModel>& model, const char* who);

}  // namespace surfctl
