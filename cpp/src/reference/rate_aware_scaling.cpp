#include "surfctl/reference/rate_aware_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "surfctl/model/format.hpp"

namespace surfctl {

namespace {

constexpr int kNorm = 8;  // the p of the p-norm: within 8^(1/8) − 1 = 30 % of the max for 7 equal joints, exact for one
// 3-point Gauss–Legendre on [-1, 1]: nodes 0, ±√(3/5), weights 8/9, 5/9.
const double kGaussNode = std::sqrt(0.6);

}  // namespace

RateAwareScaling::RateAwareScaling(const JointTrajectory& q_of_u, const Eigen::VectorXd& budget, int sub,
                                   double floor_fraction)
    : q_of_u_(q_of_u), budget_(budget) {
  const int n = q_of_u.dof();
  if (budget.size() != n) {
    throw std::invalid_argument("RateAwareScaling: budget has size " + std::to_string(budget.size()) + ", expected " +
                                std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!(budget[i] > 0.0) || !std::isfinite(budget[i])) {
      throw std::invalid_argument("RateAwareScaling: budget[" + std::to_string(i) + "] = " + formatNumber(budget[i]) +
                                  ", expected a finite value > 0");
    }
  }
  if (sub < 1) throw std::invalid_argument("RateAwareScaling: sub = " + std::to_string(sub) + ", expected >= 1");
  if (!(floor_fraction > 0.0) || !std::isfinite(floor_fraction)) {
    throw std::invalid_argument("RateAwareScaling: floor_fraction = " + formatNumber(floor_fraction) +
                                ", expected a finite value > 0");
  }
  q_.resize(n);
  q1_.resize(n);
  q2_.resize(n);
  x_.resize(n);
  end_ = q_of_u.endTime();
  const int intervals = (q_of_u.sampleCount() - 1) * sub;
  knots_.resize(static_cast<std::size_t>(intervals) + 1);
  cumulative_.assign(knots_.size(), 0.0);
  for (int k = 0; k <= intervals; ++k) knots_[static_cast<std::size_t>(k)] = end_ * k / intervals;
  // The floor needs the mean need first: one pass without it.
  double mean = 0.0;
  for (int k = 1; k <= intervals; ++k) {
    mean += integral(knots_[static_cast<std::size_t>(k) - 1], knots_[static_cast<std::size_t>(k)]);
  }
  mean /= end_;
  if (!(mean > 0.0) || !std::isfinite(mean)) {
    throw std::invalid_argument("RateAwareScaling: the joints stand still along the whole path (mean rate need " +
                                formatNumber(mean) + ")");
  }
  floor_ = floor_fraction * mean;
  for (int k = 0; k <= intervals; ++k) {
    const double u = knots_[static_cast<std::size_t>(k)];
    if (k > 0) {
      cumulative_[static_cast<std::size_t>(k)] =
          cumulative_[static_cast<std::size_t>(k) - 1] + integral(knots_[static_cast<std::size_t>(k) - 1], u);
    }
  }
  length_ = cumulative_.back();
}

void RateAwareScaling::rateAndDerivative(double u, double& r, double& dr) const {
  const double p = needNorm(u);
  double dp = 0.0;  // its derivative: Σ (x_i/p)^(p−1) x_i'
  if (p > 0.0) dp = ((x_ / p).pow(static_cast<double>(kNorm - 1)) * (q2_.array() / budget_.array())).sum();
  r = std::hypot(p, floor_);
  dr = r > 0.0 ? p * dp / r : 0.0;
}

double RateAwareScaling::needNorm(double u) const {
  q_of_u_.sample(std::min(std::max(u, 0.0), end_), q_, q1_, q2_);
  x_ = q1_.array() / budget_.array();
  // Scaled by the largest |x_i| so that the powers neither overflow nor underflow.
  const double m = x_.abs().maxCoeff();
  return m > 0.0 ? m * std::pow((x_ / m).pow(static_cast<double>(kNorm)).sum(), 1.0 / kNorm) : 0.0;
}

// r alone (the integrals and the inversion of the set-up need no derivative, and its powers
// are half of the cost): the same operations as rateAndDerivative's r, so the same bits.
double RateAwareScaling::rate(double u) const { return std::hypot(needNorm(u), floor_); }

double RateAwareScaling::rateDerivative(double u) const {
  double r, dr;
  rateAndDerivative(u, r, dr);
  return dr;
}

double RateAwareScaling::integral(double a, double b) const {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  return half * (8.0 / 9.0 * rate(mid) + 5.0 / 9.0 * (rate(mid - half * kGaussNode) + rate(mid + half * kGaussNode)));
}

double RateAwareScaling::parameterAt(double w) const {
  if (!(w > 0.0)) return 0.0;
  if (w >= 1.0) return end_;
  const double target = w * length_;
  const std::size_t j = static_cast<std::size_t>(
      std::upper_bound(cumulative_.begin(), cumulative_.end(), target) - cumulative_.begin() - 1);
  if (j + 1 >= knots_.size()) return end_;
  double lo = knots_[j], hi = knots_[j + 1];
  // Newton on W(u) − target inside [lo, hi] (W' = r > 0), falling back to bisection.
  double u = lo + (hi - lo) * (target - cumulative_[j]) / (cumulative_[j + 1] - cumulative_[j]);
  for (int it = 0; it < 50; ++it) {
    const double f = cumulative_[j] + integral(knots_[j], u) - target;
    if (f > 0.0) hi = u; else lo = u;
    double next = u - f / rate(u);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) <= 1e-15 || hi - lo <= 1e-15) return next;
    u = next;
  }
  return u;
}

void RateAwareScaling::rates(double u, double wd, double wdd, double& ud, double& udd) const {
  double r, dr;
  rateAndDerivative(u, r, dr);
  ud = wd * length_ / r;
  udd = wdd * length_ / r - ud * ud * dr / r;
}

}  // namespace surfctl
