#pragma once
// Internal: the mass of the links off the chain, lumped into the chain links that carry them
// (docs/body-model.md, "Links off the chain"). A carried link moves rigidly with its carrier
// (fixed joints, passive joints held at their positions), so for the dynamics it is part of
// the carrier's rigid body: same total mass, COM and inertia about that COM.

#include "model/urdf_chain.hpp"

namespace surfctl::detail {

/// `a` and `b` as one rigid body, both in a's frame: `a_T_b` places b's frame in a's.
/// Parallel-axis theorem about the common COM; a massless part adds only its inertia tensor.
LinkInertial combineInertials(const LinkInertial& a, const LinkInertial& b, const Eigen::Isometry3d& a_T_b);

/// Set every chain link's body_inertial (its own <inertial> plus every placeable attached link's
/// with an <inertial>, in the order of attachedLinks()) and each KDL segment's inertia from it.
/// A link that carries none keeps its own inertial bit for bit.
void lumpCarriedInertials(ChainDescription& desc);

}  // namespace surfctl::detail
