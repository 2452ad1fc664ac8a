#include "model/composite_rigid_body.hpp"

#include <cassert>

namespace surfctl::detail {

CompositeRigidBodyWorkspace::CompositeRigidBodyWorkspace(std::size_t joints)
    : motion_angular(joints, Eigen::Vector3d::Zero()),
      motion_linear(joints, Eigen::Vector3d::Zero()),
      force_angular(joints, Eigen::Vector3d::Zero()),
      force_linear(joints, Eigen::Vector3d::Zero()) {}

void compositeRigidBodyMassMatrix(const ChainDescription& desc, const std::vector<Eigen::Isometry3d>& frame_T_link,
                                  CompositeRigidBodyWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> M) {
  const std::size_t n_links = desc.links.size();
  const int n = static_cast<int>(desc.joints.size());
  assert(frame_T_link.size() == n_links && ws.force_linear.size() == desc.joints.size());
  assert(M.rows() == n && M.cols() == n);
  const Eigen::Vector3d o = frame_T_link[0].translation();

  // The composite of links k..tip about o, accumulated from the tip (pass 1 of §6.2).
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  // h = Σ m c
  Eigen::Matrix3d rotational = Eigen::Matrix3d::Zero();    // Σ I_o
  for (std::size_t k = n_links - 1; k >= 1; --k) {
    const LinkInfo& link = desc.links[k];
    const LinkInertial& body = link.body_inertial;
    const Eigen::Isometry3d& T = frame_T_link[k];
    const Eigen::Matrix3d& R = T.linear();
    const Eigen::Vector3d c = (T.translation() - o) + R * body.com;
    mass += body.mass;
    first_moment += body.mass * c;
    rotational.noalias() += R * body.inertia * R.transpose();
    rotational.noalias() -= body.mass * (c * c.transpose());
    rotational.diagonal().array() += body.mass * c.squaredNorm();

    if (link.joint_index < 0) continue;
    const auto j = static_cast<std::size_t>(link.joint_index);
    const JointInfo& joint = desc.joints[j];
    const Eigen::Vector3d a = R * joint.axis;  // the axis is fixed in the child frame, which sits on the joint
    Eigen::Vector3d& w = ws.motion_angular[j];
    Eigen::Vector3d& v = ws.motion_linear[j];
    if (joint.type == JointType::Prismatic) {
      w.setZero();
      v = a;
    } else {
      w = a;
      v = (T.translation() - o).cross(a);
    }
    ws.force_angular[j].noalias() = rotational * w;
    ws.force_angular[j] += first_moment.cross(v);
    ws.force_linear[j] = mass * v - first_moment.cross(w);
  }

  // M_ij = S_iᵀ F_j for every joint i on the way to joint j (pass 2).
  for (int j = 0; j < n; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    for (int i = 0; i <= j; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const double Mij = ws.motion_angular[iu].dot(ws.force_angular[ju]) + ws.motion_linear[iu].dot(ws.force_linear[ju]);
      M(i, j) = Mij;
      M(j, i) = Mij;
    }
  }
}

}  // namespace surfctl::detail
