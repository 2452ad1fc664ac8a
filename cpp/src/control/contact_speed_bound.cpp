#include "surfctl/control/contact_speed_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surfctl {

double contactSpeedLimit(const Eigen::Ref<const Eigen::VectorXd>& k, const Eigen::Ref<const Eigen::VectorXd>& u_max,
                         double rate_budget, double period, double stiffness, double damping) {
  const double per_speed = period * (damping + 3.0 * stiffness * period);  // s·N/(m/s) per unit |k_i|
  double v = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < k.size(); ++i) {
    const double coupling = std::abs(k[i]) * per_speed;
    if (coupling > 0.0) v = std::min(v, rate_budget * u_max[i] / coupling);
  }
  return v;
}

namespace {

/// aᵀ clamp(y − λ a, lo, hi): non-increasing in λ.
double slabValue(const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::Ref<const Eigen::VectorXd>& lo,
                 const Eigen::Ref<const Eigen::VectorXd>& hi, const Eigen::Ref<const Eigen::VectorXd>& a,
                 double lambda) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) s += a[i] * std::min(std::max(y[i] - lambda * a[i], lo[i]), hi[i]);
  return s;
}

}  // namespace

bool projectOntoBoxAndSlab(Eigen::Ref<Eigen::VectorXd> y, const Eigen::Ref<const Eigen::VectorXd>& lo,
                           const Eigen::Ref<const Eigen::VectorXd>& hi, const Eigen::Ref<const Eigen::VectorXd>& a,
                           double s_lo, double s_hi) {
  const double s0 = a.dot(y);
  if (s0 >= s_lo && s0 <= s_hi) return false;
  const double target = s0 > s_hi ? s_hi : s_lo;
  const double sign = s0 > s_hi ? 1.0 : -1.0;  // λ > 0 lowers aᵀy, λ < 0 raises it
  // Past the largest λ at which some free coordinate reaches its bound, nothing moves any more.
  double reach = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double ai = sign * a[i];
    if (ai > 0.0) reach = std::max(reach, (y[i] - lo[i]) / ai);
    if (ai < 0.0) reach = std::max(reach, (y[i] - hi[i]) / ai);
  }
  double inside = 0.0, outside = reach;  // |λ|: slab side not yet met at `inside`, met (or the box's end) at `outside`
  if (sign * (slabValue(y, lo, hi, a, sign * reach) - target) <= 0.0) {
    for (int it = 0; it < 100 && outside - inside > 1e-15 * std::max(1.0, outside); ++it) {
      const double mid = 0.5 * (inside + outside);
      (sign * (slabValue(y, lo, hi, a, sign * mid) - target) > 0.0 ? inside : outside) = mid;
    }
  }
  const double lambda = sign * outside;
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = std::min(std::max(y[i] - lambda * a[i], lo[i]), hi[i]);
  return true;
}

}  // namespace surfctl
