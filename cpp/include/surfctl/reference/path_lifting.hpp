#pragma once
// Path lifting: a SurfacePath to a joint reference q_d(t), q̇_d(t), q̈_d(t) (docs/design.md §2.7,
// §3.1; docs/reference.md).
//
//  1. Geometry check. The tip centre of the path, x(u) = BeltZone::tipCenterAt(s(u), δ),
//     must keep clear of every surface region and workspace obstacle by the clearance
//     margin; the first u that does not is refused (a path is re-planned in (s1, s2), not
//     bent by the arm).
//  2. Differential IK in u on a dense uniform grid (`steps` intervals). From q(u_k), an
//     Euler step of the null-space descent of MarginCost (joint-limit centring, barriers on
//     every clearance: the same term as solveSurfaceTarget) and minimum-norm Newton steps
//     onto the 5-D task at u_{k+1} (tip centre at x(u), tool axis along −N(s(u))) — so
//     dq/du = J⁺ dx/du − k_N (I − J⁺J) ∇C. Every node solves the task to
//     position_tolerance / axis_tolerance. The reference itself must stay collision-free
//     and inside the joint limits: the navigation function pulls the arm toward q_d(t), so
//     a reference through an obstacle would block the arm at the barrier (§3.1).
//  3. Time scaling u(t) = s(t/T), the quintic smoothstep s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (C², at
//     rest at both ends: s' = s'' = 0), with T the smallest duration (rounded up to a
//     multiple of the sample period, and at least min_duration) for which
//     |q̇_d,i| = |dq_i/du| u̇ ≤ α u_max,i at every node. With time_scaling = RateAware the
//     smoothstep runs on w(u), u re-parametrized by the joints' rate need, and T = 15/8 ∫ r
//     (RateAwareScaling: the bound then holds at every instant, and a local peak of the need
//     no longer sets the pace of the whole path). α < 1 leaves the controller
//     (1 − α) u_max,i of every joint's rate for the feedback term f (the saturation of
//     docs/design.md §3 needs |q̇_d,i| < u_max,i; α = 0.5 splits the budget evenly).
//  4. Samples on the uniform time grid: dq/du and d²q/du² at the nodes from second-order
//     finite differences of the dense nodes (offline reference generation); q(u) between
//     nodes from the quintic Hermite interpolant of (q, dq/du, d²q/du²), re-projected onto
//     the task (so the tip is on the path to the tolerance at every sample);
//     q̇_d = (dq/du) u̇, q̈_d = (d²q/du²) u̇² + (dq/du) ü with the interpolant's derivatives,
//     so q̇_d and q̈_d are consistent with q_d(t). Joint margins and clearances are checked
//     at the nodes (the samples lie between nodes that are ~1e-3 apart in u).
//
// Refusals (std::runtime_error, message naming u and the condition):
//   the path's tip enters a surface region or an obstacle (region/obstacle index, clearance);
//   s(u) leaves the surface's parameter bounds;
//   the reference cannot stay inside the joint-limit margin (joint name, margin): a JointMarginError;
//   the reference cannot stay collision-free (pair name, clearance): a BodyClearanceError;
//   the task cannot be tracked: the task Jacobian is singular, or Newton does not converge.
// The last three depend on q0 and are LiftRefusals (with u); the first two do not.
// Re-planning is the caller's (pathTipClearance measures a candidate; planContactMove re-plans a
// move on a BodyClearanceError); shrinkEllipseToClear
// is the simplest re-plan for an ellipse.
// Bad inputs (q0 size, q0 not solving the task at u = 0, options) throw std::invalid_argument.
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <utility>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/reference/joint_trajectory.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/reference/surface_ik.hpp"
#include "surfctl/reference/surface_path.hpp"

namespace surfctl {

/// How liftPath spends time along u (step 3): `Uniform`, u(t) = s(t/T); `RateAware`, the
/// path re-parametrized by its joints' rate need (RateAwareScaling, rate_aware_scaling.hpp).
enum class TimeScaling { Uniform, RateAware };

struct PathLiftingOptions {
  double alpha = 0.5;              ///< |q̇_d,i| ≤ α u_max,i; in (0, 1]
  double joint_margin = 0.1;       ///< rad, required at every node
  double clearance_margin = 0.02;  ///< m, required for every clearance at every node
  int steps = 1000;                ///< intervals of the dense grid in u
  double sample_period = 0.0025;   ///< s: time grid of the JointTrajectory (the controller's period)
  double min_duration = 0.0;       ///< s: lower bound on T
  /// Minimum-norm steps in the metric diag(u_max,i²) (SurfaceTask::setJointWeights): joints
  /// with a small rate limit move less, which shortens the T the time scaling needs.
  bool rate_weighted = true;
  double null_space_gain = 1.0;    ///< k_N, rad per unit of u per unit of ∇C
  double max_null_step = 0.01;     ///< rad per step of u: caps the null-space motion near barriers
  double singular_value_threshold = 1e-3;  ///< refuse below this smallest singular value of J
  double position_tolerance = 1e-10;       ///< m, at every node and sample
  double axis_tolerance = 1e-10;           ///< rad
  TimeScaling time_scaling = TimeScaling::Uniform;
  int max_corrections = 20;        ///< Newton steps per node
  double start_tolerance = 1e-6;   ///< q0 must solve the task at u = 0 within this (m and rad)
  /// Spend the redundancy on the joint limits first: inside a joint's barrier zone
  /// (cost.joint_influence) its weight in the minimum-norm steps falls smoothly (a quintic
  /// smoothstep, so q(u) stays C²) to limit_guard_floor at joint_margin, so the task moves
  /// the other joints instead and the joint stops drifting toward its limit wherever the
  /// null space allows. Off by default: chooseLiftStart (lift_start.hpp) turns it on when
  /// the plain lifting refuses.
  bool limit_guard = false;
  double limit_guard_floor = 1e-3;  ///< in (0, 1]: the weight factor at joint_margin
  MarginCostOptions cost;
};

/// liftPath's refusals that depend on the start q0 (the reference's joint margins, its
/// clearances, the task's tracking), with the u where the lifting stopped: another start of
/// the same path may lift (chooseLiftStart, lift_start.hpp). The refusals of the path itself
/// (its tip in a region or an obstacle, outside the parameter bounds) are plain
/// std::runtime_errors: no start changes them.
class LiftRefusal : public std::runtime_error {
 public:
  LiftRefusal(const std::string& message, double u) : std::runtime_error(message), u_(u) {}
  double u() const { return u_; }  ///< the path parameter of the first node that failed

 private:
  double u_;
};

/// liftPath's refusal when the reference cannot be kept collision-free: which pair, how close
/// and where on the path, so a planner can re-plan around the arm's body (planContactMove).
class BodyClearanceError : public LiftRefusal {
 public:
  BodyClearanceError(const std::string& message, double u, std::string pair, double clearance)
      : LiftRefusal(message, u), pair_(std::move(pair)), clearance_(clearance) {}
  const std::string& pair() const { return pair_; }  ///< "link5/2/6 x obstacle 0"
  double clearance() const { return clearance_; }   ///< m, below the clearance margin

 private:
  std::string pair_;
  double clearance_;
};

/// liftPath's refusal when the reference cannot stay inside the joint-limit margin: which
/// joint and how close.
class JointMarginError : public LiftRefusal {
 public:
  JointMarginError(const std::string& message, double u, int joint, double margin)
      : LiftRefusal(message, u), joint_(joint), margin_(margin) {}
  int joint() const { return joint_; }       ///< index into model.joints()
  double margin() const { return margin_; }  ///< rad, below the joint margin

 private:
  int joint_;
  double margin_;
};

/// The time scaling of liftPath: u = s(τ) for τ = t/T ∈ [0, 1] (clamped), the quintic
/// smoothstep. Lets a consumer recover u(t) of a lifted path from its trajectory time.
double pathParameterAt(double tau);

/// The lifted reference and what was measured on it.
struct LiftedPath {
  JointTrajectory trajectory = JointTrajectory::constant(Eigen::VectorXd::Zero(1));
  double duration = 0.0;            ///< T (s)
  double alpha = 0.0;               ///< the α used
  double max_velocity_ratio = 0.0;  ///< max over samples and joints of |q̇_d,i| / u_max,i (≤ α)
  int max_velocity_joint = -1;
  double min_joint_margin = 0.0;    ///< rad, over the nodes
  int min_joint_margin_joint = -1;
  double min_joint_margin_u = 0.0;
  double min_clearance = 0.0;       ///< m, over the nodes and every pair
  std::string min_clearance_pair;
  double min_clearance_u = 0.0;
  double min_singular_value = 0.0;  ///< smallest singular value of the task Jacobian over the nodes
  double min_singular_value_u = 0.0;
  double max_position_error = 0.0;  ///< m, over the time samples
  double max_axis_error = 0.0;      ///< rad, over the time samples
  TimeScaling time_scaling = TimeScaling::Uniform;  ///< the one used
  /// u at every sample of `trajectory`: the path's point at that time (u = s(t/T) with the
  /// uniform scaling); what a consumer tracking the path in task space needs.
  Eigen::VectorXd u_samples;
  Eigen::VectorXd u_nodes;          ///< the dense grid in u (steps + 1)
  Eigen::MatrixXd q_nodes;          ///< dof × (steps + 1): q(u) at the nodes
};

/// Lift `path` (on belt.surface()) to a joint reference for (model, scene), starting from
/// q0, a configuration that solves the task at u = 0 (e.g. solveSurfaceTarget's q). The
/// trajectory starts at t = 0. See the header comment for the method and the refusals.
LiftedPath liftPath(const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfacePath& path,
                    const Eigen::VectorXd& q0, const PathLiftingOptions& options = PathLiftingOptions());

/// Clearance of the path's tip centre to every surface region and obstacle: the smallest
/// over a grid of `samples` + 1 values of u, the u where it occurs and a description
/// ("region 1", "obstacle 0"). The geometric check of step 1, for planning in (s1, s2).
struct PathClearance {
  double min_clearance = 0.0;
  double u = 0.0;
  std::string what;
};
PathClearance pathTipClearance(const Scene& scene, const BeltZone& belt, const SurfacePath& path, int samples = 1000);

/// A simple re-plan for an ellipse that meets a region or an obstacle: shrink it toward its
/// start point, s(0) fixed (so a q0 solved there stays valid), to the largest scale λ ∈ (0, 1]
/// for which pathTipClearance ≥ clearance_margin — λ = 1 returns the path unchanged. A scan
/// in steps of 0.05 finds the first clear scale, bisection refines it to 1e-4.
/// Throws std::runtime_error when even λ = 0.05 is not clear (the start itself is too close:
/// the path must start elsewhere), naming the start's clearance and what it meets.
EllipsePath shrinkEllipseToClear(const Scene& scene, const BeltZone& belt, const EllipsePath& path,
                                 double clearance_margin, int samples = 1000);

}  // namespace surfctl
