// The outer force loop (control/force_adaptation.hpp, docs/force.md) against a contact whose
// answer is known exactly: f = K (ε⊥ + o), the inner loop a first-order lag. Whole runs on
// the ODE plant: tests/cpp/simulation/test_force_adaptation_run.cpp and
// tests/python/test_force_adaptation.py.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "alloc_counter.hpp"
#include "surfctl/control/force_adaptation.hpp"

namespace surfctl {
namespace {

constexpr double kT = 0.0025, kDelta = 0.03, kRho = 0.3;

ForceAdaptationParams enabledParams(double F_d = 2.0, double K = 100.0) {
  ForceAdaptationParams p;
  p.enabled = true;
  p.desired_force = F_d;
  p.stiffness = K;
  return p;
}

// The contact the loop acts on: the inner loop takes the tool to the commanded depth with a
// 50 ms lag (k1 = 20 1/s), the surface answers K_true (ε⊥ + o) + c ε̇⊥ when pressed.
struct LaggedContact {
  double K_true, offset, damping = 0.0, depth = -0.02;  // the tool starts 2 cm above the surface
  double rate = 0.0;
  double force() const { return depth + offset > 0.0 ? std::max(K_true * (depth + offset) + damping * rate, 0.0) : 0.0; }
  void follow(double eps_d) { moveBy(kT / 0.05 * (eps_d - depth)); }
  void moveBy(double step) {
    depth += step;
    rate = step / kT;
  }
};

double settle(ForceAdaptation& fa, LaggedContact& c, double seconds, double noise_std = 0.0) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < static_cast<int>(seconds / kT); ++k) {
    c.follow(fa.state().eps_d);
    fa.update(c.depth, c.force() + noise_std * gauss(rng), true);
  }
  return c.force();
}

TEST(ForceAdaptation, DrivesTheForceToFdWhateverTheStiffnessAndOffset) {
  struct Case {
    double K_scale, offset;
  };
  for (const Case& cs : {Case{5.0, 0.0}, Case{0.2, 0.0}, Case{1.0, 0.0088}, Case{1.0, -0.0088}, Case{5.0, 0.002}}) {
    ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
    LaggedContact c{100.0 * cs.K_scale, cs.offset};
    const double f = settle(fa, c, 4.0);
    EXPECT_NEAR(f, 2.0, 0.02) << "K x" << cs.K_scale << ", offset " << cs.offset;
    EXPECT_NEAR(fa.state().eps_d, 2.0 / c.K_true - cs.offset, 2e-4);
    EXPECT_FALSE(fa.state().saturated);
  }
}

TEST(ForceAdaptation, EstimatesTheStiffnessFromTheLanding) {
  ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact c{500.0, 0.0};
  settle(fa, c, 4.0);
  EXPECT_NEAR(fa.state().stiffness, 500.0, 25.0);
  EXPECT_NEAR(fa.predictedForce(c.depth), c.force(), 0.02);
  // The told K_e (100 N/m) is left far behind: the estimate is what the monitor predicts with.
  EXPECT_GT(std::abs(fa.predictedForce(c.depth) - 100.0 * c.depth), 1.0);
}

TEST(ForceAdaptation, SeparatesTheDampingFromTheStiffness) {
  // The paper's c_e = 2 N s/m on a 20 N/m surface: the landing and the loop's ramp at up to
  // 5 cm/s add 0.1 N of damping force; a fit without the rate would read K̂ ≈ 13 N/m here.
  ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact c{20.0, 0.0, 2.0};
  settle(fa, c, 4.0);
  EXPECT_TRUE(fa.state().stiffness_trusted);
  EXPECT_NEAR(fa.state().stiffness, 20.0, 1.0);
  EXPECT_NEAR(fa.state().damping, 2.0, 0.5);
  EXPECT_NEAR(fa.state().eps_d, 0.1, 1e-3);
}

TEST(ForceAdaptation, TrustsTheStiffnessOnlyWhenTheDepthHasMoved) {
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  ForceAdaptationParams p = enabledParams();
  p.bandwidth = 1e-9;  // the depth is driven by the test, not by the loop
  ForceAdaptation fa(p, 0.02, kDelta, kRho, kT);
  LaggedContact c{60.0, 0.0, 2.0, 0.02};
  const auto run = [&](double seconds, double rate) {
    for (int k = 0; k < static_cast<int>(seconds / kT); ++k) {
      c.moveBy(rate * kT + 2e-6 * gauss(rng));  // micrometres of jitter: no information
      fa.update(c.depth, c.force() + 0.1 * gauss(rng), true);
    }
  };
  // A held depth with σ_F = 0.1 N: the slope is not determined; the told K_e stays in use,
  // and the prediction is still right at the held depth (b̂ follows the mean force).
  run(3.0, 0.0);
  EXPECT_FALSE(fa.state().stiffness_trusted);
  EXPECT_GT(fa.state().stiffness_std_error, 0.1 * std::abs(fa.state().stiffness_fit));
  EXPECT_EQ(fa.state().stiffness, 100.0);
  EXPECT_NEAR(fa.predictedForce(c.depth), 60.0 * c.depth, 0.03);
  // A 2 cm ramp in 1 s informs it: trusted, within 5 %.
  run(1.0, 0.02);
  EXPECT_TRUE(fa.state().stiffness_trusted);
  EXPECT_NEAR(fa.state().stiffness, 60.0, 3.0);
  EXPECT_LT(fa.state().stiffness_std_error, 3.0);
  // Held again for 16 s (8 forgetting times): the window forgets the ramp, the fit's standard
  // error grows as exp(t / 2 t_f) past a tenth of it, and a trusted K̂ is kept instead of the
  // slope of the noise.
  run(16.0, 0.0);
  EXPECT_FALSE(fa.state().stiffness_trusted);
  EXPECT_GT(fa.state().stiffness_std_error, 6.0);
  EXPECT_NEAR(fa.state().stiffness, 60.0, 3.0);
  const double kept = fa.state().stiffness;
  run(4.0, 0.0);
  EXPECT_EQ(fa.state().stiffness, kept);
  EXPECT_NEAR(fa.predictedForce(c.depth), 60.0 * c.depth, 0.03);
}

TEST(ForceAdaptation, KeepsItsSlopeWhenTheLoopHoldsTheForceOverAMovingOffset) {
  // A surface whose offset along the normal changes along the path (a moved surface seen
  // from a curved path): the loop keeps f ≈ F_d while ε⊥ moves by the offset's change, so
  // the window's slope falls towards 0 with a small standard error. Only the share of the
  // force variance it explains says it is empty; K̂ stays with the landing's value.
  ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact c{100.0, 0.0, 2.0};
  settle(fa, c, 3.0);
  ASSERT_NEAR(fa.state().stiffness, 100.0, 5.0);
  double slope_min = 1e9;
  for (int k = 0; k < 4000; ++k) {
    c.offset = 0.005 * std::sin(2.0 * M_PI * k * kT / 5.0);
    c.follow(fa.state().eps_d);
    fa.update(c.depth, c.force(), true);
    slope_min = std::min(slope_min, fa.state().stiffness_fit);
  }
  EXPECT_LT(slope_min, 50.0);  // what an ungated fit would have used
  EXPECT_NEAR(fa.state().stiffness, 100.0, 10.0);
  // A first-order loop of pole ω_f lags a ramp of the offset by K max|ȯ| / ω_f = 0.25 N.
  EXPECT_NEAR(c.force(), 2.0, 0.3);
}

TEST(ForceAdaptation, SaysByNumberWhenFdIsOutOfReach) {
  // 2 N from 5 N/m needs 0.4 m; the belt zone allows 0.255 m.
  ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact soft{5.0, 0.0, 2.0};
  settle(fa, soft, 3.0);
  EXPECT_FALSE(fa.state().unreachable);  // still on its way down
  settle(fa, soft, 5.0);
  EXPECT_TRUE(fa.state().unreachable);
  EXPECT_EQ(fa.state().limit, DepthLimit::BeltZone);
  EXPECT_DOUBLE_EQ(fa.state().depth_limit, fa.maxDepth());
  EXPECT_NEAR(fa.state().needed_depth, 0.4, 0.02);
  // The body's clearance pulls the bound in at once, below the belt zone's.
  fa.setBodyDepthLimit(0.05);
  fa.update(soft.depth, soft.force(), true);
  EXPECT_EQ(fa.state().limit, DepthLimit::BodyClearance);
  EXPECT_DOUBLE_EQ(fa.state().eps_d, 0.05);
  EXPECT_DOUBLE_EQ(fa.state().depth_limit, 0.05);
  // A limit below zero holds the tool at the surface, never above it.
  fa.setBodyDepthLimit(-0.01);
  fa.update(soft.depth, soft.force(), true);
  EXPECT_EQ(fa.state().eps_d, 0.0);
  // Reachable (20 N/m needs 0.1 m): settles, never flagged.
  ForceAdaptation ok(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact c{20.0, 0.0, 2.0};
  for (int k = 0; k < 3200; ++k) {
    c.follow(ok.state().eps_d);
    EXPECT_FALSE(ok.update(c.depth, c.force(), true).unreachable);
  }
  EXPECT_NEAR(c.force(), 2.0, 0.02);
}

TEST(ForceAdaptation, AveragesSensorNoise) {
  ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact c{20.0, 0.0};
  const double f = settle(fa, c, 5.0, 0.1);
  EXPECT_NEAR(f, 2.0, 0.05);
}

TEST(ForceAdaptation, FreezesOnDropoutAndHoldsBackSpikes) {
  ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact c{500.0, 0.0};
  settle(fa, c, 2.0);
  const ForceAdaptationState before = fa.state();
  // A dropped-out sensor (exact zero): nothing moves, for as long as it lasts.
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(fa.update(c.depth, 0.0, false).sample_used);
  EXPECT_EQ(fa.state().eps_d, before.eps_d);
  EXPECT_EQ(fa.state().stiffness, before.stiffness);
  // A one-period spike of +10 N is held back ...
  EXPECT_FALSE(fa.update(c.depth, c.force() + 10.0, true).sample_used);
  EXPECT_EQ(fa.state().eps_d, before.eps_d);
  EXPECT_TRUE(fa.update(c.depth, c.force(), true).sample_used);
  // ... a change that persists beyond outlier_periods is real and taken.
  const int periods = fa.params().outlier_periods;
  for (int k = 0; k < periods; ++k) EXPECT_FALSE(fa.update(c.depth, c.force() + 5.0, true).sample_used);
  EXPECT_TRUE(fa.update(c.depth, c.force() + 5.0, true).sample_used);
  EXPECT_LT(fa.state().eps_d, before.eps_d);
  // Non-finite input freezes it too.
  const double eps = fa.state().eps_d;
  EXPECT_FALSE(fa.update(std::nan(""), 2.0, true).sample_used);
  EXPECT_FALSE(fa.update(c.depth, std::nan(""), true).sample_used);
  EXPECT_EQ(fa.state().eps_d, eps);
}

TEST(ForceAdaptation, StaysInsideTheBeltZoneConditionsAndTheRateBound) {
  ForceAdaptationParams p = enabledParams();
  ForceAdaptation fa(p, 0.02, kDelta, kRho, kT);
  EXPECT_DOUBLE_EQ(fa.maxDepth(), p.depth_margin * kRho - kDelta);
  // A surface that cannot give F_d within the belt zone's depth: ε_d stops at the bound.
  LaggedContact soft{2.0, 0.0};
  double previous = fa.state().eps_d;
  for (int k = 0; k < 4000; ++k) {
    soft.follow(fa.state().eps_d);
    const double eps = fa.update(soft.depth, soft.force(), true).eps_d;
    EXPECT_LE(std::abs(eps - previous), p.max_depth_rate * kT + 1e-15);
    EXPECT_LE(eps + kDelta, p.depth_margin * kRho + 1e-15);
    previous = eps;
  }
  EXPECT_TRUE(fa.state().saturated);
  EXPECT_DOUBLE_EQ(fa.state().eps_d, fa.maxDepth());
  // One far too stiff: ε_d stays ≥ 0.
  ForceAdaptation stiff(p, 0.02, kDelta, kRho, kT);
  for (int k = 0; k < 4000; ++k) stiff.update(0.02, 2000.0 + 0.001 * k, true);
  EXPECT_GE(stiff.state().eps_d, 0.0);
}

TEST(ForceAdaptation, GrowsToTheWorkRegionsReachOnlyWhileTheToolIsInIt) {
  // The paper's ellipsoid: ρ_m = b²/a allows 0.95 ρ_m − δ = 4.92 cm; the work region's reach
  // (its medial axis, 0.167 m below the path) allows 12.9 cm; 2 N from 20 N/m needs 10 cm.
  const double rho_m = 0.25 * 0.25 / 0.75, reach = 0.1673;
  ForceAdaptationParams p = enabledParams();
  ForceAdaptation fa(p, 0.02, kDelta, rho_m, kT);
  fa.setWorkRegionReach(reach);
  EXPECT_DOUBLE_EQ(fa.wholeSurfaceMaxDepth(), p.depth_margin * rho_m - kDelta);
  EXPECT_DOUBLE_EQ(fa.maxDepth(), p.depth_margin * reach - kDelta);
  EXPECT_DOUBLE_EQ(fa.workRegionReach(), reach);
  LaggedContact soft{20.0, 0.0, 2.0};
  settle(fa, soft, 2.0);  // not in the region (the landing): the whole surface's bound
  EXPECT_DOUBLE_EQ(fa.state().eps_d, fa.wholeSurfaceMaxDepth());
  fa.setInWorkRegion(true);
  EXPECT_NEAR(settle(fa, soft, 5.0), 2.0, 0.01);
  EXPECT_NEAR(fa.state().eps_d, 0.1, 5e-4);
  EXPECT_FALSE(fa.state().unreachable);
  // Out of the region again: the depth follows the whole surface's bound at once.
  fa.setInWorkRegion(false);
  fa.update(soft.depth, soft.force(), true);
  EXPECT_DOUBLE_EQ(fa.state().eps_d, fa.wholeSurfaceMaxDepth());
  EXPECT_EQ(fa.state().limit, DepthLimit::BeltZone);
  // A region too thin for the told depth is refused, naming the reach.
  ForceAdaptation thin(p, 0.02, kDelta, rho_m, kT);
  try {
    thin.setWorkRegionReach(0.05);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reach = 0.05"), std::string::npos) << e.what();
  }
}

TEST(ForceAdaptation, DisabledDoesNothingAndBadParametersNameTheField) {
  ForceAdaptation off(ForceAdaptationParams{}, 0.02, kDelta, kRho, kT);
  EXPECT_FALSE(off.update(0.02, 10.0, true).sample_used);
  EXPECT_EQ(off.state().eps_d, 0.02);
  const auto message = [](ForceAdaptationParams p, double eps0 = 0.02) -> std::string {
    try {
      ForceAdaptation fa(p, eps0, kDelta, kRho, kT);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ForceAdaptationParams p = enabledParams();
  p.bandwidth = -1.0;
  EXPECT_NE(message(p).find("bandwidth = -1"), std::string::npos) << message(p);
  p = enabledParams();
  p.depth_margin = 1.0;
  EXPECT_NE(message(p).find("depth_margin = 1"), std::string::npos) << message(p);
  p = enabledParams();
  p.desired_force = std::nan("");
  EXPECT_NE(message(p).find("desired_force"), std::string::npos) << message(p);
  p = enabledParams();
  p.body_clearance_margin = -0.01;
  EXPECT_NE(message(p).find("body_clearance_margin = -0.01"), std::string::npos) << message(p);
  EXPECT_NE(message(enabledParams(), 0.3).find("no room to adapt"), std::string::npos);
}

TEST(ForceAdaptation, UpdateAllocatesNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP();
  ForceAdaptation fa(enabledParams(), 0.02, kDelta, kRho, kT);
  LaggedContact c{500.0, 0.0};
  test::AllocationCounter counter;
  settle(fa, c, 1.0);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace surfctl
