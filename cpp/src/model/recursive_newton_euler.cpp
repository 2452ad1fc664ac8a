#include "model/recursive_newton_euler.hpp"

#include <cassert>

namespace surfctl::detail {

NewtonEulerWorkspace::NewtonEulerWorkspace(std::size_t joints)
    : motion_angular(joints, Eigen::Vector3d::Zero()),
      motion_linear(joints, Eigen::Vector3d::Zero()),
      force_angular(joints, Eigen::Vector3d::Zero()),
      force_linear(joints, Eigen::Vector3d::Zero()) {}

void recursiveNewtonEuler(const ChainDescription& desc, const std::vector<Eigen::Isometry3d>& frame_T_link,
                          const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                          const Eigen::Vector3d& gravity, NewtonEulerWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau) {
  const std::size_t n_links = desc.links.size();
  const int n = static_cast<int>(desc.joints.size());
  assert(frame_T_link.size() == n_links && ws.force_linear.size() == desc.joints.size());
  assert(qd.size() == n && qdd.size() == n && tau.size() == n);
  const Eigen::Vector3d o = frame_T_link[0].translation();

  // Outward: the spatial velocity (w, v) and acceleration (alpha, a) of the current link, and
  // each link's force about o added to the joint whose child it moves with.
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero(), a = -gravity;
  int carrying = -1;  // the joint whose child link the current link moves with
  for (std::size_t k = 1; k < n_links; ++k) {
    const LinkInfo& link = desc.links[k];
    const Eigen::Isometry3d& T = frame_T_link[k];
    const Eigen::Matrix3d& R = T.linear();
    const Eigen::Vector3d p = T.translation() - o;
    if (link.joint_index >= 0) {
      const auto j = static_cast<std::size_t>(link.joint_index);
      const JointInfo& joint = desc.joints[j];
      const Eigen::Vector3d axis = R * joint.axis;  // fixed in the child frame, which sits on the joint
      Eigen::Vector3d& s_w = ws.motion_angular[j];
      Eigen::Vector3d& s_v = ws.motion_linear[j];
      if (joint.type == JointType::Prismatic) {
        s_w.setZero();
        s_v = axis;
      } else {
        s_w = axis;
        s_v = p.cross(axis);
      }
      const double rate = qd[link.joint_index], accel = qdd[link.joint_index];
      w += rate * s_w;
      v += rate * s_v;
      // A += S q̈ + V ×m (S q̇), with (w, v) ×m (x, y) = (w × x, w × y + v × x).
      alpha += accel * s_w + rate * w.cross(s_w);
      a += accel * s_v + rate * (w.cross(s_v) + v.cross(s_w));
      carrying = link.joint_index;
      ws.force_angular[j].setZero();
      ws.force_linear[j].setZero();
    }
    if (carrying < 0) continue;  // moves with the base: no joint carries it

    const LinkInertial& body = link.body_inertial;
    const Eigen::Vector3d c = p + R * body.com;
    const Eigen::Vector3d velocity_com = v + w.cross(c);
    const Eigen::Vector3d accel_com = a + alpha.cross(c) + w.cross(velocity_com);
    const Eigen::Vector3d force = body.mass * accel_com;
    const Eigen::Vector3d momentum_rate = R * (body.inertia * (R.transpose() * alpha));
    const Eigen::Vector3d angular_momentum = R * (body.inertia * (R.transpose() * w));
    const auto j = static_cast<std::size_t>(carrying);
    ws.force_angular[j] += momentum_rate + w.cross(angular_momentum) + c.cross(force);
    ws.force_linear[j] += force;
  }

  // Inward: joint j carries every link from its child to the tip.
  Eigen::Vector3d moment = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const auto ju = static_cast<std::size_t>(j);
    moment += ws.force_angular[ju];
    force += ws.force_linear[ju];
    tau[j] = ws.motion_angular[ju].dot(moment) + ws.motion_linear[ju].dot(force);
  }
}

}  // namespace surfctl::detail
