// BeltZone, EllipsoidObstacle and SurfaceRegion: levels and regions on points built on
// the offset surfaces, the paper's boundary conventions, β_B, every gradient against
// central finite differences, the ρ_m validation, bad input, allocation-free queries.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/ellipsoid_obstacle.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/geometry/surface_region.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// The paper's surface and belt numbers (paper.toml): the ellipsoid, ε_d = F_d/K_e, δ
// (below ρ_m/2 of the ellipsoid) and the tip radius.
const ScenarioSpec& kPaper = test::paperSpec();
const Ellipsoid kPaperSurface(kPaper.surface.center, kPaper.surface.semi_axes, rpyMatrix(kPaper.surface.rotation_rpy));
const double kDelta = kPaper.task.delta, kEpsD = kPaper.epsD(), kTip = kPaper.robot.tip_radius;

struct WorstFd {
  double value = 0.0;
  ~WorstFd() { std::printf("[geometry] belt/obstacles: worst relative FD gradient error = %.3g\n", value); }
};
WorstFd g_worst_fd;

Matrix3d someRotation(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Vector3d::UnitX()))
      .toRotationMatrix();
}

template <typename F>
Vector3d centralGradient(F&& f, const Vector3d& p, double h = 1e-6) {
  Vector3d g;
  for (int k = 0; k < 3; ++k) {
    const Vector3d dp = h * Vector3d::Unit(k);
    g[k] = (f(p + dp) - f(p - dp)) / (2 * h);
  }
  return g;
}

// Relative to the gradient's size where it exceeds 1 (β_B's gradient is ~1/δ² large).
void expectGradient(const Vector3d& analytic, const Vector3d& fd, const std::string& what) {
  const double err = (analytic - fd).lpNorm<Eigen::Infinity>() / std::max(1.0, analytic.lpNorm<Eigen::Infinity>());
  g_worst_fd.value = std::max(g_worst_fd.value, err);
  EXPECT_LE(err, 1e-6) << what << ": analytic " << analytic.transpose() << ", FD " << fd.transpose();
}

template <typename F>
void expectInvalid(F&& f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument containing \"" << needles.front() << "\"";
  } catch (const std::invalid_argument& e) {
    for (const std::string& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << "message \"" << e.what() << "\" lacks \"" << n << "\"";
  }
}

Vector2d randomParams(const Surface& s, std::mt19937& rng) {
  const ParamBounds b = s.paramBounds();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return Vector2d(b.s1_min + (b.s1_max - b.s1_min) * unit(rng), b.s2_min + (b.s2_max - b.s2_min) * unit(rng));
}

// ------------------------------------------------------------------ BeltZone

TEST(BeltZone, LevelsOnTheOffsetSurfaces) {
  const BeltZone zone(kPaperSurface, kDelta, kEpsD, kTip);
  std::mt19937 rng(3);
  for (int i = 0; i < 300; ++i) {
    const Vector2d s = randomParams(kPaperSurface, rng);
    const Vector3d n = kPaperSurface.normal(s[0], s[1]);
    const Vector3d g = kPaperSurface.point(s[0], s[1]);
    // The offsets are the loci of the tip's deepest point; the centre is r_tip above.
    EXPECT_LE((zone.gPrime(s[0], s[1]) - (g - kEpsD * n)).norm(), 1e-15);
    EXPECT_NEAR(zone.h(zone.g1(s[0], s[1]) + kTip * n), 0.0, 1e-12);
    EXPECT_NEAR(zone.h(zone.gPrime(s[0], s[1]) + kTip * n), kDelta, 1e-12);
    EXPECT_NEAR(zone.h(zone.g2(s[0], s[1]) + kTip * n), 2 * kDelta, 1e-12);
    for (double level : {0.0, 0.3 * kDelta, kDelta, 1.6 * kDelta, 2 * kDelta, -0.01, 0.1}) {
      const BeltState st = zone.state(zone.tipCenterAt(s[0], s[1], level));
      EXPECT_NEAR(st.h, level, 1e-12);
      // Holding h = δ presses the surface by exactly ε_d.
      EXPECT_NEAR(st.penetration, kDelta + kEpsD - level, 1e-12);
      EXPECT_LE((st.projection.point - g).norm(), 1e-10) << "the belt has a unique foot on g";
    }
  }
  const BeltState held = zone.state(zone.tipCenterAt(0.4, -0.2, kDelta));
  EXPECT_NEAR(held.penetration, kEpsD, 1e-12);
  EXPECT_NEAR(held.gap, -kEpsD, 1e-12);
}

TEST(BeltZone, RegionsFollowThePapersSets) {
  const BeltZone zone(kPaperSurface, kDelta, kEpsD, kTip);
  // Boundary conventions: I = [0, δ] (g1 and g' included), E = (δ, 2δ] (g2 included).
  EXPECT_EQ(zone.regionOf(-1e-300), BeltRegion::Inside);
  EXPECT_EQ(zone.regionOf(0.0), BeltRegion::InternalBelt);
  EXPECT_EQ(zone.regionOf(0.5 * kDelta), BeltRegion::InternalBelt);
  EXPECT_EQ(zone.regionOf(kDelta), BeltRegion::InternalBelt);
  EXPECT_EQ(zone.regionOf(std::nextafter(kDelta, 1.0)), BeltRegion::ExternalBelt);
  EXPECT_EQ(zone.regionOf(2 * kDelta), BeltRegion::ExternalBelt);
  EXPECT_EQ(zone.regionOf(std::nextafter(2 * kDelta, 1.0)), BeltRegion::Outside);
  EXPECT_EQ(zone.regionOf(std::numeric_limits<double>::quiet_NaN()), BeltRegion::Outside);

  // Constructed points between and beyond the offsets, all over the surface (poles too).
  std::mt19937 rng(4);
  const std::vector<std::pair<double, BeltRegion>> levels = {
      {-0.2 * kDelta, BeltRegion::Inside},       {0.1 * kDelta, BeltRegion::InternalBelt},
      {0.9 * kDelta, BeltRegion::InternalBelt},  {1.1 * kDelta, BeltRegion::ExternalBelt},
      {1.9 * kDelta, BeltRegion::ExternalBelt},  {2.1 * kDelta, BeltRegion::Outside},
      {1.0, BeltRegion::Outside}};
  for (int i = 0; i < 200; ++i) {
    Vector2d s = randomParams(kPaperSurface, rng);
    if (i % 20 == 0) s[1] = (i % 40 == 0) ? kPi / 2 : -kPi / 2;
    for (const auto& [level, expected] : levels) {
      const Vector3d p = zone.tipCenterAt(s[0], s[1], level);
      EXPECT_EQ(zone.region(p), expected) << "level " << level << " at " << s.transpose();
      EXPECT_EQ(zone.state(p).region, expected);
    }
  }
  // Deep inside and far outside.
  EXPECT_EQ(zone.region(Vector3d::Zero()), BeltRegion::Inside);
  EXPECT_EQ(zone.region(Vector3d(3.0, -2.0, 1.0)), BeltRegion::Outside);
}

TEST(BeltZone, StateFieldsAndGradients) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Eigen::Isometry3d pose = Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized());
  const Sphere sphere(Vector3d(0.1, 0.0, -0.1), 0.3);
  const Plane plane(pose, 0.5, 0.4);
  const Cylinder cylinder(pose, 0.2, 0.4);
  const std::vector<const Surface*> surfaces = {&kPaperSurface, &sphere, &plane, &cylinder};
  for (const Surface* surface : surfaces) {
    const BeltZone zone(*surface, kDelta, kEpsD, kTip);
    for (int i = 0; i < 300; ++i) {
      // Points in and around the belt, plus farther away.
      const Vector2d s = randomParams(*surface, rng);
      const double level = (i % 3 == 0) ? 10 * kDelta * uni(rng) : kDelta * (1.0 + 1.5 * uni(rng));
      Vector2d s_in = s;
      const ParamBounds b = surface->paramBounds();
      if (!b.s1_periodic) s_in[0] *= 0.9;  // patch: stay off the border, where σ kinks
      s_in[1] = b.s2_periodic ? s[1] : std::clamp(s[1], b.s2_min + 0.05 * (b.s2_max - b.s2_min), b.s2_max - 0.05 * (b.s2_max - b.s2_min));
      const Vector3d p = zone.tipCenterAt(s_in[0], s_in[1], level);
      const BeltState st = zone.state(p);
      const Projection pr = surface->project(p);
      EXPECT_EQ(st.projection.point, pr.point);
      EXPECT_EQ(st.gap, pr.signed_distance - kTip);
      EXPECT_EQ(st.penetration, -st.gap);
      EXPECT_EQ(st.h, zone.h(p));
      EXPECT_EQ(st.grad_h, zone.hGradient(p));
      const BeltLevel lv = zone.level(p);  // the control step's cheaper query: the same bits
      EXPECT_EQ(lv.h, st.h);
      EXPECT_EQ(lv.gap, st.gap);
      EXPECT_EQ(lv.grad_h, st.grad_h);
      EXPECT_EQ(st.grad_h, pr.gradient);
      // A bounded surface's belt ends δ + ε_d inside its border (test_belt_border.cpp).
      const BeltRegion by_level = zone.regionOf(st.h);
      EXPECT_EQ(st.region, st.border_clearance < 0.0 && by_level != BeltRegion::Inside ? BeltRegion::Outside : by_level);
      if (std::abs(pr.signed_distance) > 1e-4) {
        expectGradient(st.grad_h, centralGradient([&](const Vector3d& x) { return zone.h(x); }, p),
                       surface->typeName() + " grad h");
      }
      // β_B and its derivative; through the chain rule ∇β_B = β_B'(h) ∇h.
      const double hb = st.h;
      EXPECT_NEAR(zone.betaBDerivative(hb), (zone.betaB(hb + 1e-7) - zone.betaB(hb - 1e-7)) / 2e-7, 1e-6);
      if (std::abs(pr.signed_distance) > 1e-4) {
        const Vector3d grad_beta = zone.betaBDerivative(hb) * st.grad_h;
        expectGradient(grad_beta, centralGradient([&](const Vector3d& x) { return zone.betaB(zone.h(x)); }, p),
                       surface->typeName() + " grad beta_B");
      }
    }
  }
  const BeltZone zone(kPaperSurface, kDelta, kEpsD, kTip);
  EXPECT_EQ(zone.betaB(0.0), 0.0);
  EXPECT_EQ(zone.betaB(kDelta), 1.0);
  EXPECT_NEAR(zone.betaB(2 * kDelta), 0.0, 1e-15);
  EXPECT_LT(zone.betaB(-0.01), 0.0);
  EXPECT_LT(zone.betaB(2 * kDelta + 0.01), 0.0);
  EXPECT_EQ(zone.betaBDerivative(kDelta), 0.0);
}

TEST(BeltZone, ValidatesAgainstTheSmallestRadiusOfCurvature) {
  const double rho_m = kPaperSurface.minRadiusOfCurvature();
  ASSERT_NEAR(rho_m, 0.25 * 0.25 / 0.75, 1e-15);
  // 2δ ≥ ρ_m: the message names δ, its value and ρ_m.
  expectInvalid([&] { BeltZone(kPaperSurface, 0.045, kEpsD, kTip); }, {"BeltZone", "delta = 0.045", "2*delta", "rho_m = 0.08333333333", "Ellipsoid"});
  expectInvalid([&] { BeltZone(kPaperSurface, rho_m / 2, 0.0, kTip); }, {"delta", "rho_m"});
  // 2δ < ρ_m but ε_d + δ ≥ ρ_m: the inner offset would fold.
  expectInvalid([&] { BeltZone(kPaperSurface, 0.04, 0.05, kTip); }, {"eps_d + delta", "0.09", "rho_m = 0.08333333333"});
  EXPECT_NO_THROW(BeltZone(kPaperSurface, 0.04, 0.04, kTip));
  // A plane has ρ_m = inf: any δ its slab is deep enough for (δ + ε_d − r_tip < T/2).
  EXPECT_NO_THROW(BeltZone(Plane(Eigen::Isometry3d::Identity(), 1.0, 1.0, 40.0), 10.0, 5.0, kTip));
  // A cylinder's ρ_m is its radius.
  expectInvalid([&] { BeltZone(Cylinder(Eigen::Isometry3d::Identity(), 0.1, 1.0), 0.05, 0.0, 0.0); }, {"delta = 0.05", "rho_m = 0.1", "Cylinder"});
}

TEST(BeltZone, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectInvalid([&] { BeltZone(kPaperSurface, 0.0, kEpsD, kTip); }, {"BeltZone", "delta = 0", "> 0"});
  expectInvalid([&] { BeltZone(kPaperSurface, -0.01, kEpsD, kTip); }, {"delta = -0.01"});
  expectInvalid([&] { BeltZone(kPaperSurface, nan, kEpsD, kTip); }, {"delta = nan"});
  expectInvalid([&] { BeltZone(kPaperSurface, kDelta, -0.02, kTip); }, {"eps_d = -0.02", ">= 0"});
  expectInvalid([&] { BeltZone(kPaperSurface, kDelta, kEpsD, -0.001); }, {"tip_radius = -0.001", ">= 0"});
  expectInvalid([&] { BeltZone(kPaperSurface, kDelta, kEpsD, nan); }, {"tip_radius = nan"});
  const BeltZone zone(kPaperSurface, kDelta, kEpsD, kTip);
  expectInvalid([&] { zone.h(Vector3d(nan, 0, 0)); }, {"p = "});
  expectInvalid([&] { zone.state(Vector3d(0, std::numeric_limits<double>::infinity(), 0)); }, {"p = "});
  expectInvalid([&] { zone.hGradient(Vector3d(0, 0, nan)); }, {"p = "});
  expectInvalid([&] { zone.region(Vector3d(nan, nan, nan)); }, {"p = "});
  expectInvalid([&] { zone.gPrime(0.0, 2.0); }, {"s2 = 2"});
  expectInvalid([&] { zone.tipCenterAt(0.0, 0.0, nan); }, {"BeltZone", "h = nan"});
}

TEST(BeltZone, OwnsACloneAndCopiesIndependently) {
  std::unique_ptr<BeltZone> zone;
  {
    const Sphere temporary(Vector3d(1.0, 2.0, 3.0), 0.5);
    zone = std::make_unique<BeltZone>(temporary, 0.1, 0.02, 0.0);
  }  // the surface it was built from is gone
  EXPECT_NEAR(zone->h(Vector3d(1.0, 2.0, 4.0)), 0.5 + 0.1 + 0.02, 1e-15);
  EXPECT_EQ(zone->surface().typeName(), "Sphere");
  BeltZone copy = *zone;
  zone.reset();
  EXPECT_NEAR(copy.h(Vector3d(1.0, 2.0, 4.0)), 0.62, 1e-15);
  BeltZone assigned(kPaperSurface, kDelta, kEpsD, kTip);
  assigned = copy;
  EXPECT_EQ(assigned.surface().typeName(), "Sphere");
  EXPECT_EQ(assigned.delta(), 0.1);
  EXPECT_EQ(assigned.epsD(), 0.02);
  EXPECT_EQ(assigned.tipRadius(), 0.0);
}

// ------------------------------------------------------------------ EllipsoidObstacle

TEST(EllipsoidObstacle, ClearanceIsTheMetricDistanceMinusTheRadius) {
  // The paper's first obstacle, and a rotated copy.
  const Vector3d c(-0.3, -0.4, 0.1), axes(0.05, 0.10, 0.20);
  const EllipsoidObstacle upright(c, axes);
  const Matrix3d R = someRotation(0.5, -0.3, 1.2);
  const EllipsoidObstacle rotated(c, axes, R);
  // On the axes outside: the distance to the vertex, whatever the axis length.
  EXPECT_NEAR(upright.clearance(c + Vector3d(0.30, 0, 0), 0.02).value, 0.30 - 0.05 - 0.02, 1e-15);
  EXPECT_NEAR(upright.clearance(c + Vector3d(0, -0.30, 0), 0.02).value, 0.30 - 0.10 - 0.02, 1e-15);
  EXPECT_NEAR(upright.clearance(c + Vector3d(0, 0, 0.30), 0.02).value, 0.30 - 0.20 - 0.02, 1e-15);
  EXPECT_LE((upright.clearance(c + Vector3d(0, 0, 0.30), 0.02).gradient - Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_NEAR(rotated.clearance(c + R * Vector3d(0, 0.4, 0), 0.0).value, 0.3, 1e-15);
  // Inside: negative, the depth below the surface minus r.
  EXPECT_NEAR(upright.clearance(c, 0.01).value, -0.05 - 0.01, 1e-15);

  std::mt19937 rng(8);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (const EllipsoidObstacle* ob : {&upright, &rotated}) {
    for (int i = 0; i < 500; ++i) {
      const double r = 0.05 * (1 + uni(rng));
      const Vector3d p = c + Vector3d(0.6 * uni(rng), 0.6 * uni(rng), 0.8 * uni(rng));
      const Clearance cl = ob->clearance(p, r);
      const Projection pr = ob->shape().project(p);
      EXPECT_EQ(cl.value, pr.signed_distance - r);
      EXPECT_NEAR(cl.gradient.norm(), 1.0, 1e-14);
      if (pr.signed_distance > 1e-4 || (pr.signed_distance < -1e-4 && pr.signed_distance > -0.5 * ob->shape().minRadiusOfCurvature())) {
        expectGradient(cl.gradient, centralGradient([&](const Vector3d& x) { return ob->clearance(x, r).value; }, p),
                       "obstacle clearance");
      }
      if (pr.signed_distance > 0) {
        // A metric distance: stepping t along the gradient adds exactly t (outside a
        // convex body the ray from the foot along N keeps that foot).
        const double t = 0.05 * (1 + uni(rng));
        EXPECT_NEAR(ob->clearance(p + t * cl.gradient, r).value, cl.value + t, 1e-12);
      }
    }
  }
}

TEST(EllipsoidObstacle, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectInvalid([] { EllipsoidObstacle(Vector3d::Zero(), Vector3d(0.05, -0.1, 0.2)); }, {"EllipsoidObstacle", "semi_axes[1] = -0.1", "> 0"});
  expectInvalid([&] { EllipsoidObstacle(Vector3d(nan, 0, 0), Vector3d(0.05, 0.1, 0.2)); }, {"EllipsoidObstacle", "center[0]"});
  Matrix3d M = Matrix3d::Identity();
  M(1, 1) = 2.0;
  expectInvalid([&] { EllipsoidObstacle(Vector3d::Zero(), Vector3d(0.05, 0.1, 0.2), M); }, {"EllipsoidObstacle", "rotation", "orthonormal"});
  const EllipsoidObstacle ob(Vector3d::Zero(), Vector3d(0.05, 0.1, 0.2));
  expectInvalid([&] { ob.clearance(Vector3d(nan, 0, 0), 0.1); }, {"EllipsoidObstacle", "p[0] = nan"});
  expectInvalid([&] { ob.clearance(Vector3d(1, 0, 0), -0.1); }, {"EllipsoidObstacle", "r = -0.1", ">= 0"});
  expectInvalid([&] { ob.clearance(Vector3d(1, 0, 0), nan); }, {"r = nan"});
}

// ------------------------------------------------------------------ SurfaceRegion

TEST(SurfaceRegion, ClearanceGradientAndIntersection) {
  // The paper's first region centre lies inside the ellipsoid.
  const Vector3d c = kPaper.regions[0].center;
  const double depth = -kPaperSurface.signedDistance(c);
  ASSERT_GT(depth, 0.0);
  const SurfaceRegion region(c, depth + 0.04);
  EXPECT_TRUE(region.intersectsSurface(kPaperSurface));
  EXPECT_FALSE(SurfaceRegion(c, 0.9 * depth).intersectsSurface(kPaperSurface));
  EXPECT_FALSE(SurfaceRegion(Vector3d(2, 0, 0), 0.5).intersectsSurface(kPaperSurface));

  EXPECT_NEAR(region.clearance(c + Vector3d(0, -0.5, 0), 0.01).value, 0.5 - region.radius() - 0.01, 1e-15);
  EXPECT_LE((region.clearance(c + Vector3d(0, -0.5, 0), 0.01).gradient + Vector3d::UnitY()).norm(), 1e-15);
  // At the centre the gradient is undefined; the documented choice is +x.
  const Clearance at_centre = region.clearance(c, 0.0);
  EXPECT_EQ(at_centre.value, -region.radius());
  EXPECT_EQ(at_centre.gradient, Vector3d::UnitX());

  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Vector3d p = c + 0.3 * Vector3d(uni(rng), uni(rng), uni(rng));
    if ((p - c).norm() < 1e-3) continue;
    const Clearance cl = region.clearance(p, 0.005);
    EXPECT_NEAR(cl.value, (p - c).norm() - region.radius() - 0.005, 1e-15);
    expectGradient(cl.gradient, centralGradient([&](const Vector3d& x) { return region.clearance(x, 0.005).value; }, p),
                   "region clearance");
  }
}

TEST(SurfaceRegion, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectInvalid([] { SurfaceRegion(Vector3d::Zero(), 0.0); }, {"SurfaceRegion", "radius = 0", "> 0"});
  expectInvalid([&] { SurfaceRegion(Vector3d::Zero(), nan); }, {"radius = nan"});
  expectInvalid([&] { SurfaceRegion(Vector3d(0, 0, nan), 0.1); }, {"SurfaceRegion", "center[2]"});
  const SurfaceRegion region(Vector3d::Zero(), 0.1);
  expectInvalid([&] { region.clearance(Vector3d(0, nan, 0), 0.0); }, {"SurfaceRegion", "p[1] = nan"});
  expectInvalid([&] { region.clearance(Vector3d(1, 0, 0), -1.0); }, {"r = -1"});
}

// ------------------------------------------------------------------ real-time contract

TEST(Geometry, BeltAndClearanceQueriesAllocateNothing) {
  const BeltZone zone(kPaperSurface, kDelta, kEpsD, kTip);
  // The paper's first obstacle (rotated) and region (smaller), its start and target points.
  const EllipsoidObstacle ob(kPaper.obstacles[0].center, kPaper.obstacles[0].semi_axes, someRotation(0.1, 0.2, 0.3));
  const SurfaceRegion region(kPaper.regions[0].center, 0.06);
  const std::vector<Vector3d> pts = {*kPaper.task.start_tool_position, kPaper.task.target, Vector3d::Zero(),
                                     kPaper.obstacles[0].center, kPaper.regions[0].center};
  double sink = 0.0;
  test::AllocationCounter counter;
  for (const Vector3d& p : pts) {
    const BeltState st = zone.state(p);
    sink += st.h + zone.h(p) + zone.hGradient(p).sum() + static_cast<int>(zone.region(p));
    sink += zone.betaB(st.h) + zone.betaBDerivative(st.h);
    sink += zone.gPrime(0.1, 0.2).sum() + zone.g1(0.1, 0.2).sum() + zone.g2(0.1, 0.2).sum() + zone.tipCenterAt(0.1, 0.2, kDelta).sum();
    const Clearance a = ob.clearance(p, 0.05);
    const Clearance b = region.clearance(p, 0.0);
    sink += a.value + a.gradient.sum() + b.value + b.gradient.sum() + (region.intersectsSurface(kPaperSurface) ? 1 : 0);
  }
  const std::size_t n = counter.count();
  if (test::AllocationCounter::available()) {
    EXPECT_EQ(n, 0u);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace surfctl

namespace surfctl {
namespace {

// The cheap bound used to cull far pairs must never exceed the true signed distance.
TEST(SignedDistanceLowerBound, NeverExceedsTheSignedDistance) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const Ellipsoid shapes[] = {Ellipsoid(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.75, 0.25, 0.35)),
                              Ellipsoid(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(1.0, 0.01, 0.5),
                                        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix())};
  const Sphere sphere(Eigen::Vector3d(0.2, 0.0, -0.1), 0.4);
  int tight = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    for (const Ellipsoid& e : shapes) {
      const double bound = e.signedDistanceLowerBound(p), sigma = e.signedDistance(p);
      EXPECT_LE(bound, sigma + 1e-12);
      if (bound > 0.5 * sigma && sigma > 0.0) ++tight;
    }
    EXPECT_NEAR(sphere.signedDistanceLowerBound(p), sphere.signedDistance(p), 1e-12);
  }
  EXPECT_GT(tight, 10000);  // useful, not just valid
}

}  // namespace
}  // namespace surfctl
