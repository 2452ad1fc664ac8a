#pragma once
// Test oracle: a KDL chain built from a RobotModel's description (joint origins, axes and the
// links' inertials), for the dynamics tests that compare our own algorithms with KDL's solvers.
#include <kdl/chain.hpp>

#include "surfctl/model/robot_model.hpp"

namespace surfctl::test {

inline KDL::Frame toKdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

/// Segment k-1 carries link k's joint (axis in the parent frame, through the joint origin),
/// the joint origin as tip frame and the link's body inertial (or, without the carried
/// masses, its own <inertial> only).
inline KDL::Chain kdlChain(const RobotModel& model, bool with_carried_masses = true) {
  KDL::Chain chain;
  for (std::size_t k = 1; k < model.links().size(); ++k) {
    const LinkInfo& link = model.links()[k];
    const KDL::Frame origin = toKdl(link.parent_T_link_at_zero);
    KDL::Joint joint(link.name + "_joint", KDL::Joint::None);
    if (link.joint_index >= 0) {
      const JointInfo& j = model.joints()[static_cast<std::size_t>(link.joint_index)];
      const KDL::Vector axis = origin.M * KDL::Vector(j.axis.x(), j.axis.y(), j.axis.z());
      joint = KDL::Joint(j.name, origin.p, axis, j.type == JointType::Prismatic ? KDL::Joint::TransAxis
                                                                                 : KDL::Joint::RotAxis);
    }
    const LinkInertial& b = with_carried_masses ? link.body_inertial : link.inertial;
    const Eigen::Matrix3d& I = b.inertia;
    const KDL::RigidBodyInertia inertia(b.mass, KDL::Vector(b.com.x(), b.com.y(), b.com.z()),
                                        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(link.name, joint, origin, inertia));
  }
  return chain;
}

}  // namespace surfctl::test
