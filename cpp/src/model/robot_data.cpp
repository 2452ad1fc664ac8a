#include "surfctl/model/robot_data.hpp"

#include "model/robot_model_impl.hpp"

#include <cstring>

namespace surfctl {

RobotData::Impl::Impl(const RobotModel::Impl& m) : model(&m), revision(m.revision) {
  const unsigned n = static_cast<unsigned>(m.dof());
  q_kdl.resize(n);
  qd_kdl.resize(n);
  tau_kdl.resize(n);
  M_kdl.resize(n);
  link_pose.assign(m.desc.links.size(), Eigen::Isometry3d::Identity());
  axis_world.assign(m.desc.joints.size(), Eigen::Vector3d::UnitZ());
  origin_world.assign(m.desc.joints.size(), Eigen::Vector3d::Zero());
  kinematics_q.setZero(m.dof());
  dynamics_pose.assign(m.desc.links.size(), Eigen::Isometry3d::Identity());
  crba = detail::CompositeRigidBodyWorkspace(m.desc.joints.size());
  rnea = detail::NewtonEulerWorkspace(m.desc.joints.size());
  buildSolvers();
}

RobotData::Impl::Impl(const Impl& o)
    : model(o.model),
      revision(o.revision),
      link_pose(o.link_pose),
      axis_world(o.axis_world),
      origin_world(o.origin_world),
      kinematics_q(o.kinematics_q),
      has_kinematics(o.has_kinematics),
      dynamics_pose(o.dynamics_pose),
      crba(o.crba),
      rnea(o.rnea),
      q_kdl(o.q_kdl),
      qd_kdl(o.qd_kdl),
      tau_kdl(o.tau_kdl),
      M_kdl(o.M_kdl) {
  buildSolvers();  // the solvers are not copyable; new ones on the same chain
}

void RobotData::Impl::buildSolvers() {
  // KDL's dynamics take gravity in the chain's base frame.
  const Eigen::Vector3d g_base = model->world_T_base.linear().transpose() * model->gravity_world;
  const KDL::Vector g(g_base.x(), g_base.y(), g_base.z());
  dyn_param = std::make_unique<KDL::ChainDynParam>(model->desc.chain, g);
}

RobotData::RobotData(const RobotModel& model) : impl_(std::make_unique<Impl>(*model.impl_)) {}
RobotData::RobotData(const RobotData& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
RobotData& RobotData::operator=(const RobotData& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
RobotData::RobotData(RobotData&&) noexcept = default;
RobotData& RobotData::operator=(RobotData&&) noexcept = default;
RobotData::~RobotData() = default;

bool RobotData::isFor(const RobotModel& model) const {
  return impl_ && model.impl_ && impl_->model == model.impl_.get() && impl_->revision == model.impl_->revision;
}

bool RobotData::hasKinematicsAt(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const Impl& d = *impl_;
  if (!d.has_kinematics || q.size() != d.kinematics_q.size()) return false;
  return std::memcmp(q.data(), d.kinematics_q.data(), sizeof(double) * static_cast<std::size_t>(q.size())) == 0 &&
         q.allFinite();
}

}  // namespace surfctl
