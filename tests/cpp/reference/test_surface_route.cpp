// Moves in contact (surface_route.hpp, spline_path.hpp; docs/navigation.md §4.2): the spline
// against finite differences, a route between two points on either side of a region that goes
// around it (checked by sampling the region's clearance along the curve, not with the
// planner's own check), and the refusals that name the region.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "surfctl/geometry/sphere.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/reference/surface_route.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

TEST(SplinePath, PassesThroughItsWaypointsAndIsC2) {
  const SplinePath p({{0.0, 0.0}, {0.3, 0.1}, {0.5, -0.2}, {0.9, 0.0}});
  for (std::size_t i = 0; i < p.waypoints().size(); ++i) {
    EXPECT_LE((p.params(p.knots()[i]) - p.waypoints()[i]).norm(), 1e-14) << i;
  }
  EXPECT_LE(p.secondDerivative(0.0).norm(), 1e-12);  // natural ends
  EXPECT_LE(p.secondDerivative(1.0).norm(), 1e-12);
  // Derivatives against central differences, inside pieces and across the knots.
  const double h = 1e-6;
  for (double u : {0.05, 0.2, 0.37, 0.5, 0.71, 0.95}) {
    const Eigen::Vector2d d1 = (p.params(u + h) - p.params(u - h)) / (2 * h);
    const Eigen::Vector2d d2 = (p.derivative(u + h) - p.derivative(u - h)) / (2 * h);
    EXPECT_LE((d1 - p.derivative(u)).norm(), 1e-7) << u;
    EXPECT_LE((d2 - p.secondDerivative(u)).norm(), 1e-5) << u;
  }
  for (std::size_t i = 1; i + 1 < p.knots().size(); ++i) {
    const double k = p.knots()[i];
    EXPECT_LE((p.derivative(k - 1e-12) - p.derivative(k + 1e-12)).norm(), 1e-9) << i;
    EXPECT_LE((p.secondDerivative(k - 1e-12) - p.secondDerivative(k + 1e-12)).norm(), 1e-8) << i;
  }
  EXPECT_THROW(SplinePath({{0.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(SplinePath({{0.0, 0.0}, {0.0, 0.0}}), std::invalid_argument);
}

/// The paper's scene (ellipsoid, obstacles, regions) and belt zone.
struct PaperScene {
  ScenarioSpec spec = test::paperSpec();
  BuiltScenario built = buildScenario(spec);
};

const PaperScene& paperScene() {
  static const PaperScene s;
  return s;
}

/// Brute force: the tip centre's clearance to region r along the curve, densely sampled.
double regionClearanceAlong(const Scene& scene, const BeltZone& belt, const SurfacePath& path, std::size_t r) {
  double worst = INFINITY;
  for (int k = 0; k <= 20000; ++k) {
    const Eigen::Vector2d s = path.params(k / 20000.0);
    const Eigen::Vector3d x = belt.tipCenterAt(s.x(), s.y(), belt.delta());
    worst = std::min(worst, (x - scene.regions[r].center()).norm() - scene.regions[r].radius() - scene.tip_radius);
  }
  return worst;
}

/// Two points on either side of region 0 along s1, the first s1 offsets (in steps of 0.01) where
/// the tip keeps 0.05 m from everything.
std::pair<Eigen::Vector2d, Eigen::Vector2d> acrossRegion0(const Scene& scene, const BeltZone& belt) {
  const Eigen::Vector2d c = belt.surface().project(scene.regions[0].center()).params;
  auto clear = [&](double ds) { return tipClearanceAt(scene, belt, c + Eigen::Vector2d(ds, 0.0)).clearance >= 0.05; };
  double left = 0.0, right = 0.0;
  while (!clear(-left)) left += 0.01;
  while (!clear(right)) right += 0.01;
  return {c - Eigen::Vector2d(left, 0.0), c + Eigen::Vector2d(right, 0.0)};
}

TEST(SurfaceRoute, GoesAroundARegionBetweenPointsOnEitherSide) {
  const PaperScene& p = paperScene();
  const Scene& scene = p.built.scene;
  const BeltZone& belt = p.built.belt;
  const auto [from, to] = acrossRegion0(scene, belt);
  // The straight line crosses the region: a planner that ignored it would fail below.
  const SplinePath straight({from, to});
  ASSERT_LT(regionClearanceAlong(scene, belt, straight, 0), 0.0);

  const SurfaceRoute route = planSurfaceRoute(scene, belt, from, to);
  EXPECT_LE((route.path->params(0.0) - from).norm(), 1e-12);
  EXPECT_LE((route.path->params(1.0) - to).norm(), 1e-12);
  for (std::size_t r = 0; r < scene.regions.size(); ++r) {
    EXPECT_GE(regionClearanceAlong(scene, belt, *route.path, r), 0.02) << "region " << r;
  }
  EXPECT_GE(route.min_clearance, 0.02);
  EXPECT_GT(route.grid_nodes, 0);
  std::printf("around region 0: %zu waypoints, %d grid nodes, length %.3f m, min clearance %.4f m (%s)\n",
              route.path->waypoints().size(), route.grid_nodes, route.length, route.min_clearance,
              route.min_clearance_what.c_str());
  // A route without a region in the way is the straight segment.
  const Eigen::Vector2d t = p.built.target.params;
  const SurfaceRoute direct = planSurfaceRoute(scene, belt, t, t + Eigen::Vector2d(0.1, -0.05));
  EXPECT_EQ(direct.path->waypoints().size(), 2u);
  EXPECT_EQ(direct.grid_nodes, 0);
}

std::string routeError(const Scene& scene, const BeltZone& belt, const Eigen::Vector2d& from,
                       const Eigen::Vector2d& to) {
  try {
    planSurfaceRoute(scene, belt, from, to);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SurfaceRoute, RefusesAnEndInsideARegionNamingIt) {
  const PaperScene& p = paperScene();
  const Eigen::Vector2d inside = p.built.belt.surface().project(p.built.scene.regions[1].center()).params;
  const std::string e = routeError(p.built.scene, p.built.belt, p.built.target.params, inside);
  EXPECT_NE(e.find("the end (s1, s2)"), std::string::npos) << e;
  EXPECT_NE(e.find("region 1"), std::string::npos) << e;
}

TEST(SurfaceRoute, RefusesAnEndEnclosedByRegionsNamingThem) {
  // A sphere; eight regions in a ring of 0.12 m around a point P leave P clear but enclosed.
  const auto sphere = std::make_shared<Sphere>(Eigen::Vector3d::Zero(), 0.45);
  const BeltZone belt(*sphere, 0.03, 0.02, 0.005);
  Scene scene;
  scene.surface = sphere;
  const Eigen::Vector2d P(-1.2, 0.2);
  const Eigen::Vector3d c = sphere->point(P.x(), P.y()), n = sphere->normal(P.x(), P.y());
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * M_PI * k / 8;
    scene.regions.emplace_back(c + 0.12 * (std::cos(a) * e1 + std::sin(a) * e2), 0.07);
  }
  ASSERT_GE(tipClearanceAt(scene, belt, P).clearance, 0.02);
  const std::string e = routeError(scene, belt, Eigen::Vector2d(0.5, -0.3), P);
  EXPECT_NE(e.find("enclosed by"), std::string::npos) << e;
  for (int k = 0; k < 8; ++k) EXPECT_NE(e.find("region " + std::to_string(k)), std::string::npos) << k << ": " << e;
  // Without the ring the same move is planned.
  Scene open = scene;
  open.regions.clear();
  EXPECT_NO_THROW(planSurfaceRoute(open, belt, Eigen::Vector2d(0.5, -0.3), P));
}

}  // namespace
}  // namespace surfctl
