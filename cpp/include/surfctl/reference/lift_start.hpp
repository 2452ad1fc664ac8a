#pragma once
// The start of a lifted reference (docs/reference.md, "The start of the lifted path").
//
// liftPath follows the configuration family it starts in: the same tool pose reached with
// another IK solution, or with a joint turned by 2π, is another family, and one family may
// drift into a joint's margin where another keeps clear of every limit. chooseLiftStart
// picks the start:
//
//  1. The first start (the IK's choice) with the caller's lifting options. When it lifts,
//     it is kept: nothing else is tried, and the result is exactly liftPath's.
//  2. Otherwise every start and its 2π-equivalents (a revolute joint whose range exceeds 2π
//     takes q_i + 2πk inside its limits by the joint margin; the same pose) is probed: a
//     lifting on a coarse grid with the limit guard on (PathLiftingOptions::limit_guard: the
//     null space is spent on the joint limits first). A probe that is refused is rejected.
//  3. The probes that lift are ranked by their path margin, min(1, min_u m(u) / d_joint,
//     min_u c(u) / d_clear) with m the smallest joint margin, c the smallest clearance and
//     d the barriers' influence distances (margins beyond the barriers count as equal);
//     margins within `tie` of the best go to the shortest travel time from the seed (the
//     IK's own ranking; the candidates' order without a seed). The best is lifted on the
//     full grid, with the guard; a full lifting that is refused passes to the next.
//  4. When no start lifts, the refusal names how many starts were tried and the one that
//     came furthest along u, with its own refusal (joint or pair, u, margin).
//
// Continuous joints (JointType::Continuous, no limits) have no 2π-equivalent to try: every
// winding lifts to the same path shifted by 2πk, with the same margins, and liftPath does
// not wrap them, so they unwrap freely along the path.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/reference/surface_ik.hpp"
#include "surfctl/reference/surface_path.hpp"

namespace surfctl {

struct LiftStartOptions {
  bool windings = true;    ///< try the 2π-equivalents (off: the start is fixed, e.g. the end of a move)
  int max_windings = 32;   ///< equivalents per start, the fewest turns first (a bound on the product)
  int probe_steps = 100;   ///< grid of the probe liftings (≥ 4)
  int max_full_lifts = 4;  ///< full liftings tried after the probes, best ranked first (≥ 1)
  double tie = 1e-3;       ///< path margins within this of the best count as equal
  double duplicate = 1e-6; ///< rad (∞-norm): starts closer than this are one start
};

/// The chosen start and its lifted path.
struct LiftStart {
  Eigen::VectorXd q0;        ///< the start the path was lifted from
  LiftedPath lifted;
  int start = 0;             ///< index into the given starts
  Eigen::VectorXi windings;  ///< q0 = starts[start] + 2π·windings (zero: no turn)
  bool first_choice = true;  ///< step 1 lifted: the first start with the caller's options
  bool limit_guard = false;  ///< lifted with the limit guard
  int starts_tried = 1;      ///< starts lifted or probed (step 1 counts as one)
  double path_margin = 0.0;  ///< the ranking's path margin of the chosen lifting
};

/// The starts a surface target offers: target.q (the IK's choice) first, then the other
/// feasible candidates in the order the IK tried them, duplicates (within 1e-6 rad) dropped.
std::vector<Eigen::VectorXd> liftStartCandidates(const SurfaceIkResult& target);

/// The 2π-equivalents of q inside the joint limits by `joint_margin`, q itself first, then by
/// the number of turns Σ|k_i|; at most `max_count`. Revolute joints only (see above).
std::vector<Eigen::VectorXi> jointWindings(const RobotModel& model, const Eigen::VectorXd& q, double joint_margin,
                                           int max_count);

/// Lift `path` from the best of `starts` (each solving the task at u = 0; starts[0] is the
/// preferred one), as described above. `seed` (size dof, or empty) is where the arm comes from,
/// for the travel-time order. Throws std::invalid_argument for bad inputs (no starts, sizes,
/// options), the path's own refusals unchanged (see LiftRefusal), and a LiftRefusal when no
/// start lifts.
LiftStart chooseLiftStart(const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfacePath& path,
                          const std::vector<Eigen::VectorXd>& starts, const Eigen::VectorXd& seed,
                          const PathLiftingOptions& options = PathLiftingOptions(),
                          const LiftStartOptions& start_options = LiftStartOptions());

}  // namespace surfctl
