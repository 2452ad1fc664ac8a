#include "model/carried_inertia.hpp"

#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>

namespace surfctl::detail {
namespace {

// Inertia of a point mass 1 at offset d, about the origin (parallel-axis term).
Eigen::Matrix3d pointInertia(const Eigen::Vector3d& d) {
  return d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
}

KDL::RigidBodyInertia toKdl(const LinkInertial& in) {
  const Eigen::Matrix3d& I = in.inertia;
  return KDL::RigidBodyInertia(in.mass, KDL::Vector(in.com.x(), in.com.y(), in.com.z()),
                               KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

}  // namespace

LinkInertial combineInertials(const LinkInertial& a, const LinkInertial& b, const Eigen::Isometry3d& a_T_b) {
  const Eigen::Matrix3d& R = a_T_b.linear();
  const Eigen::Vector3d b_com = a_T_b * b.com;
  const Eigen::Matrix3d b_inertia = R * b.inertia * R.transpose();
  LinkInertial out;
  out.mass = a.mass + b.mass;
  if (!(b.mass > 0.0)) {
    out.com = a.com;
    out.inertia = a.inertia + b_inertia;
  } else if (!(a.mass > 0.0)) {
    out.com = b_com;
    out.inertia = a.inertia + b_inertia;
  } else {
    out.com = (a.mass * a.com + b.mass * b_com) / out.mass;
    out.inertia = a.inertia + a.mass * pointInertia(a.com - out.com) + b_inertia +
                  b.mass * pointInertia(b_com - out.com);
  }
  out.inertia = 0.5 * (out.inertia + out.inertia.transpose());
  return out;
}

void lumpCarriedInertials(ChainDescription& desc) {
  for (LinkInfo& link : desc.links) link.body_inertial = link.inertial;
  for (const AttachedLink& a : desc.attachments.links) {
    // Behind a floating or planar joint the link has no pose to lump it at (it is a hole).
    if (!a.has_inertial || !a.unplaceable.empty()) continue;
    LinkInfo& carrier = desc.links[static_cast<std::size_t>(a.chain_link)];
    carrier.body_inertial = combineInertials(carrier.body_inertial, a.inertial, a.chain_T_link);
  }
  // Segment k-1 is link k's (the base link has no segment: it does not move).
  for (std::size_t k = 1; k < desc.links.size(); ++k) {
    desc.chain.segments[k - 1].setInertia(toKdl(desc.links[k].body_inertial));
  }
}

}  // namespace surfctl::detail
