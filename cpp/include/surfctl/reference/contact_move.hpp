#pragma once
// planContactMove: a move in contact planned for the whole arm, not only its tip
// (docs/navigation.md §4.2, docs/reference.md §6).
//
// planSurfaceRoute keeps the tip clear of the regions and obstacles; the arm's body stands
// out along the surface normal behind the tool and can pass under an obstacle the tip
// clears (the obstacle's shadow). liftPath checks the body at every node and refuses with a
// BodyClearanceError naming the pair, its clearance and the route parameter u. This is the
// loop around the two:
//
//  1. plan the route (with the keep-outs so far), check the border margin, lift it from q0;
//  2. on a BodyClearanceError at u: keep the tip away from where it stood, x(s(u)) on g′ —
//     a ball of `keep_out_radius` around it becomes a keep-out of the route (a region the
//     tip must clear by the margin); when the tip of the failure lies within a keep-out's
//     radius plus `keep_out_radius` (the new route skirted it too closely), that keep-out
//     grows by `keep_out_growth` instead. A keep-out stays clear of both ends: its radius is
//     at most the distance from its centre to the nearer end's tip less the margin, the
//     inflation and half of `keep_out_radius`;
//  3. re-plan, at most `max_replans` times.
//
// Why a ball around the tip: the body's pose is a smooth function of the tip's along the
// lifted reference (the lifting is a differential IK), so the tip positions where the body
// came too close are surrounded by others where it comes close as well; the ball removes
// them, and growth handles the case where its first size did not.
//
// Refusals, std::runtime_error whose message starts with what failed ("cannot be planned: "
// for the route, then planSurfaceRoute's message; "cannot be tracked: " for the border or the
// lifting, then its message) and ends with the re-planning done, naming every keep-out and
// the pair that caused it: no route around the keep-outs; the body clearance still violated
// after `max_replans` re-plans; a violation whose tip lies too close to an end for a
// keep-out (then no route can avoid it: the message gives that distance). Refusals that are
// not body clearances (joint limits, singularities) are not re-planned. Bad options throw
// std::invalid_argument.
//
// Offline (allocates).
#include <Eigen/Core>
#include <vector>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/reference/surface_route.hpp"

namespace surfctl {

struct ContactMoveOptions {
  SurfaceRouteOptions route;    ///< its keep_outs are kept, the re-planning adds to them
  PathLiftingOptions lifting;
  int max_replans = 8;          ///< re-plans after the first route (>= 0; 0: refuse the first failure)
  double keep_out_radius = 0.05;  ///< m, the first radius of a keep-out (> 0)
  double keep_out_growth = 1.5;   ///< factor for a keep-out the next route skirted too closely (> 1)
};

struct ContactMove {
  SurfaceRoute route;
  LiftedPath lifted;
  int replans = 0;                     ///< how many times the route was re-planned
  std::vector<RouteKeepOut> keep_outs;  ///< those the re-planning added, final radii
};

ContactMove planContactMove(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                            const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Eigen::VectorXd& q0,
                            const ContactMoveOptions& options = ContactMoveOptions());

}  // namespace surfctl
