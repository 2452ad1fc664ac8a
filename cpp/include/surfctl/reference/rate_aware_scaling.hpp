#pragma once
// RateAwareScaling: the rate-aware time scaling of a lifted path (docs/reference.md §4,
// "Rate-aware time scaling").
//
// The uniform scaling u(t) = s(t/T) moves along the path at one pace, so the point where some
// joint needs the most rate per unit of u (a wrist near a singularity, the arm in an
// obstacle's shadow) sets T for the whole path. This one spends time where the joints need
// it. With b_i = α u_max,i the rate budget of joint i and q(u) the lifted path,
//
//     r(u) = √(‖(q_i'(u) / b_i)_i‖_8² + f²)   (≥ max_i |q_i'(u)| / b_i: a smooth bound on the max)
//     W(u) = ∫₀ᵘ r,  L = W(1),  w(u) = W(u)/L ∈ [0, 1],
//
// and the path is run as w(t) = s(t/T) — the quintic smoothstep on the new parameter w, so u(t)
// = w⁻¹(s(t/T)). Then u̇ = ẇ L / r(u), and for every joint and every instant
//
//     |q̇_i| / b_i = |q_i'| u̇ / b_i ≤ r u̇ = ẇ L = s'(τ) L / T ≤ 15/8 · L / T,
//
// so T = 15/8 · L keeps |q̇_d,i| ≤ α u_max,i everywhere, not only at nodes; the uniform
// scaling needs T = max_u (s'(τ(u)) max_i |q_i'(u)| / b_i), which is ≥ 15/8 · L whenever the
// rate need varies along u (the gain is the peak of that need against its mean).
//
// The floor f = floor_fraction × the mean of the p-norm over u (default 0.1, so T grows by at
// most 10 %) keeps r away from 0 where the joints nearly stand still — a lead-in whose merge
// pulls against the path's own motion stops the tip for a moment. Without it u̇ = ẇ L / r
// grows without bound there and so does ü (measured: q̈_d of 230 rad/s² in one sample on the
// loop of the tests); with it u̇ ≤ ẇ L / f.
//
// Continuity. q(u) is C² (the lifting's quintic Hermite interpolant) and r is C¹ (the p-norm
// of q' is smooth wherever q' ≠ 0, and the floor makes r smooth where it is 0), so w is
// C² in u, u(t) is C² and q_d(t) = q(u(t)) is C²:
//
//     ü = ẅ L / r − u̇² r'/r,    q̈_d = q'' u̇² + q' ü,
//
// both continuous, and both zero at the ends (ẇ = ẅ = 0 there): the reference starts and
// ends at rest with q̈_d = 0, like the uniform one. That is what the controller needs: the
// backstepping term π1 takes q̈_d (docs/navigation.md §2), so q̈_d must be bounded and
// continuous for π1 to be; q⃛_d is not used. q̈_d is larger where the need r changes fast
// (the slowing before a peak): bounded by max (|q''| u̇² + |q'| |ü|), measured in the tests.
//
// W is the composite 3-point Gauss–Legendre integral of r on `sub` sub-intervals of every
// node interval; parameterAt inverts it by Newton steps inside the bracketing sub-interval.
// Offline (allocates on construction).
#include <Eigen/Core>
#include <vector>

#include "surfctl/reference/joint_trajectory.hpp"

namespace surfctl {

class RateAwareScaling {
 public:
  /// `q_of_u`: the lifted path with u as its "time", from 0 to 1 (q', q'' its exact
  /// derivatives). `budget`: b_i > 0 per joint. Throws std::invalid_argument for a size
  /// mismatch, a budget that is not finite > 0, sub < 1, floor_fraction not finite > 0, or a
  /// path along which the joints stand still throughout.
  RateAwareScaling(const JointTrajectory& q_of_u, const Eigen::VectorXd& budget, int sub = 4,
                   double floor_fraction = 0.1);

  double length() const { return length_; }  ///< L = ∫₀¹ r du
  /// The shortest duration that keeps |q̇_i| ≤ b_i: 15/8 · L.
  double minimumDuration() const { return 1.875 * length_; }
  double rate(double u) const;             ///< r(u)
  double rateDerivative(double u) const;   ///< r'(u)
  /// Given w(t) with derivatives ẇ, ẅ: u̇ = ẇ L / r(u), ü = ẅ L / r(u) − u̇² r'(u)/r(u).
  /// u with w(u) = w (w clamped to [0, 1]); strictly increasing.
  double parameterAt(double w) const;
  void rates(double u, double wd, double wdd, double& ud, double& udd) const;

 private:
  void rateAndDerivative(double u, double& r, double& dr) const;
  double needNorm(double u) const;  // the p-norm of q'(u)/b, leaving x_ = q'/b and q2_ = q''(u)
  double integral(double a, double b) const;  ///< ∫ₐᵇ r, 3-point Gauss–Legendre

  JointTrajectory q_of_u_;
  Eigen::VectorXd budget_;
  double end_ = 1.0;            ///< the interpolant's last u (N·du, within rounding of 1)
  std::vector<double> knots_;   ///< sub-interval ends in u
  std::vector<double> cumulative_;  ///< W at the knots
  double length_ = 0.0;
  double floor_ = 0.0;          ///< f
  mutable Eigen::VectorXd q_, q1_, q2_;  // scratch
  mutable Eigen::ArrayXd x_;
};

}  // namespace surfctl
