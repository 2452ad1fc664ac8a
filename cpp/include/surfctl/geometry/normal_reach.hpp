#pragma once
// The reach of a surface along its inward normal: how deep below a surface point p the
// segment p − t N(p) keeps p the unique closest point of the surface (for an open surface:
// of its solid's boundary, as Surface::project sees it). The belt zone's inner offset
// g1 = g − (δ + ε_d) N is regular over a set of surface points exactly when δ + ε_d stays
// below the reach of every point of the set (docs/force.md §1, docs/navigation.md §2).
//
// The reach of p is bounded by the focal distance 1/κ_max(p) (beyond it p stops being even a
// local minimum of the distance) and by the global medial axis (another part of the surface
// gets nearer first: the ellipsoid's axis sheet in the plane of its two largest axes, a
// slab's mid-plane, a cylinder's axis and caps). Both are found the same way: the set of
// depths at which p is the unique closest point is an interval [0, reach), so a bisection on
// the global projection's answer finds its end, whichever bound ends it. A test of the local
// curvature alone would miss the medial axis.
//
// Set-up code: allocates, not for the control loop.
#include <Eigen/Core>
#include <vector>

#include "surfctl/geometry/surface.hpp"

namespace surfctl {

struct NormalReachOptions {
  double cap = 10.0;            ///< m: the search stops here (a reach at least this is reported as cap)
  double tolerance = 1e-5;      ///< m: the bisection's final interval; its lower end is returned
  double sample_step = 2.5e-3;  ///< m: spacing of the samples of a neighbourhood (workRegionReach)
  double foot_spacing = 5e-3;   ///< m: a new neighbourhood is sampled every this far along the points
};

/// The largest t ≤ cap (within `tolerance`, from below) such that the foot of `p` (its closest
/// surface point) is still the unique closest point of foot − t N. Throws std::invalid_argument
/// for a non-finite p or options that are not positive.
double normalReach(const Surface& surface, const Eigen::Vector3d& p, const NormalReachOptions& options = {});

/// The smallest normalReach (at most options.cap) over the surface points within `radius` of
/// the feet of the polyline `points` (a work region: the points the tool's reference visits, in
/// order). A chord longer than `foot_spacing` is filled in; each foot is the centre of a disc of
/// that radius in its tangent plane, sampled every `sample_step` and projected onto the
/// surface; the feet that follow within `foot_spacing` share it, the disc widened to cover them.
/// options.cap for an empty polyline; pass the reach found so far as the cap to take the
/// minimum over several polylines. Throws std::invalid_argument naming the field.
double workRegionReach(const Surface& surface, const std::vector<Eigen::Vector3d>& points, double radius,
                       const NormalReachOptions& options = {});

}  // namespace surfctl
