#pragma once
// The contact part of the dynamic controller's rate guard (docs/navigation.md §3, "Contact
// transients"). Computed torque τ = M y + C q̇ + G + J_vᵀ F_meas compensates the contact force
// measured over the *last* period; within the next one the plant's force F(t) differs from it,
// and that difference accelerates the arm by M⁻¹ J_vᵀ (F_meas − F(t)), which the guard's
// q̇ + T y does not see. For a spring–damper surface (K_e, c_e) the force along the normal
// changes by at most v (c_e + 3 K_e T) over the two periods involved (the damper's jump when
// contact starts, the spring over 2T, ODE's backward-Euler damping h K_e ≤ T K_e), for a normal
// speed v, so over one period joint i's rate moves by at most
//
//     E_i = |k_i| · v · T (c_e + 3 K_e T),   k = M⁻¹ J_vᵀ N   (rad/s² per N)
//
// Keeping E_i ≤ share · margin · u_max,i for every joint bounds the normal speed in contact by
//
//     v_c = min_i share · margin · u_max,i / (|k_i| T (c_e + 3 K_e T))      (contactSpeedLimit)
//
// and the approach to it by the braking profile v ≤ sqrt(v_c² + 2 a_b gap') with gap' the gap
// after one more period at the present speed: the tool arrives at the surface no faster than
// v_c, and while it touches it moves along N no faster than v_c either way.
#include <Eigen/Core>

namespace surfctl {

/// v_c above (m/s): +inf when no joint is coupled to the normal (every k_i = 0) or the
/// surface is rigid-free (K_e = c_e = 0).
double contactSpeedLimit(const Eigen::Ref<const Eigen::VectorXd>& k, const Eigen::Ref<const Eigen::VectorXd>& u_max,
                         double rate_budget, double period, double stiffness, double damping);

/// The y closest to `y` (Euclidean) inside the box [lo, hi] with s_lo ≤ aᵀy ≤ s_hi, written into
/// `y` (lo ≤ y ≤ hi on entry). It is clamp(y − λ a, lo, hi) for the one λ that meets the violated
/// side (the KKT conditions of the projection), found by bisection: deterministic and
/// allocation-free. When the box cannot meet the slab the box wins and y goes as far as it
/// allows. Returns whether y was changed.
bool projectOntoBoxAndSlab(Eigen::Ref<Eigen::VectorXd> y, const Eigen::Ref<const Eigen::VectorXd>& lo,
                           const Eigen::Ref<const Eigen::VectorXd>& hi, const Eigen::Ref<const Eigen::VectorXd>& a,
                           double s_lo, double s_hi);

}  // namespace surfctl
