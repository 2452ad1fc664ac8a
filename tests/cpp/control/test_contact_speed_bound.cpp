// The contact part of the rate guard: the projection onto the guard's box and the normal-speed
// slab against the projection's variational inequality over random feasible points (the
// oracle: y* is the projection of y0 onto a convex set C iff (y0 − y*)ᵀ(z − y*) ≤ 0 for every
// z in C), and the speed limit v_c against its formula by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "surfctl/control/contact_speed_bound.hpp"

namespace surfctl {
namespace {

TEST(ProjectOntoBoxAndSlab, MeetsTheVariationalInequalityOfTheProjection) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int projected = 0, checked_points = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 6;
    Eigen::VectorXd lo(n), hi(n), a(n), y0(n);
    for (int i = 0; i < n; ++i) {
      lo[i] = -1.0 - std::abs(u(rng));
      hi[i] = 1.0 + std::abs(u(rng));
      a[i] = trial % 5 == 0 && i == 0 ? 0.0 : u(rng);  // a joint without coupling now and then
      y0[i] = lo[i] + (hi[i] - lo[i]) * 0.5 * (1.0 + u(rng));
    }
    const double s0 = a.dot(y0);
    // A slab that cuts the box but excludes y0 (either side), sometimes one-sided.
    const double s_lo = trial % 2 ? s0 + 0.3 * std::abs(u(rng)) + 1e-3 : -std::numeric_limits<double>::infinity();
    const double s_hi = trial % 2 ? std::numeric_limits<double>::infinity() : s0 - 0.3 * std::abs(u(rng)) - 1e-3;
    Eigen::VectorXd y = y0;
    ASSERT_TRUE(projectOntoBoxAndSlab(y, lo, hi, a, s_lo, s_hi));
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(y[i], lo[i]);
      ASSERT_LE(y[i], hi[i]);
    }
    const double s = a.dot(y);
    // Feasible when the box allows it: compare with the box's own extreme of aᵀy.
    double box_max = 0.0, box_min = 0.0;
    for (int i = 0; i < n; ++i) {
      box_max += std::max(a[i] * lo[i], a[i] * hi[i]);
      box_min += std::min(a[i] * lo[i], a[i] * hi[i]);
    }
    const bool feasible = s_lo <= box_max && s_hi >= box_min;
    if (!feasible) {
      EXPECT_NEAR(s, s_lo > s0 ? box_max : box_min, 1e-9);  // the box wins: as far as it goes
      continue;
    }
    ++projected;
    EXPECT_GE(s, s_lo - 1e-9);
    EXPECT_LE(s, s_hi + 1e-9);
    for (int k = 0; k < 400; ++k) {
      Eigen::VectorXd z(n);
      for (int i = 0; i < n; ++i) z[i] = lo[i] + (hi[i] - lo[i]) * 0.5 * (1.0 + u(rng));
      // Move z into the slab along a (clamped back into the box; keep it only if inside both).
      const double sz = a.dot(z), target = std::isfinite(s_lo) ? std::max(sz, s_lo) : std::min(sz, s_hi);
      if (a.squaredNorm() > 0.0) z += (target - sz) / a.squaredNorm() * a;
      z = z.cwiseMax(lo).cwiseMin(hi);
      if (a.dot(z) < s_lo || a.dot(z) > s_hi) continue;
      ++checked_points;
      EXPECT_LE((y0 - y).dot(z - y), 1e-9) << "trial " << trial;
    }
  }
  EXPECT_GT(projected, 150);
  EXPECT_GT(checked_points, 20000);
}

TEST(ProjectOntoBoxAndSlab, LeavesAFeasiblePointAlone) {
  Eigen::VectorXd y(3), lo = Eigen::VectorXd::Constant(3, -1.0), hi = Eigen::VectorXd::Constant(3, 1.0), a(3);
  y << 0.2, -0.1, 0.4;
  a << 1.0, 2.0, -1.0;
  const Eigen::VectorXd before = y;
  EXPECT_FALSE(projectOntoBoxAndSlab(y, lo, hi, a, -1.0, 1.0));
  EXPECT_EQ(y, before);
}

TEST(ContactSpeedLimit, IsTheSmallestJointBudgetOverItsCoupling) {
  Eigen::VectorXd k(3), u(3);
  k << 0.5, -4.0, 0.0;  // rad/s² per N; joint 2 does not feel the normal
  u << 0.6, 3.0, 1.0;
  const double T = 0.0025, K = 500.0, c = 2.0, budget = 0.01;
  const double per = T * (c + 3.0 * K * T);
  const double expected = std::min(budget * 0.6 / (0.5 * per), budget * 3.0 / (4.0 * per));
  EXPECT_NEAR(contactSpeedLimit(k, u, budget, T, K, c), expected, 1e-12 * expected);
  EXPECT_TRUE(std::isinf(contactSpeedLimit(Eigen::VectorXd::Zero(3), u, budget, T, K, c)));
  // Stiffer surface, slower contact: v_c falls with K_e.
  EXPECT_LT(contactSpeedLimit(k, u, budget, T, 5000.0, c), contactSpeedLimit(k, u, budget, T, K, c));
}

}  // namespace
}  // namespace surfctl
