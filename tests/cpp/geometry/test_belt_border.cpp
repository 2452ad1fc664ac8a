// The belt zone of a bounded surface (docs/geometry.md, "Open surfaces"): it ends δ + ε_d inside the
// border, h is affine (the patch's own height) wherever it exists, the border clearances
// against their definition and FD, the regions, the slab-depth validation and the
// set-up messages, with the paper's δ, ε_d and tip radius.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

using Eigen::Vector3d;

const double kDelta = test::paperSpec().task.delta, kEpsD = test::paperSpec().epsD(),
             kTip = test::paperSpec().robot.tip_radius;

Eigen::Isometry3d wallPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitY()) * Eigen::AngleAxisd(0.3, Vector3d::UnitZ()))
                   .toRotationMatrix();
  T.translation() = Vector3d(0.8, 0.1, 0.5);
  return T;
}

TEST(BeltBorder, PlaneBeltEndsAtTheLateralMarginAndIsAffineInside) {
  const Eigen::Isometry3d T = wallPose();
  const double u = 0.3, v = 0.2;
  const Plane plane(T, u, v);
  const BeltZone belt(plane, kDelta, kEpsD, kTip);
  const double m = kDelta + kEpsD;
  EXPECT_DOUBLE_EQ(belt.lateralMargin(), m);
  EXPECT_DOUBLE_EQ(belt.borderMargin(), m + kDelta);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  int in_belt = 0, cut = 0;
  for (int i = 0; i < 4000; ++i) {
    // Tip centres from g1 to g2 over the patch and a little beyond it.
    const double x = (u + 0.05) * (2 * t(rng) - 1), y = (v + 0.05) * (2 * t(rng) - 1);
    const double level = 2.0 * kDelta * t(rng);
    const double z = level - kDelta - kEpsD + kTip;  // height of the tip centre for that level
    const Vector3d p = T * Vector3d(x, y, z);
    const BeltState s = belt.state(p);
    const double c_want = std::min({u - x, u + x, v - y, v + y}) - m;
    ASSERT_NEAR(s.border_clearance, c_want, 1e-12);
    if (c_want >= 0.0) {
      // The belt exists: h is the patch height, ∇h the normal, whatever the depth.
      ASSERT_NEAR(s.h, level, 1e-12);
      ASSERT_LE((s.grad_h - T.linear().col(2)).norm(), 1e-15);
      ASSERT_TRUE(s.region == BeltRegion::InternalBelt || s.region == BeltRegion::ExternalBelt);
      ++in_belt;
    } else if (s.h >= 0.0) {
      ASSERT_EQ(s.region, BeltRegion::Outside) << "beyond the lateral margin there is no belt";
      ++cut;
    }
    ASSERT_EQ(belt.region(p), s.region);
  }
  EXPECT_GT(in_belt, 1000);
  EXPECT_GT(cut, 300);
  // The border clearances: insets minus m, constant gradients.
  const BorderInsets c = belt.borderClearances(T * Vector3d(0.1, -0.05, 0.02));
  ASSERT_EQ(c.count, 4);
  EXPECT_NEAR(c.value[0], u - 0.1 - m, 1e-12);
  EXPECT_NEAR(c.value[3], v - 0.05 - m, 1e-12);
  EXPECT_LE((c.gradient[0] + T.linear().col(0)).norm(), 1e-15);
}

TEST(BeltBorder, CylinderBeltEndsBeforeTheRims) {
  const Eigen::Isometry3d T = wallPose();
  const double r = 0.2, L = 0.25;
  const Cylinder cyl(T, r, L);
  const BeltZone belt(cyl, kDelta, kEpsD, kTip);
  const double m = belt.lateralMargin();
  for (double z : {0.0, L - m - 0.01, L - m + 0.01, L + 0.02}) {
    for (double level : {0.2 * kDelta, kDelta, 1.9 * kDelta}) {
      const double rho = r + level - kDelta - kEpsD + kTip;
      const BeltState s = belt.state(T * Vector3d(rho * std::cos(0.7), rho * std::sin(0.7), z));
      EXPECT_NEAR(s.border_clearance, L - std::abs(z) - m, 1e-12);
      if (s.border_clearance >= 0.0) {
        EXPECT_NEAR(s.h, level, 1e-12);
        EXPECT_NE(s.region, BeltRegion::Outside);
      } else {
        EXPECT_EQ(s.region, BeltRegion::Outside) << "z = " << z << " level " << level;
      }
    }
  }
}

TEST(BeltBorder, ClosedSurfacesKeepTheirWholeBelt) {
  const Sphere sphere(Vector3d(0.5, 0.0, 0.4), 0.3);
  const BeltZone belt(sphere, kDelta, kEpsD, kTip);
  const BeltState s = belt.state(Vector3d(0.5, 0.0, 0.4 + 0.3 - 0.01));
  EXPECT_TRUE(std::isinf(s.border_clearance));
  EXPECT_EQ(belt.borderClearances(Vector3d::Zero()).count, 0);
  EXPECT_EQ(belt.borderProblem(Vector3d(0.5, 0.0, 0.7)), "");
  EXPECT_EQ(belt.startBorderProblem(Vector3d(0.5, 0.0, 1.0)), "");
}

TEST(BeltBorder, TheSlabMustBeDeeperThanTheBelt) {
  // δ + ε_d − r_tip = 0.045 m of the paper: a 5 cm slab (half 0.025 m) is too thin.
  const Plane thin(wallPose(), 0.3, 0.2, 0.05);
  try {
    BeltZone(thin, kDelta, kEpsD, kTip);
    ADD_FAILURE() << "a belt deeper than half the slab was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("delta + eps_d - tip_radius = 0.045"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.025"), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(BeltZone(Plane(wallPose(), 0.3, 0.2, 0.1), kDelta, kEpsD, kTip));
}

TEST(BeltBorder, SetUpMessagesNameTheMarginAndCanPass) {
  const Eigen::Isometry3d T = wallPose();
  const Plane plane(T, 0.3, 0.2);
  const BeltZone belt(plane, kDelta, kEpsD, kTip);
  const double M = belt.borderMargin();
  EXPECT_EQ(belt.borderProblem(T * Vector3d(0.3 - M - 1e-9, 0.0, 0.0)), "");
  const std::string near = belt.borderProblem(T * Vector3d(0.3 - M + 0.01, 0.0, 0.0));
  EXPECT_NE(near.find("m inside the Plane's border"), std::string::npos) << near;
  EXPECT_NE(near.find("2*delta + eps_d = 0.08"), std::string::npos) << near;
  const std::string beyond = belt.borderProblem(T * Vector3d(0.35, 0.0, 0.0));
  EXPECT_NE(beyond.find("-0.05"), std::string::npos) << beyond;
  // A start over the middle of the patch passes; one near an edge (even far in front) fails.
  EXPECT_EQ(belt.startBorderProblem(T * Vector3d(0.0, 0.0, 0.3)), "");
  EXPECT_EQ(belt.startBorderProblem(T * Vector3d(0.4, 0.0, 0.3)), "");  // 0.32 m from the border
  const std::string start = belt.startBorderProblem(T * Vector3d(0.31, 0.0, 0.02));
  EXPECT_NE(start.find("the tip centre is"), std::string::npos) << start;
  EXPECT_NE(start.find("from the Plane's border"), std::string::npos) << start;
}

}  // namespace
}  // namespace surfctl
