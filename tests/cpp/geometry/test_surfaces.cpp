// Sphere, Plane and Cylinder against the oracles of surface_oracle.hpp (closest point against
// brute force, frames and gradients against finite differences), and every surface type's
// documented rejections of bad input and allocation-free queries.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "surface_oracle.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/geometry/translated_surface.hpp"

namespace surfctl {
namespace {

using namespace surfctl::test;

// ------------------------------------------------------------------ Sphere

TEST(Sphere, ClosestPointFramesAndGradient) {
  std::mt19937 rng(5);
  const Vector3d c(0.1, -0.3, 0.2);
  const double r = 0.4;
  const Sphere s(c, r);
  const BruteForce brute({ellipsoidChartZ(r, r, r), ellipsoidChartX(r, r, r)});
  const auto on_surface = [&](std::mt19937& g) {
    std::normal_distribution<double> gauss(0.0, 1.0);
    return Vector3d(Vector3d(gauss(g), gauss(g), gauss(g)).normalized() * r);
  };
  const auto pts = samplePoints(Vector3d::Constant(r), rng, on_surface);
  checkClosestPoints(
      s, brute, [&](const Vector3d& q) { return Vector3d(c + q); }, [&](const Vector3d& p) { return Vector3d(p - c); },
      pts,
      [&](const Vector3d& q) {
        const double f = q.norm() - r;
        return std::abs(f) < 1e-12 ? 0 : (f > 0 ? 1 : -1);
      },
      "sphere");
  checkFrames(s, rng, 0.5 * r, "sphere");
  EXPECT_EQ(s.minRadiusOfCurvature(), r);
  // The centre: documented pick c + r·x̂.
  const Projection pc = s.project(c);
  EXPECT_EQ(pc.signed_distance, -r);
  EXPECT_EQ(pc.point, c + r * Vector3d::UnitX());
  EXPECT_EQ(pc.normal, Vector3d::UnitX());
  EXPECT_EQ(pc.params, Vector2d::Zero());
  EXPECT_TRUE(s.isPole(0.3, kPi / 2));
  EXPECT_LE((s.normal(0.3, -kPi / 2) + Vector3d::UnitZ()).norm(), 1e-15);
  std::vector<Vector3d> world;
  for (const Vector3d& q : pts) world.push_back(c + q);
  checkGradients(s, world, [&](const Vector3d& p, const Projection&) { return (p - c).norm() > 1e-3; }, "sphere");
}

// ------------------------------------------------------------------ Plane

TEST(Plane, Frames) {
  // σ, the closest point and ∇σ of the slab the patch closes into: test_open_surfaces.cpp.
  // Offsets along N (at most 5 cm) stay within half the slab and nearer the top than a side.
  std::mt19937 rng(11);
  const Plane pl(somePose(), 0.4, 0.25);
  checkFrames(pl, rng, 0.05, "plane patch", 0.06);
  EXPECT_TRUE(std::isinf(pl.minRadiusOfCurvature()));
}

// ------------------------------------------------------------------ Cylinder

TEST(Cylinder, FramesAndTheAxis) {
  // The solid cylinder against the brute force: test_open_surfaces.cpp.
  std::mt19937 rng(13);
  const double r = 0.3, L = 0.5;
  const Cylinder cy(somePose(), r, L);
  checkFrames(cy, rng, 0.07, "cylinder", 0.08);
  EXPECT_EQ(cy.minRadiusOfCurvature(), r);
  // On the axis (exactly: a translated, unrotated pose keeps the zeros): azimuth 0 is
  // the documented pick.
  const Eigen::Isometry3d shifted(Eigen::Translation3d(0.1, 0.2, 0.3));
  const Cylinder upright(shifted, r, L);
  const Projection pa = upright.project(shifted * Vector3d(0, 0, 0.2));
  EXPECT_EQ(pa.params[0], 0.0);
  EXPECT_NEAR(pa.params[1], 0.2, 1e-15);
  EXPECT_NEAR(pa.signed_distance, -r, 1e-15);
  EXPECT_LE((pa.normal - Vector3d::UnitX()).norm(), 1e-15);
}

// ------------------------------------------------------------------ bad input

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

TEST(Surfaces, RejectBadConstruction) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectInvalid([] { Ellipsoid(Vector3d::Zero(), Vector3d(0.5, -0.2, 0.3)); }, {"Ellipsoid", "semi_axes[1]", "-0.2", "> 0"});
  expectInvalid([] { Ellipsoid(Vector3d::Zero(), Vector3d(0.0, 0.2, 0.3)); }, {"semi_axes[0]", "= 0"});
  expectInvalid([&] { Ellipsoid(Vector3d::Zero(), Vector3d(0.5, 0.2, nan)); }, {"semi_axes[2]", "nan"});
  expectInvalid([&] { Ellipsoid(Vector3d(0, nan, 0), Vector3d(0.5, 0.2, 0.3)); }, {"center[1]", "finite"});
  Matrix3d skew = Matrix3d::Identity();
  skew(0, 1) = 0.3;
  expectInvalid([&] { Ellipsoid(Vector3d::Zero(), Vector3d(0.5, 0.2, 0.3), skew); }, {"rotation", "orthonormal"});
  expectInvalid([&] { Ellipsoid(Vector3d::Zero(), Vector3d(0.5, 0.2, 0.3), Matrix3d(-Matrix3d::Identity())); },
                {"rotation", "det"});
  Matrix3d nearly = someRotation(0.1, 0.2, 0.3);
  nearly(2, 2) += 1e-12;  // within the 1e-9 tolerance
  EXPECT_NO_THROW(Ellipsoid(Vector3d::Zero(), Vector3d(0.5, 0.2, 0.3), nearly));
  expectInvalid([] { Sphere(Vector3d::Zero(), -1.0); }, {"Sphere", "radius = -1"});
  expectInvalid([&] { Sphere(Vector3d::Zero(), nan); }, {"Sphere", "radius"});
  expectInvalid([] { Plane(Eigen::Isometry3d::Identity(), 0.0, 0.3); }, {"Plane", "half_extent_u = 0"});
  expectInvalid([] { Plane(Eigen::Isometry3d::Identity(), 0.2, -0.3); }, {"Plane", "half_extent_v = -0.3"});
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.linear() = skew;
  expectInvalid([&] { Plane(bad, 0.2, 0.3); }, {"Plane", "pose.rotation", "orthonormal"});
  Eigen::Isometry3d bad_t = Eigen::Isometry3d::Identity();
  bad_t.translation().x() = nan;
  expectInvalid([&] { Cylinder(bad_t, 0.2, 0.3); }, {"Cylinder", "pose.translation[0]"});
  expectInvalid([] { Cylinder(Eigen::Isometry3d::Identity(), -0.2, 0.3); }, {"Cylinder", "radius = -0.2"});
  expectInvalid([] { Cylinder(Eigen::Isometry3d::Identity(), 0.2, 0.0); }, {"Cylinder", "half_length = 0"});
  Eigen::Isometry3d bad_row = Eigen::Isometry3d::Identity();
  bad_row.matrix()(3, 0) = 0.5;
  expectInvalid([&] { Cylinder(bad_row, 0.2, 0.3); }, {"Cylinder", "pose", "last row"});
}

TEST(Surfaces, RejectBadQueries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Ellipsoid e(Vector3d::Zero(), Vector3d(0.75, 0.25, 0.35));
  const Sphere s(Vector3d::Zero(), 0.3);
  const Plane pl(Eigen::Isometry3d::Identity(), 0.4, 0.2);
  const Cylinder cy(Eigen::Isometry3d::Identity(), 0.3, 0.5);
  const std::vector<const Surface*> all = {&e, &s, &pl, &cy};
  for (const Surface* surf : all) {
    expectInvalid([&] { surf->project(Vector3d(0.1, nan, 0.0)); }, {surf->typeName(), "p = ", "finite"});
    expectInvalid([&] { surf->signedDistance(Vector3d(inf, 0.0, 0.0)); }, {"p = "});
    expectInvalid([&] { surf->signedDistanceGradient(Vector3d(0.0, 0.0, -inf)); }, {"p = "});
    expectInvalid([&] { surf->point(nan, 0.0); }, {surf->typeName(), "s1 = nan"});
    expectInvalid([&] { surf->normal(0.0, nan); }, {"s2 = nan"});
    expectInvalid([&] { surf->tangents(inf, 0.0); }, {"s1 = inf"});
  }
  // Out-of-bounds non-periodic parameters are rejected; periodic ones wrap.
  expectInvalid([&] { e.point(0.0, 1.6); }, {"Ellipsoid", "s2 = 1.6", "[-1.5707963267948966, 1.5707963267948966]"});
  expectInvalid([&] { pl.point(0.41, 0.0); }, {"Plane", "s1 = 0.41", "[-0.4, 0.4]"});
  expectInvalid([&] { cy.normal(0.0, -0.6); }, {"Cylinder", "s2 = -0.6"});
  EXPECT_LE((e.point(0.3 + 2 * kPi, 0.2) - e.point(0.3, 0.2)).norm(), 1e-14);
  EXPECT_LE((cy.point(-7.0, 0.2) - cy.point(-7.0 + 2 * kPi, 0.2)).norm(), 1e-14);
}

TEST(Surfaces, CloneAndTypeName) {
  const Ellipsoid e(Vector3d(0.1, 0, 0), Vector3d(0.75, 0.25, 0.35), someRotation(0.1, 0.2, 0.3));
  const Sphere s(Vector3d::Zero(), 0.3);
  const Plane pl(somePose(), 0.4, 0.2);
  const Cylinder cy(somePose(), 0.3, 0.5);
  const std::vector<std::pair<const Surface*, std::string>> all = {{&e, "Ellipsoid"}, {&s, "Sphere"}, {&pl, "Plane"}, {&cy, "Cylinder"}};
  const Vector3d p(0.3, -0.2, 0.7);
  for (const auto& [surf, name] : all) {
    EXPECT_EQ(surf->typeName(), name);
    const std::unique_ptr<Surface> copy = surf->clone();
    EXPECT_EQ(copy->typeName(), name);
    EXPECT_EQ(copy->project(p).point, surf->project(p).point);
    EXPECT_EQ(copy->minRadiusOfCurvature(), surf->minRadiusOfCurvature());
  }
}

TEST(Surfaces, DistanceIsTheProjectionsSigmaAndGradient) {
  // Surface::distance (the clearances' query) against project(): bit for bit, on every
  // surface type, inside, outside, on the surface and at a translated copy.
  const Ellipsoid e(Vector3d(0.1, 0, 0), Vector3d(0.75, 0.25, 0.35), someRotation(0.1, 0.2, 0.3));
  const Sphere s(Vector3d::Zero(), 0.3);
  const Plane pl(somePose(), 0.4, 0.2);
  const Cylinder cy(somePose(), 0.3, 0.5);
  const TranslatedSurface moved(e, Vector3d(0.2, -0.1, 0.05));
  const std::vector<const Surface*> all = {&e, &s, &pl, &cy, &moved};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (const Surface* surf : all) {
    for (int k = 0; k < 300; ++k) {
      Vector3d p(u(rng), u(rng), u(rng));
      if (k % 10 == 0) p = surf->project(p).point;  // on the surface
      const Projection pr = surf->project(p);
      const SurfaceDistance sd = surf->distance(p);
      EXPECT_EQ(sd.signed_distance, pr.signed_distance) << surf->typeName();
      EXPECT_EQ(sd.gradient, pr.gradient) << surf->typeName();
    }
  }
  EXPECT_THROW(e.distance(Vector3d(std::nan(""), 0, 0)), std::invalid_argument);
}

TEST(Surfaces, QueriesAllocateNothing) {
  const Ellipsoid e(Vector3d(0.1, 0, 0), Vector3d(0.75, 0.25, 0.35), someRotation(0.1, 0.2, 0.3));
  const Sphere s(Vector3d::Zero(), 0.3);
  const Plane pl(somePose(), 0.4, 0.2);
  const Cylinder cy(somePose(), 0.3, 0.5);
  const std::vector<const Surface*> all = {&e, &s, &pl, &cy};
  double sink = 0.0;
  test::AllocationCounter counter;
  for (const Surface* surf : all) {
    for (const Vector3d& p : {Vector3d(0.3, -0.2, 0.7), Vector3d(0.0, 0.0, 0.0), Vector3d(5.0, 1.0, -2.0)}) {
      const Projection pr = surf->project(p);
      sink += pr.signed_distance + surf->signedDistance(p) + surf->signedDistanceGradient(p).sum();
      sink += surf->distance(p).signed_distance;
      sink += surf->point(pr.params[0], pr.params[1]).sum() + surf->normal(pr.params[0], pr.params[1]).sum();
      sink += surf->tangents(pr.params[0], pr.params[1]).d_s1.sum() + (surf->isPole(pr.params[0], pr.params[1]) ? 1 : 0);
    }
  }
  const std::size_t n = counter.count();
  if (test::AllocationCounter::available()) {
    EXPECT_EQ(n, 0u);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace surfctl
