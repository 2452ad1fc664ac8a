#include "surfctl/model/robot_model.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "model/carried_inertia.hpp"
#include "model/robot_model_impl.hpp"

namespace surfctl {

std::uint64_t nextModelRevision() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

namespace {

void requireDynamics(const RobotModel::Impl& m) {
  if (!m.has_dynamics) {
    throw std::logic_error("RobotModel '" + m.desc.robot_name +
                           "': dynamics need an <inertial> on every moving link; link '" + m.missing_inertial +
                           "' has none");
  }
}

void checkKdl(int code, const char* what) {
  // KDL returns negative codes only for size mismatches, which our own size checks
  // rule out; reaching this is a programming error.
  if (code < 0) throw std::logic_error(std::string("KDL solver failed in ") + what);
}

}  // namespace

namespace {

std::unique_ptr<RobotModel::Impl> makeImpl(detail::ChainDescription desc, const std::string& base_link,
                                           const std::string& tool_link, const Eigen::Vector3d& tool_offset) {
  if (!tool_offset.allFinite()) {
    throw std::invalid_argument("RobotModel: tool_offset must be finite");
  }
  auto impl = std::make_unique<RobotModel::Impl>();
  impl->desc = std::move(desc);
  impl->base_link = base_link;
  impl->tool_link = tool_link;
  impl->tool_offset = tool_offset;
  const int n = impl->dof();
  impl->lower.resize(n);
  impl->upper.resize(n);
  impl->velocity.resize(n);
  impl->effort.resize(n);
  for (int i = 0; i < n; ++i) {
    const JointInfo& j = impl->desc.joints[static_cast<std::size_t>(i)];
    impl->lower[i] = j.lower;
    impl->upper[i] = j.upper;
    impl->velocity[i] = j.velocity;
    impl->effort[i] = j.effort;
  }
  impl->has_dynamics = true;
  for (const LinkInfo& link : impl->desc.links) {
    if (link.joint_index >= 0 && !link.has_inertial) {
      impl->has_dynamics = false;
      impl->missing_inertial = link.name;
      break;
    }
  }
  return impl;
}

}  // namespace

RobotModel::RobotModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
// A copy is another model: data built for the original is not for the copy.
RobotModel::RobotModel(const RobotModel& other) : impl_(std::make_unique<Impl>(*other.impl_)) {
  impl_->revision = nextModelRevision();
}
RobotModel& RobotModel::operator=(const RobotModel& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(*other.impl_);
    impl_->revision = nextModelRevision();
  }
  return *this;
}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::fromUrdfFile(const std::string& path, const std::string& base_link,
                                    const std::string& tool_link, const Eigen::Vector3d& tool_offset) {
  const std::string xml = detail::readTextFile(path);
  return RobotModel(makeImpl(detail::buildChainFromUrdf(xml, "URDF file '" + path + "'", base_link, tool_link),
                             base_link, tool_link, tool_offset));
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& base_link,
                                      const std::string& tool_link, const Eigen::Vector3d& tool_offset) {
  return RobotModel(
      makeImpl(detail::buildChainFromUrdf(xml, "URDF string", base_link, tool_link), base_link, tool_link, tool_offset));
}

// ---------------------------------------------------------------- description
int RobotModel::dof() const { return impl_->dof(); }
const std::string& RobotModel::name() const { return impl_->desc.robot_name; }
const std::string& RobotModel::baseLink() const { return impl_->base_link; }
const std::string& RobotModel::toolLink() const { return impl_->tool_link; }
const std::vector<LinkInfo>& RobotModel::links() const { return impl_->desc.links; }
const std::vector<JointInfo>& RobotModel::joints() const { return impl_->desc.joints; }
int RobotModel::toolLinkIndex() const { return static_cast<int>(impl_->desc.links.size()) - 1; }
const Eigen::Vector3d& RobotModel::toolOffset() const { return impl_->tool_offset; }
bool RobotModel::hasDynamics() const { return impl_->has_dynamics; }

const std::vector<AttachedLink>& RobotModel::attachedLinks() const { return impl_->desc.attachments.links; }
const std::vector<PassiveJoint>& RobotModel::passiveJoints() const { return impl_->desc.attachments.joints; }

void RobotModel::setPassiveJointPositions(const std::vector<std::pair<std::string, double>>& positions) {
  detail::Attachments a = impl_->desc.attachments;
  for (PassiveJoint& j : a.joints) j.position = std::clamp(0.0, j.lower, j.upper);
  for (const auto& [name, value] : positions) {
    const auto it = std::find_if(a.joints.begin(), a.joints.end(), [&](const PassiveJoint& j) { return j.name == name; });
    if (it == a.joints.end()) {
      std::string names;
      for (const PassiveJoint& j : a.joints) {
        if (j.mimics.empty()) names += (names.empty() ? "" : ", ") + j.name;
      }
      throw std::invalid_argument("joint '" + name + "' is not a passive joint of the model (passive joints: " +
                                  (names.empty() ? std::string("none") : names) + ")");
    }
    if (!it->mimics.empty()) {
      throw std::invalid_argument("joint '" + name + "' mimics joint '" + it->mimics + "'; set '" + it->mimics +
                                  "' instead");
    }
    if (!std::isfinite(value) || value < it->lower || value > it->upper) {
      throw std::invalid_argument("joint '" + name + "' = " + formatNumber(value) + ", expected a finite value in [" +
                                  formatNumber(it->lower) + ", " + formatNumber(it->upper) + "]");
    }
    it->position = value;
  }
  detail::placeAttachments(a);
  impl_->desc.attachments = std::move(a);
  detail::lumpCarriedInertials(impl_->desc);
  impl_->revision = nextModelRevision();
}

int RobotModel::linkIndex(const std::string& link_name) const {
  const auto& links = impl_->desc.links;
  std::string names;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
    names += (i ? ", " : "") + links[i].name;
  }
  throw std::invalid_argument("RobotModel: link '" + link_name + "' is not on the chain (chain links: " + names + ")");
}

void RobotModel::setToolOffset(const Eigen::Vector3d& tool_offset) {
  if (!tool_offset.allFinite()) throw std::invalid_argument("RobotModel: tool_offset must be finite");
  impl_->tool_offset = tool_offset;
  impl_->revision = nextModelRevision();
}

double RobotModel::movingMass() const {
  double m = 0.0;
  for (const LinkInfo& link : impl_->desc.links) {
    if (link.joints_before > 0) m += link.body_inertial.mass;
  }
  return m;
}

namespace {
// Every inertial scaleMasses multiplies: the chain links' own, their lumped bodies', the
// attached links' own (kept scaled so that a later setPassiveJointPositions re-lumps them so).
std::vector<LinkInertial*> scaledInertials(detail::ChainDescription& desc) {
  std::vector<LinkInertial*> out;
  for (LinkInfo& link : desc.links) {
    out.push_back(&link.inertial);
    out.push_back(&link.body_inertial);
  }
  for (AttachedLink& a : desc.attachments.links) out.push_back(&a.inertial);
  return out;
}
}  // namespace

void RobotModel::scaleMasses(double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) {
    throw std::invalid_argument("RobotModel::scaleMasses: factor = " + formatNumber(factor) +
                                ", expected a finite value > 0");
  }
  Impl& d = *impl_;
  for (LinkInertial* in : scaledInertials(d.desc)) {
    in->mass *= factor;
    in->inertia *= factor;
  }
  // Rebuild the KDL chain with scaled segment inertias (a RigidBodyInertia scales
  // linearly in the mass: m, m·c and the rotational inertia all carry the factor).
  KDL::Chain scaled;
  for (const KDL::Segment& seg : d.desc.chain.segments) {
    scaled.addSegment(KDL::Segment(seg.getName(), seg.getJoint(), seg.getFrameToTip(), factor * seg.getInertia()));
  }
  d.desc.chain = scaled;
  d.revision = nextModelRevision();  // data built before holds solvers on the old inertias
}

// ---------------------------------------------------------------- placement
void RobotModel::setBasePlacement(const Eigen::Isometry3d& world_T_base) {
  const Eigen::Matrix3d& R = world_T_base.linear();
  if (!world_T_base.matrix().allFinite() || !(R.transpose() * R).isIdentity(1e-9) || std::abs(R.determinant() - 1.0) > 1e-9) {
    throw std::invalid_argument("RobotModel: base placement must be a finite rigid transform (orthonormal rotation, det +1)");
  }
  impl_->world_T_base = world_T_base;
  impl_->revision = nextModelRevision();
}
const Eigen::Isometry3d& RobotModel::basePlacement() const { return impl_->world_T_base; }

void RobotModel::setGravity(const Eigen::Vector3d& gravity_world) {
  if (!gravity_world.allFinite()) throw std::invalid_argument("RobotModel: gravity must be finite");
  impl_->gravity_world = gravity_world;
  impl_->revision = nextModelRevision();
}
const Eigen::Vector3d& RobotModel::gravity() const { return impl_->gravity_world; }

// ---------------------------------------------------------------- limits
const Eigen::VectorXd& RobotModel::positionLower() const { return impl_->lower; }
const Eigen::VectorXd& RobotModel::positionUpper() const { return impl_->upper; }
const Eigen::VectorXd& RobotModel::velocityLimit() const { return impl_->velocity; }
const Eigen::VectorXd& RobotModel::effortLimit() const { return impl_->effort; }

void RobotModel::setPositionLimits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const int n = dof();
  if (lower.size() != n || upper.size() != n) {
    throw std::invalid_argument("RobotModel: position limits need " + std::to_string(n) + " entries each, got " +
                                std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  }
  for (int i = 0; i < n; ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || !(lower[i] < upper[i])) {
      throw std::invalid_argument("RobotModel: position limits of joint '" + joints()[static_cast<std::size_t>(i)].name +
                                  "' are lower=" + formatNumber(lower[i]) + ", upper=" + formatNumber(upper[i]) +
                                  "; expected lower < upper");
    }
  }
  impl_->lower = lower;
  impl_->upper = upper;
  impl_->revision = nextModelRevision();
}

void RobotModel::setVelocityLimits(const Eigen::VectorXd& velocity) {
  const int n = dof();
  if (velocity.size() != n) {
    throw std::invalid_argument("RobotModel: velocity limits need " + std::to_string(n) + " entries, got " +
                                std::to_string(velocity.size()));
  }
  for (int i = 0; i < n; ++i) {
    if (!(velocity[i] > 0.0) || std::isnan(velocity[i])) {
      throw std::invalid_argument("RobotModel: velocity limit of joint '" + joints()[static_cast<std::size_t>(i)].name +
                                  "' is " + formatNumber(velocity[i]) + "; expected a value > 0");
    }
  }
  impl_->velocity = velocity;
  impl_->revision = nextModelRevision();
}

void RobotModel::checkConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q, const char* what) const {
  if (q.size() != dof()) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(q.size()) + " entries; expected " +
                                std::to_string(dof()) + " (one per joint)");
  }
  for (int i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "] = " + formatNumber(q[i]) +
                                  "; expected a finite value");
    }
  }
}

const RobotModel& requireModel(const std::shared_ptr<const RobotModel>& model, const char* who) {
  if (!model) throw std::invalid_argument(std::string(who) + ": the model is null");
  return *model;
}

// ---------------------------------------------------------------- revision
std::uint64_t RobotModel::revision() const { return impl_->revision; }

void RobotModel::checkData(const RobotData& data, const char* who) const {
  if (!data.isFor(*this)) {
    throw std::logic_error(std::string(who) + ": the RobotData was built for another RobotModel, or for '" + name() +
                           "' before it changed (gravity, base placement, masses, limits or tool offset); build a "
                           "new RobotData for the model as it is now");
  }
}

// ---------------------------------------------------------------- kinematics
void RobotModel::Impl::placeLinks(const Eigen::Isometry3d& frame_T_base, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  std::vector<Eigen::Isometry3d>& frame_T_link) const {
  const auto& links = desc.links;
  frame_T_link[0] = frame_T_base;
  for (std::size_t k = 1; k < links.size(); ++k) {
    const LinkInfo& link = links[k];
    Eigen::Isometry3d parent_T_link = link.parent_T_link_at_zero;
    if (link.joint_index >= 0) {
      const JointInfo& joint = desc.joints[static_cast<std::size_t>(link.joint_index)];
      const double qi = q[link.joint_index];
      if (joint.type == JointType::Prismatic) {
        parent_T_link.translation() += parent_T_link.linear() * (joint.axis * qi);
      } else {
        parent_T_link.linear() = parent_T_link.linear() * Eigen::AngleAxisd(qi, joint.axis).toRotationMatrix();
      }
    }
    frame_T_link[k] = frame_T_link[k - 1] * parent_T_link;
  }
}

void RobotModel::forwardKinematics(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  assert(data.isFor(*this));
  const Impl& m = *impl_;
  RobotData::Impl& d = *data.impl_;
  m.placeLinks(m.world_T_base, q, d.link_pose);
  for (const JointInfo& joint : m.desc.joints) {
    // The axis is fixed in the child frame and the child frame sits on the joint.
    const auto j = static_cast<std::size_t>(&joint - m.desc.joints.data());
    const Eigen::Isometry3d& T = d.link_pose[static_cast<std::size_t>(joint.link_index)];
    d.axis_world[j] = T.linear() * joint.axis;
    d.origin_world[j] = T.translation();
  }
  d.kinematics_q = q;
  d.has_kinematics = true;
}

const Eigen::Isometry3d& RobotModel::linkPose(const RobotData& data, int link) const {
  assert(data.isFor(*this));
  return data.impl_->link_pose[static_cast<std::size_t>(link)];
}

Eigen::Isometry3d RobotModel::toolPose(const RobotData& data) const {
  assert(data.isFor(*this));
  Eigen::Isometry3d T = data.impl_->link_pose.back();
  T.translation() = T * impl_->tool_offset;
  return T;
}

Eigen::Vector3d RobotModel::toolPoint(const RobotData& data) const {
  assert(data.isFor(*this));
  return data.impl_->link_pose.back() * impl_->tool_offset;
}

Eigen::Vector3d RobotModel::pointPosition(const RobotData& data, int link, const Eigen::Vector3d& p_link) const {
  assert(data.isFor(*this));
  return data.impl_->link_pose[static_cast<std::size_t>(link)] * p_link;
}

void RobotModel::pointJacobian(const RobotData& data, int link, const Eigen::Vector3d& p_link,
                               Eigen::Ref<Eigen::MatrixXd> J) const {
  assert(data.isFor(*this));
  const Impl& m = *impl_;
  const RobotData::Impl& d = *data.impl_;
  const Eigen::Vector3d p = d.link_pose[static_cast<std::size_t>(link)] * p_link;
  const int before = m.desc.links[static_cast<std::size_t>(link)].joints_before;
  for (int j = 0; j < dof(); ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (j >= before) {
      J.col(j).setZero();
    } else if (m.desc.joints[ju].type == JointType::Prismatic) {
      J.col(j) = d.axis_world[ju];
    } else {
      J.col(j) = d.axis_world[ju].cross(p - d.origin_world[ju]);
    }
  }
}

void RobotModel::toolJacobian(const RobotData& data, Eigen::Ref<Eigen::MatrixXd> J) const {
  assert(data.isFor(*this));
  const Impl& m = *impl_;
  const RobotData::Impl& d = *data.impl_;
  const Eigen::Vector3d p = toolPoint(data);
  for (int j = 0; j < dof(); ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (m.desc.joints[ju].type == JointType::Prismatic) {
      J.col(j).head<3>() = d.axis_world[ju];
      J.col(j).tail<3>().setZero();
    } else {
      J.col(j).head<3>() = d.axis_world[ju].cross(p - d.origin_world[ju]);
      J.col(j).tail<3>() = d.axis_world[ju];
    }
  }
}

const Eigen::Vector3d& RobotModel::jointAxisWorld(const RobotData& data, int joint) const {
  assert(data.isFor(*this));
  return data.impl_->axis_world[static_cast<std::size_t>(joint)];
}
const Eigen::Vector3d& RobotModel::jointOriginWorld(const RobotData& data, int joint) const {
  assert(data.isFor(*this));
  return data.impl_->origin_world[static_cast<std::size_t>(joint)];
}

// ---------------------------------------------------------------- dynamics
void RobotModel::massMatrix(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            Eigen::Ref<Eigen::MatrixXd> M) const {
  assert(data.isFor(*this));
  requireDynamics(*impl_);
  RobotData::Impl& d = *data.impl_;
  // M does not depend on where the base is placed (the kinetic energy of a motion does not),
  // so the links are placed in the base frame: no digits lost to a base far from the origin.
  impl_->placeLinks(Eigen::Isometry3d::Identity(), q, d.dynamics_pose);
  detail::compositeRigidBodyMassMatrix(impl_->desc, d.dynamics_pose, d.crba, M);
}

void RobotModel::massMatrixAtKinematics(const RobotData& kinematics, RobotData& workspace,
                                       Eigen::Ref<Eigen::MatrixXd> M) const {
  assert(kinematics.isFor(*this) && workspace.isFor(*this));
  requireDynamics(*impl_);
  detail::compositeRigidBodyMassMatrix(impl_->desc, kinematics.impl_->link_pose, workspace.impl_->crba, M);
}

void RobotModel::coriolis(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> c) const {
  assert(data.isFor(*this));
  requireDynamics(*impl_);
  RobotData::Impl& d = *data.impl_;
  d.q_kdl.data = q;
  d.qd_kdl.data = qd;
  checkKdl(d.dyn_param->JntToCoriolis(d.q_kdl, d.qd_kdl, d.tau_kdl), "JntToCoriolis");
  c = d.tau_kdl.data;
}

void RobotModel::gravityTorque(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                               Eigen::Ref<Eigen::VectorXd> g) const {
  assert(data.isFor(*this));
  requireDynamics(*impl_);
  RobotData::Impl& d = *data.impl_;
  d.q_kdl.data = q;
  checkKdl(d.dyn_param->JntToGravity(d.q_kdl, d.tau_kdl), "JntToGravity");
  g = d.tau_kdl.data;
}

void RobotModel::inverseDynamics(RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd,
                                 const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau) const {
  assert(data.isFor(*this));
  requireDynamics(*impl_);
  RobotData::Impl& d = *data.impl_;
  // In the base frame, as for M: τ does not depend on where the base is placed once gravity
  // is seen in the base's axes.
  impl_->placeLinks(Eigen::Isometry3d::Identity(), q, d.dynamics_pose);
  const Eigen::Vector3d g_base = impl_->world_T_base.linear().transpose() * impl_->gravity_world;
  detail::recursiveNewtonEuler(impl_->desc, d.dynamics_pose, qd, qdd, g_base, d.rnea, tau);
}

}  // namespace surfctl
