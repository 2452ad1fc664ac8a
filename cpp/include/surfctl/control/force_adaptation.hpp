#pragma once
// ForceAdaptation: the outer force loop beyond the paper (docs/force.md). The paper's law
// presses to the fixed depth ε_d = F_d / K_e, so the force is F_d only if the surface has
// exactly the stiffness K_e and the position the controller was told. This loop adapts the
// desired depth ε_d (the level the belt zone and γ_B are centred on) from the sensed
// normal force f, and estimates the surface's answer f ≈ K̂ ε⊥ + ĉ ε̇⊥ + b̂ (ε⊥ the
// penetration by the controller's own surface, ε̇⊥ its rate by the period's difference;
// b̂ = K o for a surface moved by o along its normal; the damping term keeps the landing
// and the loop's own ramps from flattening K̂) by least squares with exponential
// forgetting, in centred form (the weighted means and co-moments of ε⊥, ε̇⊥ and f):
//
//   ε̇_d = clamp(ω_f (F_d − f) / K̂, ±max_depth_rate),   ε_d ∈ [0, ε_max],
//   ε_max = min(depth_margin · r − δ,         (so ε_d + δ < r always holds)
//               the body's limit)             (setBodyDepthLimit: no link but the tool enters the surface)
//
// r is the depth the belt zone's inner offset g1 stays regular within where the tool is: the
// reach of the work region (geometry/normal_reach.hpp; setWorkRegionReach, SurfaceTaskController
// computes it from the target and the paths) while the tool is within the region
// (setInWorkRegion), else the whole surface's bound (ρ_m, and the solid's half thickness).
//
// K̂ is trusted only when the data determine it: its standard error σ_res sqrt((C⁻¹)₁₁)
// (C the co-moment matrix of (ε⊥, ε̇⊥), the information; σ_res the fit's residual, floored
// at a sensor's resolution) is at most a tenth of it, and the fit explains at least 80 % of
// the force's variance in the window (closed-loop data where the loop held f while ε⊥
// moved say nothing of K). Otherwise (the depth hardly moved within the forgetting window)
// the last trusted value — at first the told K_e — is kept, and only b̂ follows the data,
// through their weighted mean.
//
// With the inner loop holding ε⊥ ≈ ε_d + const, f follows ḟ ≈ (K / K̂) ω_f (F_d − f): a first
// order loop of bandwidth ω_f once K̂ ≈ K, chosen an order of magnitude below the inner
// loop's (docs/force.md §2 has the time-scale argument).
//
// A sample is used only when it can be trusted: a reading of exactly zero (a dropped-out
// sensor: an ideal or noisy sensor in contact never reads an exact 0) or a non-finite one
// freezes the loop and the estimator; a jump of more than `outlier_gate` from the last
// accepted sample is held back as a spike unless it persists for `outlier_periods` periods
// (then it is a real change, a landing say). Whatever gets through moves ε_d by at most
// max_depth_rate · T per period, so even an accepted outlier has a bounded effect.
//
// Real-time contract: construct (validates, throws std::invalid_argument naming the field);
// update() allocates nothing and never throws.
#include <Eigen/Core>

namespace surfctl {

struct ForceAdaptationParams {
  bool enabled = false;          ///< off: the paper's law, bit for bit
  double desired_force = 0.0;    ///< F_d, N (> 0 when enabled)
  double stiffness = 0.0;        ///< K_e the controller was told, N/m (> 0 when enabled): K̂'s start
  double bandwidth = 2.5;        ///< ω_f, rad/s: the force loop's pole
  double max_depth_rate = 0.05;  ///< bound on |dε_d/dt|, m/s
  double depth_margin = 0.95;    ///< ε_d + δ ≤ depth_margin · the depth bound (ρ_m or the work region's reach), in (0, 1)
  double forgetting_time = 2.0;  ///< s: the fit's forgetting factor λ = exp(−T / forgetting_time)
  double outlier_gate = 1.0;     ///< N: a jump larger than this from the last accepted sample is an outlier
  int outlier_periods = 8;       ///< periods an outlier must persist to be taken as real
  double stiffness_ratio_max = 20.0;  ///< K̂ used for the gain is kept in [K_e / r, r K_e]
  /// m: how far from its reference the tool may stray while the depth adapts — the
  /// neighbourhood of the work region (with the tip radius) whose reach bounds the depth
  /// (docs/force.md §1 has the measured tracking errors it covers).
  double work_region_allowance = 0.01;
  /// m: the smallest clearance between the surface and any body sphere (every link but the
  /// tool's) that the depth may leave (the same 2 cm path lifting keeps along the reference).
  double body_clearance_margin = 0.02;
  /// Throws std::invalid_argument naming the field (only checked when enabled).
  void validate() const;
};

/// Which bound the depth may not pass: the belt zone's (ε_d + δ ≤ depth_margin · the depth bound) or
/// the body's (the clearance of the links to the surface).
enum class DepthLimit { BeltZone, BodyClearance };
const char* toString(DepthLimit limit);

struct ForceAdaptationState {
  double eps_d = 0.0;             ///< the adapted desired depth, m
  double stiffness = 0.0;         ///< K̂ in use, N/m: the last trusted estimate (the told K_e before one)
  double stiffness_fit = 0.0;     ///< the least-squares slope of the window, trusted or not, N/m
  /// Its standard error, N/m (+inf until the depth has moved at all): the confidence.
  double stiffness_std_error = 0.0;
  /// The share of the window's force variance the fit explains (R², 0 without a fit).
  double force_explained = 0.0;
  /// The fit is in use: its standard error ≤ a tenth of it and force_explained ≥ 0.8.
  bool stiffness_trusted = false;
  double offset = 0.0;            ///< b̂, N (the force at zero model penetration)
  double damping = 0.0;           ///< ĉ, N s/m, of the last trusted fit (0 before one)
  double force = 0.0;             ///< the last accepted sensed normal force, N
  bool sample_used = false;       ///< this period's sample was accepted
  bool saturated = false;         ///< ε_d sits at a bound (0 or ε_max)
  double depth_limit = 0.0;       ///< ε_max this period, m
  DepthLimit limit = DepthLimit::BeltZone;  ///< the bound that sets depth_limit
  /// m: the depth the estimate says F_d needs, ε_d + (F_d − f) / K̂ (contact samples only).
  double needed_depth = 0.0;
  /// F_d is out of reach: ε_d has sat on depth_limit with the force short of F_d by more
  /// than 5 % for 0.25 s (cleared after 0.25 s otherwise).
  bool unreachable = false;
};

class ForceAdaptation {
 public:
  /// `eps_d0` = F_d / K_e the task starts from, `delta` of the belt zone, `depth_bound` the
  /// depth its inner offset stays regular within over the whole surface (ρ_m, or a solid's
  /// half thickness if smaller), `period` the control period T.
  ForceAdaptation(const ForceAdaptationParams& params, double eps_d0, double delta, double depth_bound,
                  double period);

  /// Back to ε_d0 and the told K_e.
  void reset();
  /// The deepest ε_d the body allows this period (m; +inf: no limit), from the smallest
  /// body-to-surface clearance (SurfaceTaskController computes it). Allocation-free.
  void setBodyDepthLimit(double limit) noexcept { body_limit_ = limit; }
  /// Set-up: the reach of the work region (the surface around every point the contact phases'
  /// references visit); while the tool is in it the depth may grow to depth_margin · reach − δ.
  /// Throws std::invalid_argument naming "reach" if that is below eps_d0 (or reach is not > 0).
  void setWorkRegionReach(double reach);
  /// Whether the tool is in the work region this period (its foot within
  /// params().work_region_allowance of its reference's); outside it the whole surface's bound
  /// holds, and ε_d follows it at once. Allocation-free.
  void setInWorkRegion(bool in_region) noexcept { in_region_ = in_region; }
  /// One control period of a contact phase: `penetration` ε⊥ by the controller's surface
  /// (m, may be < 0 outside it), `normal_force` the sensed f, `sensor_valid` false for a
  /// reading that is exactly zero. Allocation-free, no throw.
  const ForceAdaptationState& update(double penetration, double normal_force, bool sensor_valid);

  /// The estimator's static force at penetration ε⊥: K̂ ε⊥ + b̂, never below 0.
  double predictedForce(double penetration) const;
  const ForceAdaptationState& state() const { return state_; }
  const ForceAdaptationParams& params() const { return params_; }
  bool enabled() const { return params_.enabled; }
  /// The belt zone's bound on ε_d in the work region, depth_margin · reach − δ (the whole
  /// surface's bound wholeSurfaceMaxDepth() until setWorkRegionReach).
  double maxDepth() const { return region_eps_max_; }
  /// depth_margin · depth_bound − δ: the bound outside the work region.
  double wholeSurfaceMaxDepth() const { return eps_max_; }
  /// The work region's reach (setWorkRegionReach; the whole surface's depth_bound before, 0 when disabled).
  double workRegionReach() const { return region_reach_; }
  double nominalDepth() const { return eps_d0_; }

 private:
  void estimate(double penetration, double force);
  void checkReach(bool short_of_fd);

  ForceAdaptationParams params_;
  double eps_d0_, eps_max_, period_, lambda_;
  double delta_ = 0.0, region_eps_max_ = 0.0, region_reach_ = 0.0;
  bool in_region_ = false;
  double body_limit_ = 0.0;
  // The exponentially weighted window of contact samples x = (ε⊥, ε̇⊥, f): total weight,
  // means and centred co-moments Σ w (x − x̄)(x − x̄)ᵀ.
  double weight_ = 0.0;
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d comoment_ = Eigen::Matrix3d::Zero();
  double last_penetration_ = 0.0, depth_rate_ = 0.0;
  bool have_penetration_ = false;
  bool have_sample_ = false;
  int outlier_count_ = 0;
  double reach_time_ = 0.0;  // s the unreachable condition has differed from state_.unreachable
  ForceAdaptationState state_;
};

}  // namespace surfctl
