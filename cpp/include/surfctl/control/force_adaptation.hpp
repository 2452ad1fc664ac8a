#pragma once
// ForceAdaptation: the outer force loop beyond the paper (docs/force.md). The paper's law
// presses to the fixed depth ε_d = F_d / K_e, so the force is F_d only if the surface has
// exactly the stiffness K_e and the position the controller was told. This loop adapts the
// desired depth ε_d (the level the belt zone and γ_B are centred on) from the sensed
// normal force f, and estimates the surface's answer f ≈ K̂ ε⊥ + b̂ (ε⊥ the penetration by
// the controller's own surface; b̂ = K o for a surface moved by o along its normal) by
// recursive least squares with exponential forgetting (a full update each time the depth
// has moved by 0.2 mm; in between only b̂ follows the force):
//
//   ε̇_d = clamp(ω_f (F_d − f) / K̂, ±max_depth_rate),   ε_d ∈ [0, ε_max],
//   ε_max = depth_margin · ρ_m − δ            (so ε_d + δ < ρ_m always holds)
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
  double depth_margin = 0.95;    ///< ε_d + δ ≤ depth_margin · ρ_m, in (0, 1)
  double forgetting_time = 2.0;  ///< s: RLS forgetting factor λ = exp(−T / forgetting_time)
  double outlier_gate = 1.0;     ///< N: a jump larger than this from the last accepted sample is an outlier
  int outlier_periods = 8;       ///< periods an outlier must persist to be taken as real
  double stiffness_ratio_max = 20.0;  ///< K̂ used for the gain is kept in [K_e / r, r K_e]
  /// Throws std::invalid_argument naming the field (only checked when enabled).
  void validate() const;
};

struct ForceAdaptationState {
  double eps_d = 0.0;             ///< the adapted desired depth, m
  double stiffness = 0.0;         ///< K̂, N/m
  double offset = 0.0;            ///< b̂, N (the force at zero model penetration)
  double force = 0.0;             ///< the last accepted sensed normal force, N
  bool sample_used = false;       ///< this period's sample was accepted
  bool saturated = false;         ///< ε_d sits at a bound (0 or ε_max)
};

class ForceAdaptation {
 public:
  /// `eps_d0` = F_d / K_e the task starts from, `delta` and `rho_m` of the belt zone,
  /// `period` the control period T.
  ForceAdaptation(const ForceAdaptationParams& params, double eps_d0, double delta, double rho_m, double period);

  /// Back to ε_d0 and the told K_e.
  void reset();
  /// One control period of a contact phase: `penetration` ε⊥ by the controller's surface
  /// (m, may be < 0 outside it), `normal_force` the sensed f, `sensor_valid` false for a
  /// reading that is exactly zero. Allocation-free, no throw.
  const ForceAdaptationState& update(double penetration, double normal_force, bool sensor_valid);

  /// The estimator's force at penetration ε⊥: K̂ ε⊥ + b̂, never below 0.
  double predictedForce(double penetration) const;
  const ForceAdaptationState& state() const { return state_; }
  const ForceAdaptationParams& params() const { return params_; }
  bool enabled() const { return params_.enabled; }
  double maxDepth() const { return eps_max_; }
  double nominalDepth() const { return eps_d0_; }

 private:
  void estimate(double penetration, double force);

  ForceAdaptationParams params_;
  double eps_d0_, eps_max_, period_, lambda_;
  // RLS on the regressor (ε⊥ / ε_d0, 1): θ = (K ε_d0, b), both in N, so P is well scaled.
  Eigen::Vector2d theta_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Identity();
  bool have_sample_ = false;
  bool have_excitation_ = false;  // a full RLS update happened, at depth last_excited_
  double last_excited_ = 0.0;
  int outlier_count_ = 0;
  ForceAdaptationState state_;
};

}  // namespace surfctl
