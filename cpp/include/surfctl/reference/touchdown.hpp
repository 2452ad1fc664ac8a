#pragma once
// The soft touch-down (docs/force.md §7): a hover configuration above the first contact target,
// for TaskPlan::q_above. The approach first heads for it and then descends onto the target, so
// the tool meets the belt — and the surface — above its target instead of wherever the way
// from the start crosses the belt, and there is no slide in contact at an unregulated depth.
//
// The hover tip centre is on the target's normal, at the gap hoverGap(belt) above the surface,
// the tool axis along −N as at the target: outside the belt (whose outer level g2 lies δ − ε_d
// above the surface) and above the surface by at least max(δ, kMinHoverClearance). The IK starts from the target's q and ranks
// its candidates by the travel time from it, so the hover configuration is the target's own
// family of joint solutions, and the descent a short joint-space move along the normal.
#include <Eigen/Core>
#include <string>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/reference/surface_ik.hpp"

namespace surfctl {

/// m: the least distance of the hover point outside the belt.
constexpr double kMinHoverClearance = 0.02;

/// The hover gap, m: how far above the surface the hover tip sphere is, max(δ − ε_d, 0) + max(δ, 0.02 m):
/// at least max(δ, 0.02 m) outside the belt's outer level g2 and above the surface.
double hoverGap(const BeltZone& belt);
/// d_H of the hover barrier (NavigationFunction::setHoverBarrier), m: half the hover point's
/// distance outside g2, so the barrier is 1 within TaskPlan::above_radius (0.01 m) of the hover
/// point and removing it there changes nothing.
double hoverInfluence(const BeltZone& belt);
/// Why the tool cannot hover from `q0` (its tip not outside the belt's outer level, where the
/// hover barrier would not be valid), or "".
std::string hoverStartProblem(const RobotModel& model, const BeltZone& belt, const Eigen::VectorXd& q0);

/// The hover configuration above `contact` (a solveSurfaceTarget result: its params, axis and q).
/// Same margins as the target's IK (options). Throws std::runtime_error (from the IK) when no
/// feasible hover configuration exists, std::invalid_argument for bad inputs.
SurfaceIkResult solveHoverAbove(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                                const SurfaceIkResult& contact, const SurfaceIkOptions& options = SurfaceIkOptions());

}  // namespace surfctl
