#pragma once
// planSurfaceRoute: a move in contact from one surface point to another, planned around
// the surface regions (docs/reference.md §5, docs/navigation.md §4.2).
//
// The tool moves on the belt zone's middle level g′; what it must keep clear of is the tip
// centre x(s) = BeltZone::tipCenterAt(s, δ) against every surface region and workspace
// obstacle, by the clearance margin (the same check as liftPath's step 1), and, on a bounded
// surface, the border margin. The planner:
//
// Keep-outs (options.keep_outs) count like regions for steps 1–4: a node, a shortcut or the
// curve must keep the margin from them too.
//
//  1. Grid. A uniform grid over the surface's parameter bounds, `cells` nodes along the
//     longer parameter (square cells in (s1, s2); a periodic parameter is not wrapped: a
//     route does not cross its seam). A node is free when x(s) keeps margin + inflation
//     from everything (the inflation covers what the straight edges between free nodes and
//     the smoothing may cut off).
//  2. A* over the 8-connected free nodes, from the nodes around `from` to those around
//     `to` (joined by straight segments free at the margin), edge cost the chord between
//     tip centres (metres) times 1 + w (1 − c_O/d_O)² where the tip's clearance c_O to a
//     workspace obstacle is below the standoff d_O: the tool and the wrist stand out
//     along the normal, so a route under an obstacle brings the arm's body near it (the
//     lifting checks the body; the standoff steers the route away where there is room).
//     Heuristic: the straight chord to `to` (admissible, every cost factor is >= 1).
//  3. Shortcutting: the fewest waypoints whose straight segments in (s1, s2) stay free at
//     margin + inflation and cost no more than the grid path they replace (greedy string
//     pulling).
//  4. Smoothing: a SplinePath (C²) through the waypoints. The curve itself is checked at
//     every one of `check_samples` values of u against the margin, the parameter bounds and
//     the border; if it bulges into a region, the spline is re-fitted through the A* nodes
//     themselves (every 4th, then every one), which keeps it within a cell of the grid path.
//
// Refusals (std::runtime_error naming what blocks, e.g. "region 1"): `from` or `to` itself
// closer than the margin to a region or obstacle, or over the border margin; no route (the
// message names every region, obstacle or border that bounds the part of the grid reachable
// from `from`: the end is enclosed); no smoothed curve clears the margin. Bad options or
// non-finite points throw std::invalid_argument.
//
// Offline (allocates); the result is lifted by liftPath like any path.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/reference/spline_path.hpp"

namespace surfctl {

/// A ball the tip centre must keep clear of, like a surface region: where following the
/// route took the arm's body under the clearance margin (planContactMove adds them).
struct RouteKeepOut {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m, a tip centre on g′
  double radius = 0.0;                               ///< m (> 0)
  std::string what;                                  ///< why, for refusals: "the arm's body ('link5/2/6 x obstacle 0')"
};

struct SurfaceRouteOptions {
  double clearance_margin = 0.02;  ///< m, tip centre to every region and obstacle
  double inflation = 0.01;         ///< m added to the margin for grid nodes and shortcuts
  int cells = 400;                 ///< grid intervals along the longer parameter range (>= 8)
  int check_samples = 2000;        ///< values of u at which the smoothed curve is checked (>= 10)
  double obstacle_standoff = 0.25; ///< m, d_O: tip clearance to an obstacle below which the cost rises (>= 0)
  double standoff_weight = 20.0;   ///< w (>= 0; 0: the shortest route)
  /// Balls kept clear by the clearance margin like regions (grid nodes with the inflation,
  /// shortcuts, the smoothed curve); the endpoints are not checked against them.
  std::vector<RouteKeepOut> keep_outs;
};

struct SurfaceRoute {
  std::shared_ptr<const SplinePath> path;  ///< from `from` (u = 0) to `to` (u = 1)
  int grid_nodes = 0;                      ///< nodes of the A* path (before shortcutting)
  double min_clearance = 0.0;              ///< m, of the curve, over its check samples (keep-outs count)
  std::string min_clearance_what;          ///< "region 1", "obstacle 0", a keep-out's what (or "none")
  double length = 0.0;                     ///< m, the tip centre's chord length along the curve
};

/// The tip's clearance at (s1, s2) and what it is to: the smallest of every region and
/// obstacle (+inf and "none" without any); a bounded surface's border margin counts as
/// "the border" with its (negative) shortfall when the point is within it.
struct PointClearance {
  double clearance = 0.0;
  std::string what;
};
PointClearance tipClearanceAt(const Scene& scene, const BeltZone& belt, const Eigen::Vector2d& s);

SurfaceRoute planSurfaceRoute(const Scene& scene, const BeltZone& belt, const Eigen::Vector2d& from,
                              const Eigen::Vector2d& to, const SurfaceRouteOptions& options = SurfaceRouteOptions());

}  // namespace surfctl
