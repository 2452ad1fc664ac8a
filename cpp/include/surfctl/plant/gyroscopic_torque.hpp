#pragma once
// The gyroscopic torque of one rigid body over one integrator step (docs/plant.md §1,
// "The gyroscopic term"), for the ODE plant.
//
// Euler's equation in the world frame reads I ω̇ = τ − ω × I ω. The −ω × Iω term does no
// work (ωᵀ(ω × Iω) = 0), so it must not change the kinetic energy. ODE's own treatment
// (dBodySetGyroscopicMode, on by default) is a linearised backward-Euler step of it
// (Lacoursière 2006): stable, but it removes energy at a rate ∝ h — at one 2.5 ms step per
// control period the PA10's free swing lost 7.6 % of its energy swing. The forward
// (explicit) step adds energy instead. The midpoint rule
//   I (ω' − ω) / h = −((ω + ω') / 2) × L,   L = I ω,
// is linear in ω' and, with I held over the step, keeps ½ ωᵀ I ω exactly: multiplying by
// (ω + ω')ᵀ/2 gives ½ (ω'ᵀIω' − ωᵀIω) = 0. It is second order in h.
#include <Eigen/Core>

namespace surfctl {

/// The torque τ_g = I (ω' − ω) / h with ω' the midpoint-rule update above, i.e. what an
/// external torque must be for a semi-implicit step ω' = ω + h I⁻¹ τ_g to make that update.
/// `inertia_world`: the body's inertia about its centre of mass in world axes (symmetric
/// positive definite); `omega`: its angular velocity (world); h > 0. The system matrix
/// I − (h/2) [L]× is never singular: its symmetric part is I.
Eigen::Vector3d midpointGyroscopicTorque(const Eigen::Matrix3d& inertia_world, const Eigen::Vector3d& omega, double h);

}  // namespace surfctl
