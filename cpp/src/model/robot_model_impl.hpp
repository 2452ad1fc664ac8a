#pragma once
// Internal: the layouts behind RobotModel and RobotData, shared by robot_model.cpp and
// robot_data.cpp (the public headers keep KDL out).

#include <cstdint>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <memory>
#include <string>
#include <vector>

#include "model/composite_rigid_body.hpp"
#include "model/recursive_newton_euler.hpp"
#include "model/urdf_chain.hpp"
#include "surfctl/model/robot_data.hpp"
#include "surfctl/model/robot_model.hpp"

namespace surfctl {

/// A value no other model state carries: every construction, copy and change of a model
/// takes a fresh one, so a RobotData can tell exactly which model state it was built for.
std::uint64_t nextModelRevision();

struct RobotModel::Impl {
  detail::ChainDescription desc;
  std::string base_link, tool_link;
  Eigen::Vector3d tool_offset = Eigen::Vector3d::Zero();
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d gravity_world{0.0, 0.0, -9.81};
  Eigen::VectorXd lower, upper, velocity, effort;
  bool has_dynamics = false;
  std::string missing_inertial;  // the first moving link without <inertial>, for the error
  std::uint64_t revision = nextModelRevision();

  int dof() const { return static_cast<int>(desc.joints.size()); }
  /// frame_T_link of every link at q with the base link at frame_T_base (forward kinematics
  /// without the joint axes).
  void placeLinks(const Eigen::Isometry3d& frame_T_base, const Eigen::Ref<const Eigen::VectorXd>& q,
                  std::vector<Eigen::Isometry3d>& frame_T_link) const;
};

struct RobotData::Impl {
  // The model state this data was built for. KDL's solvers keep a reference to
  // model->desc.chain, which is why a RobotData must not outlive its model.
  const RobotModel::Impl* model = nullptr;
  std::uint64_t revision = 0;

  // Kinematics (world frame), filled by RobotModel::forwardKinematics.
  std::vector<Eigen::Isometry3d> link_pose;
  std::vector<Eigen::Vector3d> axis_world, origin_world;
  Eigen::VectorXd kinematics_q;    // the q of those kinematics (hasKinematicsAt)
  bool has_kinematics = false;

  // The dynamics' own link poses (massMatrix and inverseDynamics leave the kinematics above
  // alone) and the composite-rigid-body and Newton-Euler algorithms' storage.
  std::vector<Eigen::Isometry3d> dynamics_pose;
  detail::CompositeRigidBodyWorkspace crba;
  detail::NewtonEulerWorkspace rnea;

  // KDL workspace and solver for C(q, q̇) q̇ and G(q), built for the model's gravity seen in
  // its base frame.
  KDL::JntArray q_kdl, qd_kdl, tau_kdl;
  KDL::JntSpaceInertiaMatrix M_kdl;
  std::unique_ptr<KDL::ChainDynParam> dyn_param;

  explicit Impl(const RobotModel::Impl& m);
  Impl(const Impl& o);
  void buildSolvers();
};

}  // namespace surfctl
