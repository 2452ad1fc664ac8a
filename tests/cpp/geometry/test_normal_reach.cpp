// The reach along the inward normal (geometry/normal_reach.hpp) against independent oracles:
// a brute force over a dense sampling of the surface (the ball of radius t centred at
// p − t N is empty of surface points exactly while t ≤ inf_q |p − q|² / (2 N·(p − q)) over
// the points q behind p's tangent plane; as q → p the ratio tends to the normal radius of
// curvature, so the one infimum holds both the focal and the medial-axis bound), the
// ellipsoid's analytic medial axis, and the closed forms of the sphere (R), the cylinder
// (R, or the distance to a cap) and the plane patch (half its slab, or the inset to its border).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "bspline_fixture.hpp"
#include "surfctl/geometry/bspline_surface.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/normal_reach.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"

namespace surfctl {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// The paper's ellipsoid, semi-axes (a, b, c) = (0.75, 0.25, 0.35): b is the smallest, so the
// medial axis is the sheet in the x-z plane.
constexpr double kA = 0.75, kB = 0.25, kC = 0.35;

Vector3d ellipsoidPoint(double u, double v) {
  return Vector3d(kA * std::cos(v) * std::cos(u), kB * std::cos(v) * std::sin(u), kC * std::sin(v));
}

// The infimum of |p − q|² / (2 N·(p − q)) over a 1440 × 721 grid of the ellipsoid in its own
// longitude-latitude chart (written here), then 8 rounds of a 9 × 9 grid shrinking around
// the best sample (the infimum near q → p is approached, not attained, which the shrinking
// grid follows; 8 rounds stop at |p − q| ~ 1e-5 m, before N·(p − q) ~ |p − q|² loses its digits
// to rounding).
double bruteEllipsoidReach(const Vector3d& p, const Vector3d& n) {
  const auto ratio = [&](double u, double v) {
    const Vector3d d = p - ellipsoidPoint(u, v);
    const double along = n.dot(d);
    return along > 1e-13 ? d.squaredNorm() / (2.0 * along) : std::numeric_limits<double>::infinity();
  };
  const int nu = 1440, nv = 721;
  double best = std::numeric_limits<double>::infinity(), bu = 0.0, bv = 0.0;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = -kPi + 2.0 * kPi * i / nu, v = -kPi / 2 + kPi * j / (nv - 1);
      const double r = ratio(u, v);
      if (r < best) {
        best = r;
        bu = u;
        bv = v;
      }
    }
  }
  double hu = 2.0 * kPi / nu, hv = kPi / (nv - 1);
  for (int level = 0; level < 8; ++level) {
    const double u0 = bu, v0 = bv;
    for (int i = -4; i <= 4; ++i) {
      for (int j = -4; j <= 4; ++j) {
        const double u = u0 + i * hu / 4, v = std::clamp(v0 + j * hv / 4, -kPi / 2, kPi / 2);
        const double r = ratio(u, v);
        if (r < best) {
          best = r;
          bu = u;
          bv = v;
        }
      }
    }
    hu *= 0.5;
    hv *= 0.5;
  }
  return best;
}

// The ellipsoid's reach in closed form. The inward normal line of p = (x, y, z) is
// p − λ (x/a², y/b², z/c²); it meets the plane y = 0 at λ = b², in the point
// (x (1 − b²/a²), 0, z (1 − b²/c²)), which lies inside the medial sheet
// X²/((a² − b²)/a)² + Z²/((c² − b²)/c)² ≤ 1 since (x/a)² + (z/c)² ≤ 1. There p and its mirror
// image (x, −y, z) are equally near, so the reach is b² |(x/a², y/b², z/c²)| (at y = 0 the
// limit, the focal distance: b²/a at the long axis's end, ρ_m).
double analyticEllipsoidReach(const Vector3d& p) {
  return kB * kB * Vector3d(p.x() / (kA * kA), p.y() / (kB * kB), p.z() / (kC * kC)).norm();
}

// The paper's target's longitude-latitude and a spread of other points, the poles and the
// ends of the axes among them.
std::vector<Vector3d> ellipsoidSamples() {
  std::vector<Vector3d> out;
  for (const auto& [u, v] : std::vector<std::pair<double, double>>{
           {-0.7857, 0.3854}, {-1.35, 0.3}, {-1.75, 0.45}, {0.0, 0.0}, {-kPi / 2, 0.0}, {0.0, kPi / 2 - 1e-3},
           {0.4, -0.9}, {2.5, 0.2}, {-3.0, -0.1}, {0.05, 0.02}, {1.2, 1.1}}) {
    out.push_back(ellipsoidPoint(u, v));
  }
  return out;
}

TEST(NormalReach, EllipsoidMatchesTheBruteForceAndTheMedialAxis) {
  const Ellipsoid e(Vector3d::Zero(), Vector3d(kA, kB, kC));
  for (const Vector3d& p : ellipsoidSamples()) {
    const double reach = normalReach(e, p);
    const double brute = bruteEllipsoidReach(p, e.project(p).normal);
    const double analytic = analyticEllipsoidReach(p);
    EXPECT_NEAR(brute, analytic, 1e-6) << p.transpose();  // the two oracles agree
    EXPECT_NEAR(reach, analytic, 2e-5) << p.transpose();
    EXPECT_LE(reach, analytic + 1e-9) << p.transpose() << ": never more than the truth";
  }
  // The whole surface's bound is the smallest reach, at the long axis's end.
  EXPECT_NEAR(normalReach(e, Vector3d(kA, 0, 0)), e.minRadiusOfCurvature(), 2e-5);
}

TEST(NormalReach, AtThePaperTargetTheMedialAxisBindsNotTheCurvature) {
  // A local test (the focal distance 1/κ_max, from the shape operator's principal radii)
  // would allow more than is true: the mirror point across y = 0 comes nearer first.
  const Ellipsoid e(Vector3d::Zero(), Vector3d(kA, kB, kC));
  const Vector3d p = ellipsoidPoint(-0.7857, 0.3854);
  const Vector3d n = e.project(p).normal;
  // The smallest normal radius of curvature at p, by the same ratio over a small circle around p.
  double focal = std::numeric_limits<double>::infinity();
  const Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  for (int k = 0; k < 360; ++k) {
    const Vector3d q = e.project(p + 1e-4 * (std::cos(k * kPi / 180) * t1 + std::sin(k * kPi / 180) * t2)).point;
    const Vector3d d = p - q;
    focal = std::min(focal, d.squaredNorm() / (2.0 * n.dot(d)));
  }
  const double reach = normalReach(e, p);
  std::printf("[measured] paper target: reach %.5f m, focal distance %.5f m, rho_m %.5f m\n", reach, focal,
              e.minRadiusOfCurvature());
  EXPECT_LT(reach, 0.9 * focal);
  EXPECT_NEAR(reach, analyticEllipsoidReach(p), 2e-5);
}

TEST(NormalReach, SphereCylinderAndPlaneMatchTheirClosedForms) {
  const Sphere sphere(Vector3d(0.25, 0.05, 0.05), 0.3);
  for (const Vector3d& dir : {Vector3d(0, -1, 0), Vector3d(1, 1, 1).normalized(), Vector3d(0, 0, 1)}) {
    EXPECT_NEAR(normalReach(sphere, sphere.center() + 0.3 * dir), 0.3, 2e-5);
    EXPECT_LE(normalReach(sphere, sphere.center() + 0.3 * dir), 0.3);
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vector3d(0.25, 0.05, 0.1);
  pose.linear() = Eigen::AngleAxisd(0.3, Vector3d(1, 0, 0)).toRotationMatrix();
  const Cylinder cylinder(pose, 0.3, 0.3);
  // Mid-wall: the axis; 0.1 m from a cap: the cap comes nearer first.
  EXPECT_NEAR(normalReach(cylinder, pose * Vector3d(0.3, 0.0, 0.0)), 0.3, 2e-5);
  EXPECT_NEAR(normalReach(cylinder, pose * Vector3d(0.0, -0.3, 0.2)), 0.1, 2e-5);
  const Plane plane(pose, 0.5, 0.4, 0.12);
  // Half the slab (its far face comes nearer beyond), or the inset to the border (the side).
  EXPECT_NEAR(normalReach(plane, pose * Vector3d(0.1, 0.0, 0.0)), 0.06, 2e-5);
  EXPECT_NEAR(normalReach(plane, pose * Vector3d(0.46, 0.0, 0.0)), 0.04, 2e-5);
}

TEST(NormalReach, BSplinePatchReachesHalfItsSlab) {
  // The curved panel (radii of curvature above 0.2 m) on a 0.2 m slab: the back face is the
  // offset at the thickness, so away from the sides it becomes as near as the patch at half of
  // it, before any focal point; near a side, the side face does first.
  const BSplineSurface panel(test::curvedPanelGrid(), 3, false, 0.2);
  ASSERT_GT(panel.minRadiusOfCurvature(), 0.2);
  for (const auto& [s1, s2] : std::vector<std::pair<double, double>>{{0.5, 0.5}, {0.3, 0.6}, {0.7, 0.35}}) {
    EXPECT_NEAR(normalReach(panel, panel.point(s1, s2)), 0.1, 2e-5) << s1 << ", " << s2;
  }
  EXPECT_NEAR(workRegionReach(panel, {panel.point(0.5, 0.5), panel.point(0.6, 0.5)}, 0.02), 0.1, 2e-5);
  const double near_side = normalReach(panel, panel.point(0.02, 0.5));
  EXPECT_LT(near_side, 0.05);
  EXPECT_NEAR(near_side, panel.borderInsets(panel.point(0.02, 0.5)).smallest(), 2e-3);
}

// The ellipsoid's work-region oracle: the smallest analytic reach over a grid of the surface
// (0.0005 rad in the window the points span, widened by 0.1 rad) of the points within
// `radius` of the polyline `feet` (given densely, every 2 mm).
double analyticRegionReach(const std::vector<Vector3d>& feet, double radius, double u_lo, double u_hi, double v_lo,
                           double v_hi) {
  double best = std::numeric_limits<double>::infinity();
  for (double u = u_lo - 0.1; u <= u_hi + 0.1; u += 5e-4) {
    for (double v = v_lo - 0.1; v <= v_hi + 0.1; v += 5e-4) {
      const Vector3d q = ellipsoidPoint(u, v);
      bool near = false;
      for (std::size_t i = 0; i < feet.size() && !near; ++i) near = (q - feet[i]).norm() <= radius;
      if (near) best = std::min(best, analyticEllipsoidReach(q));
    }
  }
  return best;
}

TEST(NormalReach, WorkRegionIsTheSmallestReachAroundThePoints) {
  const Ellipsoid e(Vector3d::Zero(), Vector3d(kA, kB, kC));
  // A polyline from the paper's target towards the path, sparse (its chords are filled in).
  const auto uv = [](double k) { return std::pair<double, double>(-0.7857 - 0.1 * k, 0.3854 - 0.02 * k); };
  std::vector<Vector3d> points, feet;
  for (int k = 0; k <= 6; ++k) points.push_back(ellipsoidPoint(uv(k).first, uv(k).second));
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    for (int j = 0; j < 35; ++j) feet.push_back(e.project(points[i] + (points[i + 1] - points[i]) * (j / 35.0)).point);
  }
  feet.push_back(points.back());
  const double radius = 0.015;
  const NormalReachOptions options;
  const double region = workRegionReach(e, points, radius, options);
  // Feet within foot_spacing of a disc's centre widen it by up to that much: the result lies
  // between the region's reach and that of the region widened by foot_spacing.
  const double exact = analyticRegionReach(feet, radius, uv(6).first, uv(0).first, uv(6).second, uv(0).second);
  const double wide = analyticRegionReach(feet, radius + options.foot_spacing, uv(6).first, uv(0).first,
                                          uv(6).second, uv(0).second);
  std::printf("[measured] region reach %.5f m; oracle %.5f m, widened by foot_spacing %.5f m\n", region, exact, wide);
  EXPECT_LE(region, exact + 1e-4);
  EXPECT_GE(region, wide - 1e-4);
  // Each point alone is larger than the region: the neighbourhood matters.
  double pointwise = std::numeric_limits<double>::infinity();
  for (const Vector3d& p : points) pointwise = std::min(pointwise, normalReach(e, p));
  EXPECT_GT(pointwise, region + 1e-3);
  // The region at a long axis's end is the whole surface's ρ_m.
  EXPECT_NEAR(workRegionReach(e, {Vector3d(kA, 0, 0)}, radius), e.minRadiusOfCurvature(), 2e-5);
  // A cap passes the reach found so far through, and an empty polyline returns it.
  NormalReachOptions capped;
  capped.cap = 0.05;
  EXPECT_EQ(workRegionReach(e, points, radius, capped), 0.05);
  EXPECT_EQ(workRegionReach(e, {}, radius, capped), 0.05);
}

TEST(NormalReach, PlaneRegionNearTheBorderReadsTheInset) {
  const Plane plane(Eigen::Isometry3d::Identity(), 0.5, 0.4, 0.3);
  EXPECT_NEAR(workRegionReach(plane, {Vector3d(0.0, 0.0, 0.0)}, 0.02), 0.15, 2e-5);
  // The disc's outer ring circumscribes it: the inset at the disc's edge is reached, not missed.
  const double near_border = workRegionReach(plane, {Vector3d(0.0, 0.3, 0.0)}, 0.02);
  EXPECT_LE(near_border, 0.08);
  EXPECT_GE(near_border, 0.08 - 1e-4);
}

TEST(NormalReach, BadInputNamesTheField) {
  const Sphere sphere(Vector3d::Zero(), 0.3);
  NormalReachOptions o;
  o.tolerance = 0.0;
  try {
    normalReach(sphere, Vector3d(0.3, 0, 0), o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("NormalReachOptions: tolerance = 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(workRegionReach(sphere, {Vector3d(0.3, 0, 0)}, -1.0), std::invalid_argument);
  EXPECT_THROW(workRegionReach(sphere, {Vector3d(NAN, 0, 0)}, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
