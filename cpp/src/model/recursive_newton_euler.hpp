#pragma once
// Internal: inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + G(q) by the recursive Newton–Euler
// algorithm (Featherstone, "Rigid Body Dynamics Algorithms", Springer 2008, ch. 5, §5.3),
// formulated, like composite_rigid_body.hpp, in one fixed frame for every link so that it runs
// on the link poses of forward kinematics with no frame change between links.
//
// Spatial motion is (ω, v) with v the velocity of the body point at the reference point o
// (the base origin); a joint's motion subspace S_j is (a_j, p_j × a_j) for a revolute joint
// with axis a_j through p_j (relative to o), (0, a_j) for a prismatic one. Outward pass:
// V_k = V_parent + S_j q̇_j and A_k = A_parent + S_j q̈_j + V_k ×m S_j q̇_j (in a fixed frame
// Ṡ_j = V_k ×m S_j), starting from A_0 = (0, −g) so that gravity is a base acceleration. Each
// link's Newton–Euler equations are taken at its centre of mass c: the classical acceleration
// of the COM a_c = a + α × c + ω × (v + ω × c), force m a_c, moment I_w α + ω × I_w ω (I_w the
// COM inertia in the frame's axes), moved to o by n_o = n_c + c × f. Inward pass: the force
// carried by joint j is the sum over the links from its child to the tip, τ_j = S_jᵀ F_j.
//
// Links fixed to their parent move with it; links before the first joint carry no joint
// torque. The masses are the links' body_inertial (their own <inertial> with the carried
// links lumped in), as for M.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "model/urdf_chain.hpp"

namespace surfctl::detail {

/// Per-joint storage of one evaluation, sized once (no allocation per call).
struct NewtonEulerWorkspace {
  std::vector<Eigen::Vector3d> motion_angular, motion_linear;  // S_j = (ω_j, v_j)
  std::vector<Eigen::Vector3d> force_angular, force_linear;    // f_k of the link carrying joint j's child

  explicit NewtonEulerWorkspace(std::size_t joints = 0);
};

/// τ (dof, pre-sized) at (q̇, q̈) from the poses of every link of `desc` in one fixed frame
/// (`frame_T_link[k]` for links[k] at q, base first) and gravity in that frame's axes.
/// Allocation-free.
void recursiveNewtonEuler(const ChainDescription& desc, const std::vector<Eigen::Isometry3d>& frame_T_link,
                          const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                          const Eigen::Vector3d& gravity, NewtonEulerWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau);

}  // namespace surfctl::detail
