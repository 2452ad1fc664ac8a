#pragma once
// Internal: the joint-space inertia matrix M(q) by the composite-rigid-body algorithm
// (Featherstone, "Rigid Body Dynamics Algorithms", Springer 2008, ch. 6, §6.2), formulated in
// one fixed frame for every link (not link by link) so that it runs on the link poses of
// forward kinematics. RobotModel::massMatrix places the links in the base frame: M does not
// depend on the base placement, and a base far from the world origin would cost digits.
//
// Every spatial quantity is in that frame's axes about one reference point o, the base origin. A
// rigid body's spatial inertia about o is (m, h = m c, I_o) with c its COM relative to o and
// I_o = I_com + m (|c|² 1 − c cᵀ) (Featherstone ch. 2, spatial inertia); the inertia of several bodies about
// the same point is their sum, so the composite inertia I^c_k of the links from k to the tip
// is a running sum from the tip — no frame changes between links. A joint's motion subspace
// S_j is the spatial velocity of its child link per unit joint rate: (a_j, p_j × a_j) for a
// revolute joint with axis a_j through p_j (relative to o), (0, a_j) for a prismatic
// one. The force that moves the composite of joint j's child link along S_j is
// F_j = I^c_j S_j = (I_o ω + h × v, m v − h × ω) for S_j = (ω, v), and
// M_ij = S_iᵀ F_j for i ≤ j (joint i is on the way from the base to joint j), M_ji = M_ij.
//
// Links fixed to their parent (no joint of their own) join the composite of the next joint
// towards the base; links before the first joint move with no joint and add nothing.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "model/urdf_chain.hpp"

namespace surfctl::detail {

/// Per-joint storage of one evaluation, sized once (no allocation per call).
struct CompositeRigidBodyWorkspace {
  std::vector<Eigen::Vector3d> motion_angular, motion_linear;  // S_j = (ω_j, v_j)
  std::vector<Eigen::Vector3d> force_angular, force_linear;    // F_j = I^c_j S_j

  explicit CompositeRigidBodyWorkspace(std::size_t joints = 0);
};

/// M (dof × dof, pre-sized) from the poses of every link of `desc` in one fixed frame
/// (`frame_T_link[k]` for links[k], base first) and the links' body_inertial (their own
/// <inertial> with the carried links lumped in). Allocation-free; M is exactly symmetric.
void compositeRigidBodyMassMatrix(const ChainDescription& desc, const std::vector<Eigen::Isometry3d>& frame_T_link,
                                  CompositeRigidBodyWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> M);

}  // namespace surfctl::detail
