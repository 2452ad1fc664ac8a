#pragma once
// Point-stabilization target on a surface (docs/design.md §2.7, §3.1; docs/reference.md).
//
// The surface task has five dimensions: the tip centre at a point (3) and the tool axis
// (the tool frame's z axis) along a direction (2: the roll about the axis is free). For a
// target (s1, s2) on the surface the point is the tip centre on the belt zone's middle
// level, BeltZone::tipCenterAt(s1, s2, δ) — the tip then presses the surface by ε_d, so
// the spring answers F_d — and the direction is −N(s1, s2).
//
// A 7-joint arm has two more degrees of freedom than the task (the roll and the arm's
// self-motion). solveSurfaceTarget() spends them on margin and on time: it runs damped
// least squares on the task with a null-space descent of MarginCost (joint-limit centring
// and barriers on every clearance of the ClearanceQuery) from several deterministic seeds,
// and from the caller's seed once more with a descent of the saturated travel time
// instead of the centring; it polishes each candidate to machine precision and keeps the
// best (task converged, then feasible, then the shortest travel time from the caller's
// seed, T = max_i |q_i − seed_i| / u_max,i). SurfaceTask and MarginCost are public
// because the path lifting (path_lifting.hpp) drives the same task with the same
// null-space term.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/geometry/scene.hpp"

namespace surfctl {

/// The 5-D surface task at the configuration of a RobotData (its last
/// model.forwardKinematics(data, q)). Allocation-free after construction.
///
///   error      e = (p_d − p,  t1·r,  t2·r)
///   Jacobian   J = (J_v;  t1ᵀ J_ω;  t2ᵀ J_ω)                       (5 × dof)
///
/// with p the tool point (tip centre), z the tool axis, a the target axis, r = θ·(z×a)/|z×a|
/// the rotation vector that turns z onto a (θ = angle(z, a)), and (t1, t2) an orthonormal
/// basis of the plane normal to z. Rotations about z (the free roll) do not change e, so
/// they are exactly the null directions the task leaves to the caller.
class SurfaceTask {
 public:
  explicit SurfaceTask(int dof);

  /// axis_target must be unit length (not checked here: the hot path).
  void evaluate(const RobotModel& model, const RobotData& data, const Eigen::Vector3d& tip_target,
                const Eigen::Vector3d& axis_target);

  using Vector5d = Eigen::Matrix<double, 5, 1>;
  using Jacobian = Eigen::Matrix<double, 5, Eigen::Dynamic>;

  const Vector5d& error() const { return error_; }
  const Jacobian& jacobian() const { return jacobian_; }
  double positionError() const { return position_error_; }  ///< |p_d − p| (m)
  double axisError() const { return axis_error_; }          ///< angle(z, a) (rad)
  /// Smallest singular value of J (rows in m and rad, as they come).
  double smallestSingularValue() const { return sigma_min_; }

  /// The metric of the joint space for solve() and projectOntoNullSpace(): the steps
  /// minimize Σ dq_i² / w_i. Default all ones. The path lifting uses w_i = u_max,i², so the
  /// minimum-norm rates are the smallest in units of each joint's rate limit (the quantity
  /// the time scaling has to bound). Throws std::invalid_argument unless size dof, > 0.
  void setJointWeights(const Eigen::VectorXd& weights);
  const Eigen::VectorXd& jointWeights() const { return weights_; }

  /// dq = W Jᵀ (J W Jᵀ + λ² I)⁻¹ rhs: the minimum-(weighted-)norm joint step for a task
  /// change rhs, with λ² = (1 − (σ_W/threshold)²) damping² below the threshold and 0 above
  /// it, σ_W the smallest singular value of J W^½ (damping only where it is needed, so
  /// Newton steps stay exact away from singularities). Allocation-free.
  void solve(const Vector5d& rhs, double damping, double threshold, Eigen::Ref<Eigen::VectorXd> dq) const;
  /// out = P W g with P = I − W Jᵀ (J W Jᵀ + λ² I)⁻¹ J: the descent direction of a cost with
  /// gradient g in the metric W, restricted to the task's null space (J out = 0 for λ = 0).
  void projectOntoNullSpace(const Eigen::Ref<const Eigen::VectorXd>& g, double damping, double threshold,
                            Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  Vector5d error_;
  Jacobian jacobian_;
  Eigen::MatrixXd tool_jacobian_;
  Eigen::VectorXd weights_;
  Eigen::Matrix<double, 5, Eigen::Dynamic> weighted_jacobian_;  ///< J W
  Eigen::Matrix<double, 5, 5> gram_;  ///< J W Jᵀ
  double sigma_min_ = 0.0;            ///< of J
  double sigma_min_weighted_ = 0.0;   ///< of J W^½
  double position_error_ = 0.0;
  double axis_error_ = 0.0;
};

/// The quantity the redundancy is spent on (smaller is better):
///
///   C(q) = w_center/n · Σ_i ((q_i − mid_i)/half_i)²
///        + w_barrier · Σ_i b(m_i; d_joint)          m_i = distance of joint i to its nearer limit
///        + w_barrier · Σ_k b(c_k; d_clear)          c_k = every clearance of the ClearanceQuery
///        + w_barrier · b(σ(q); σ_infl)              σ = smallest singular value of the task Jacobian
///
/// with b(x; d) = ((d − x)/d)³ for x < d and 0 beyond: C² at x = d, so the lifted reference
/// (which follows −∇C in the null space) stays C² and q̈_d continuous. The barriers only
/// act within the influence distances; the centring term keeps the arm away from the
/// limits everywhere else. The singularity term matters for the reference: near a
/// singular configuration of the 5-D task the minimum-norm joint rates for a given path
/// speed grow like 1/σ, and with them the duration the time scaling needs. σ does not
/// depend on the target (only on q: the task's rows span the tool point's velocity and the
/// tool axis's rotation), and its gradient is a central difference in q (2·dof extra
/// kinematics updates, only when σ < σ_infl).
struct MarginCostOptions {
  double center_weight = 1.0;
  double barrier_weight = 10.0;
  double joint_influence = 0.4;      ///< rad
  double clearance_influence = 0.10; ///< m
  double singular_influence = 0.15;  ///< smallest singular value of the task Jacobian; 0 disables the term
};

class MarginCost {
 public:
  /// Throws std::invalid_argument naming the option that is negative or not finite.
  MarginCost(const RobotModel& model, const MarginCostOptions& options = {});

  /// C(q) and ∇C(q). `data` must be at q (model.forwardKinematics(data, q)) and is at q
  /// again on return (the singularity term moves it for its finite difference); `clearances` must have been
  /// evaluated at q with a cutoff ≥ clearance_influence. gradient must have size dof.
  /// Allocation-free. Not thread-safe (holds a task workspace).
  double evaluate(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                  const ClearanceQuery& clearances, Eigen::Ref<Eigen::VectorXd> gradient) const;
  const MarginCostOptions& options() const { return options_; }

 private:
  double singularValueAt(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q) const;

  MarginCostOptions options_;
  Eigen::VectorXd lower_, upper_, mid_, half_;
  mutable SurfaceTask task_;
  mutable Eigen::VectorXd q_work_;
};

/// Distance of every joint to its nearer limit: the smallest, which joint, and the
/// smallest normalized by the joint's half range (1 = at the centre, 0 = at a limit).
struct JointMargin {
  double min_margin = 0.0;  ///< rad
  int joint = -1;
  double min_normalized = 0.0;
};
JointMargin jointMargin(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);

/// How the feasible candidates are ranked (docs/reference.md §3).
enum class TargetSelection {
  /// The shortest saturated travel time from the caller's seed, T = max_i |q_i − seed_i| / u_max,i
  /// (the least time any controller needs with |q̇_i| ≤ u_max,i); ties go to the larger margin
  /// score. Without a caller seed there is nothing to travel from: ranked as Margin.
  TravelTime,
  /// The larger margin score min(normalized joint margin, clearance / clearance_scale).
  Margin,
};

struct SurfaceIkOptions {
  double joint_margin = 0.1;       ///< rad: required distance of every joint from its limits
  double clearance_margin = 0.02;  ///< m: required value of every clearance (ClearanceQuery)
  double position_tolerance = 1e-10;  ///< m: convergence of the polish phase
  double axis_tolerance = 1e-10;      ///< rad
  int optimize_iterations = 200;  ///< per seed: task step + null-space margin descent
  int polish_iterations = 60;     ///< per seed: task only (Newton), until the tolerances hold
  int generated_seeds = 16;       ///< deterministic seeds tried in addition to the caller's
  /// Where the feasible set is small (fewer than min_feasible feasible candidates after the
  /// caller's and the generated seeds), more generated seeds follow, adaptive_batch at a time,
  /// while a batch improves the best candidate or adds a feasible one, up to
  /// max_generated_seeds generated in all (≤ generated_seeds: no search beyond them).
  int min_feasible = 3;
  int adaptive_batch = 8;
  int max_generated_seeds = 64;
  /// Damping of the least squares, applied only near singularities (it fades in below this
  /// smallest singular value of the task Jacobian), so the polish converges quadratically.
  double damping = 0.05;
  double singular_value_threshold = 0.05;
  double max_step = 0.3;           ///< rad: largest joint step per iteration (∞-norm)
  double null_space_gain = 0.05;   ///< rad per unit of ∇C per iteration
  /// Ranking of feasible candidates: score = min(normalized joint margin, clearance / scale).
  double clearance_scale = 0.10;   ///< m
  TargetSelection selection = TargetSelection::TravelTime;
  /// TravelTime with a caller seed: gain of the extra candidate's null-space descent of the
  /// travel time (rad per unit of its gradient per iteration); 0 leaves that candidate out.
  double travel_gain = 0.05;
  MarginCostOptions cost;
};

/// One polished candidate of the solver, for inspection (SurfaceIkResult::candidates).
struct SurfaceIkCandidate {
  Eigen::VectorXd q;
  int seed_index = -1;
  bool travel_descent = false;  ///< the caller's seed with the travel-time descent
  bool converged = false;
  bool feasible = false;        ///< converged and both margins met
  double score = 0.0;           ///< margin score (converged candidates)
  double travel_time = 0.0;     ///< s, from the caller's seed at u_max (0 without a seed)
  double min_joint_margin = 0.0;  ///< rad
  double min_clearance = 0.0;     ///< m
};

struct SurfaceIkResult {
  Eigen::VectorXd q;
  Eigen::Vector2d params = Eigen::Vector2d::Zero();       ///< (s1, s2) of the target
  Eigen::Vector3d tip_target = Eigen::Vector3d::Zero();   ///< tip centre on level δ
  Eigen::Vector3d axis_target = Eigen::Vector3d::Zero();  ///< −N(s1, s2)
  double position_error = 0.0;  ///< m
  double axis_error = 0.0;      ///< rad
  double min_joint_margin = 0.0;  ///< rad
  int min_joint_margin_joint = -1;
  double min_normalized_joint_margin = 0.0;
  double min_clearance = 0.0;  ///< m, over every pair of the ClearanceQuery
  std::string min_clearance_pair;
  int seed_index = -1;    ///< which seed won: 0 is the caller's seed when one was given
  bool travel_descent = false;  ///< the winner is the caller's seed's travel-time candidate
  int seeds_tried = 0;      ///< the caller's and every generated seed, the adaptive ones too
  int feasible_seeds = 0;   ///< feasible candidates (the travel candidate counts too)
  /// T = max_i |q_i − seed_i| / u_max,i of q from the caller's seed (s); 0 without a seed.
  double travel_time = 0.0;
  std::vector<SurfaceIkCandidate> candidates;  ///< every polished candidate, in the order tried
};

/// Solve for q_d with the tip centre at belt.tipCenterAt(s1, s2, δ) and the tool axis along
/// −N(s1, s2) of belt.surface(), inside the joint limits by options.joint_margin and with
/// every clearance of (model, scene) above options.clearance_margin. `seed` (size dof, or
/// empty for none) is tried first, e.g. the current configuration; the generated seeds
/// follow. Deterministic. Throws std::invalid_argument for bad inputs (seed size, options,
/// s2 outside the surface's bounds) and std::runtime_error when no seed gives a feasible
/// q_d, naming how many seeds were tried and the condition that failed for the best
/// candidate (the least violation of the margins).
SurfaceIkResult solveSurfaceTarget(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                                   const Eigen::Vector2d& s1s2, const Eigen::VectorXd& seed = Eigen::VectorXd(),
                                   const SurfaceIkOptions& options = SurfaceIkOptions());

/// Same, for a world point: its closest point on belt.surface() is the target.
SurfaceIkResult solveSurfaceTarget(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                                   const Eigen::Vector3d& point, const Eigen::VectorXd& seed = Eigen::VectorXd(),
                                   const SurfaceIkOptions& options = SurfaceIkOptions());

/// The same solver for any tool target: the tip centre at `tip_point` and the tool axis
/// along `axis` (normalized here; finite, non-zero), e.g. a start configuration in free
/// space with the tool pointing at the surface. result.params is the (s1, s2) of the tip
/// point's closest point on scene.surface (zero when the scene has no surface). Same
/// margins, seeds, selection and errors as solveSurfaceTarget.
SurfaceIkResult solveToolTarget(const RobotModel& model, const Scene& scene, const Eigen::Vector3d& tip_point,
                                const Eigen::Vector3d& axis, const Eigen::VectorXd& seed = Eigen::VectorXd(),
                                const SurfaceIkOptions& options = SurfaceIkOptions());

}  // namespace surfctl
