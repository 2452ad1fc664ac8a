// The open surfaces closed into solids (docs/geometry.md, "Open surfaces"): the plane patch as the top
// face of a slab, the cylinder wall as the side of a capped solid cylinder. Against an
// independent brute force over the solid's whole boundary (near and past the border, on
// the back side, inside), finite differences for ∇σ and the border insets, continuity of
// σ and ∇σ across the border, in rotated and translated poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "surface_oracle.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/geometry/translated_surface.hpp"

namespace surfctl {
namespace {

using test::kPi;
using Eigen::Vector3d;

// ------------------------------------------------------------------ oracle

// One face of a solid's boundary: [0, 1]² → a point in the solid's local frame; a
// periodic first parameter (an azimuth) wraps instead of being clamped.
struct Face {
  std::function<Vector3d(double, double)> f;
  bool periodic = false;
  Vector3d operator()(double a, double b) const { return f(a, b); }
};

// Distance from q to a set of faces: a 40×40 grid per face, then 24 rounds of a 7×7 grid
// shrinking around the best sample (independent of the library's closed forms).
double bruteDistance(const std::vector<Face>& faces, const Vector3d& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Face& f : faces) {
    const int n = 40;
    double ba = 0.0, bb = 0.0, bd = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double d = (f(double(i) / n, double(j) / n) - q).norm();
        if (d < bd) {
          bd = d;
          ba = double(i) / n;
          bb = double(j) / n;
        }
      }
    }
    double half = 1.0 / n;
    for (int level = 0; level < 24; ++level) {
      const double a0 = ba, b0 = bb;
      for (int i = -3; i <= 3; ++i) {
        for (int j = -3; j <= 3; ++j) {
          const double a = f.periodic ? a0 + half * i / 3.0 : std::clamp(a0 + half * i / 3.0, 0.0, 1.0);
          const double b = std::clamp(b0 + half * j / 3.0, 0.0, 1.0);
          const double d = (f(a, b) - q).norm();
          if (d < bd) {
            bd = d;
            ba = a;
            bb = b;
          }
        }
      }
      half *= 0.45;
    }
    best = std::min(best, bd);
  }
  return best;
}

double lerp(double lo, double hi, double t) { return lo + (hi - lo) * t; }

std::vector<Face> slabFaces(double u, double v, double T) {
  return {
      Face{[=](double a, double b) { return Vector3d(lerp(-u, u, a), lerp(-v, v, b), 0.0); }},  // the patch
      Face{[=](double a, double b) { return Vector3d(lerp(-u, u, a), lerp(-v, v, b), -T); }},   // the back
      Face{[=](double a, double b) { return Vector3d(u, lerp(-v, v, a), lerp(-T, 0.0, b)); }},
      Face{[=](double a, double b) { return Vector3d(-u, lerp(-v, v, a), lerp(-T, 0.0, b)); }},
      Face{[=](double a, double b) { return Vector3d(lerp(-u, u, a), v, lerp(-T, 0.0, b)); }},
      Face{[=](double a, double b) { return Vector3d(lerp(-u, u, a), -v, lerp(-T, 0.0, b)); }},
  };
}

std::vector<Face> rectangleOutline(double u, double v) {
  return {
      Face{[=](double a, double) { return Vector3d(lerp(-u, u, a), v, 0.0); }},
      Face{[=](double a, double) { return Vector3d(lerp(-u, u, a), -v, 0.0); }},
      Face{[=](double a, double) { return Vector3d(u, lerp(-v, v, a), 0.0); }},
      Face{[=](double a, double) { return Vector3d(-u, lerp(-v, v, a), 0.0); }},
  };
}

std::vector<Face> solidCylinderFaces(double r, double L) {
  const auto at = [](double rho, double a, double z) {
    return Vector3d(rho * std::cos(lerp(-kPi, kPi, a)), rho * std::sin(lerp(-kPi, kPi, a)), z);
  };
  // A cap as the square [−r, r]² pulled onto the disk (no polar singularity at its centre).
  const auto cap = [r](double a, double b, double z) {
    Vector3d p(lerp(-r, r, a), lerp(-r, r, b), z);
    const double rho = std::hypot(p.x(), p.y());
    if (rho > r) p.head<2>() *= r / rho;
    return p;
  };
  return {
      {[=](double a, double b) { return at(r, a, lerp(-L, L, b)); }, true},
      {[=](double a, double b) { return cap(a, b, L); }},
      {[=](double a, double b) { return cap(a, b, -L); }},
      // The caps once more in polar form: the square's clamped rim is flat for the local
      // search, the polar form is not; each face gives an upper bound, the minimum is kept.
      {[=](double a, double b) { return at(lerp(0.0, r, b), a, L); }, true},
      {[=](double a, double b) { return at(lerp(0.0, r, b), a, -L); }, true},
  };
}

std::vector<Face> rims(double r, double L) {
  const auto at = [](double rho, double a, double z) {
    return Vector3d(rho * std::cos(lerp(-kPi, kPi, a)), rho * std::sin(lerp(-kPi, kPi, a)), z);
  };
  return {
      {[=](double a, double) { return at(r, a, L); }, true},
      {[=](double a, double) { return at(r, a, -L); }, true},
  };
}

struct OpenSurfaceCase {
  std::string label;
  const Surface* surface;
  Eigen::Isometry3d pose;              // world_T_local
  std::vector<Face> solid, border;     // in the local frame
  std::function<bool(const Vector3d&)> inside;  // local point in the closed solid
  std::vector<Vector3d> points;        // local sample points
};

// Checks σ, the closest point, ∇σ (FD where smooth), the parameters and the border
// distance of every sample point against the oracle.
void checkAgainstOracle(const OpenSurfaceCase& c) {
  double worst = 0.0, worst_fd = 0.0, worst_border = 0.0;
  int n_fd = 0;
  const ParamBounds b = c.surface->paramBounds();
  for (const Vector3d& q : c.points) {
    const Vector3d p = c.pose * q;
    const Vector3d q_used = c.pose.inverse() * p;
    const Projection pr = c.surface->project(p);
    const double ref = bruteDistance(c.solid, q_used);
    const double err = std::abs(std::abs(pr.signed_distance) - ref);
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-9) << c.label << " local " << q_used.transpose() << ": sigma " << pr.signed_distance
                         << ", brute force " << ref;
    if (ref > 1e-9) {
      ASSERT_EQ(pr.signed_distance < 0.0, c.inside(q_used)) << c.label << " sign at " << q_used.transpose();
    }
    ASSERT_NEAR((pr.point - p).norm(), std::abs(pr.signed_distance), 1e-12) << c.label;
    ASSERT_LE(bruteDistance(c.solid, c.pose.inverse() * pr.point), 1e-9) << c.label << ": point off the solid";
    ASSERT_NEAR(pr.gradient.norm(), 1.0, 1e-12) << c.label;
    ASSERT_TRUE(pr.params[0] >= b.s1_min && pr.params[0] <= b.s1_max && pr.params[1] >= b.s2_min &&
                pr.params[1] <= b.s2_max)
        << c.label;
    ASSERT_LE((c.surface->normal(pr.params[0], pr.params[1]) - pr.normal).norm(), 1e-12) << c.label;
    // σ is the distance along ∇σ: p − σ ∇σ is the closest point.
    ASSERT_LE((p - pr.signed_distance * pr.gradient - pr.point).norm(), 1e-12) << c.label;

    const double d_border = c.surface->distanceToBorder(p);
    const double ref_border = bruteDistance(c.border, q_used);
    worst_border = std::max(worst_border, std::abs(d_border - ref_border));
    ASSERT_NEAR(d_border, ref_border, 1e-9) << c.label << " border distance at " << q_used.transpose();

    // ∇σ by central differences: σ is C¹ outside the solid (a convex set) and smooth
    // inside away from the planes where two faces are equally near.
    const double h = 1e-7;
    bool smooth = pr.signed_distance > 1e-4;
    if (pr.signed_distance < -1e-4) {
      // Inside: smooth when the second-nearest face is clearly farther.
      int near = 0;
      for (const Face& f : c.solid) near += bruteDistance({f}, q_used) < std::abs(pr.signed_distance) + 1e-4;
      smooth = near == 1;
    }
    if (!smooth) continue;
    Vector3d fd;
    for (int k = 0; k < 3; ++k) {
      const Vector3d dp = h * Vector3d::Unit(k);
      fd[k] = (c.surface->signedDistance(p + dp) - c.surface->signedDistance(p - dp)) / (2 * h);
    }
    const double e = (fd - pr.gradient).lpNorm<Eigen::Infinity>();
    worst_fd = std::max(worst_fd, e);
    ++n_fd;
    // C^{1,1} outside: the Hessian may jump by 1/σ between a face and an edge region.
    ASSERT_LE(e, 1e-6 + h / std::abs(pr.signed_distance)) << c.label << " grad at " << q_used.transpose()
                                                            << ": " << pr.gradient.transpose() << " FD " << fd.transpose();
  }
  EXPECT_GE(n_fd, 300) << c.label;
  std::printf("[geometry] %s: %zu points, worst |sigma - brute| = %.2g m, |grad - FD| = %.2g (%d points), "
              "|border distance - brute| = %.2g m\n",
              c.label.c_str(), c.points.size(), worst, worst_fd, n_fd, worst_border);
}

// Along segments crossing the border (above, on and below the patch's plane, through the
// solid and behind it): σ is 1-Lipschitz, and outside the solid ∇σ changes by at most
// |Δp|/σ per step (the bound of a convex set's distance).
void checkContinuityAcross(const Surface& s, const std::vector<std::pair<Vector3d, Vector3d>>& segments,
                           const std::string& label) {
  double worst_jump = 0.0;
  for (const auto& [a, b] : segments) {
    const int n = 4000;
    Projection prev = s.project(a);
    Vector3d p_prev = a;
    for (int k = 1; k <= n; ++k) {
      const Vector3d p = a + (b - a) * (double(k) / n);
      const Projection pr = s.project(p);
      const double step = (p - p_prev).norm();
      const double jump = std::abs(pr.signed_distance - prev.signed_distance);
      worst_jump = std::max(worst_jump, jump / step);
      ASSERT_LE(jump, step * (1.0 + 1e-9)) << label << ": sigma jumps at " << p.transpose();
      const double d = std::min(pr.signed_distance, prev.signed_distance);
      if (d > 1e-3) {
        ASSERT_LE((pr.gradient - prev.gradient).norm(), 1.01 * step / d + 1e-12) << label << ": grad jumps at " << p.transpose();
      }
      prev = pr;
      p_prev = p;
    }
  }
  std::printf("[geometry] %s: %zu segments across the border, max |d sigma|/|dp| = %.6f\n", label.c_str(),
              segments.size(), worst_jump);
}

// Border insets against the local coordinates, and their gradients against FD.
void checkInsets(const Surface& s, const Eigen::Isometry3d& pose, const std::vector<Vector3d>& local_points,
                 const std::function<std::vector<double>(const Vector3d&)>& expected, const std::string& label) {
  for (const Vector3d& q : local_points) {
    const Vector3d p = pose * q;
    const BorderInsets e = s.borderInsets(p);
    const std::vector<double> want = expected(pose.inverse() * p);
    ASSERT_EQ(e.count, static_cast<int>(want.size())) << label;
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < e.count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      ASSERT_NEAR(e.value[k], want[k], 1e-12) << label << " inset " << i;
      smallest = std::min(smallest, want[k]);
      const double h = 1e-6;
      for (int a = 0; a < 3; ++a) {
        const Vector3d dp = h * Vector3d::Unit(a);
        const double fd = (s.borderInsets(p + dp).value[k] - s.borderInsets(p - dp).value[k]) / (2 * h);
        ASSERT_NEAR(fd, e.gradient[k][a], 1e-8) << label << " inset " << i;
      }
    }
    ASSERT_NEAR(e.smallest(), smallest, 1e-12);
  }
}

std::vector<Vector3d> samples(std::mt19937& rng, const Vector3d& lo, const Vector3d& hi, int n) {
  std::uniform_real_distribution<double> t(0.0, 1.0);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) out.emplace_back(lerp(lo.x(), hi.x(), t(rng)), lerp(lo.y(), hi.y(), t(rng)), lerp(lo.z(), hi.z(), t(rng)));
  return out;
}

std::vector<Eigen::Isometry3d> poses() {
  Eigen::Isometry3d turned = test::somePose();
  Eigen::Isometry3d wall = Eigen::Isometry3d::Identity();  // a wall facing the robot (−x), raised
  wall.linear() = Eigen::AngleAxisd(-kPi / 2, Vector3d::UnitY()).toRotationMatrix();
  wall.translation() = Vector3d(0.9, -0.1, 0.6);
  return {turned, wall, Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.3))};
}

// ------------------------------------------------------------------ plane patch

TEST(OpenSurfaces, PlanePatchIsTheTopOfASlab) {
  const double u = 0.3, v = 0.2, T = 0.1;
  int pose_index = 0;
  for (const Eigen::Isometry3d& pose : poses()) {
    std::mt19937 rng(31 + pose_index);
    const Plane plane(pose, u, v, T);
    OpenSurfaceCase c{"plane slab pose " + std::to_string(pose_index++), &plane, pose, slabFaces(u, v, T),
                      rectangleOutline(u, v),
                      [=](const Vector3d& q) { return std::abs(q.x()) <= u && std::abs(q.y()) <= v && q.z() <= 0.0 && q.z() >= -T; },
                      {}};
    auto add = [&](const std::vector<Vector3d>& pts) { c.points.insert(c.points.end(), pts.begin(), pts.end()); };
    add(samples(rng, Vector3d(-1.5 * u, -1.5 * v, -T - 0.2), Vector3d(1.5 * u, 1.5 * v, 0.3), 300));  // around
    add(samples(rng, Vector3d(u - 0.02, -v, -0.03), Vector3d(u + 0.02, v, 0.03), 100));                // near an edge
    add(samples(rng, Vector3d(u, -v - 0.1, -0.4), Vector3d(u + 0.4, v + 0.1, 0.4), 150));              // past it
    add(samples(rng, Vector3d(-u, -v, -T - 0.3), Vector3d(u, v, -T), 100));                           // behind
    add(samples(rng, Vector3d(-u, -v, -T), Vector3d(u, v, 0.0), 100));                                 // inside
    add(samples(rng, Vector3d(-u, -v, -0.002), Vector3d(u, v, 0.002), 50));                            // at the patch
    checkAgainstOracle(c);

    // Over the patch σ is the height and the closest point is the patch point.
    for (const Vector3d& q : samples(rng, Vector3d(-u + 0.06, -v + 0.06, -0.05), Vector3d(u - 0.06, v - 0.06, 0.3), 200)) {
      const Projection pr = plane.project(pose * q);
      ASSERT_NEAR(pr.signed_distance, q.z(), 1e-12);
      ASSERT_LE((pr.point - plane.point(pr.params[0], pr.params[1])).norm(), 1e-12);
      ASSERT_LE((pr.gradient - pose.linear().col(2)).norm(), 1e-15);
    }
    // Past the border σ is positive at every height outside the slab — the sign the
    // infinite plane gave there made h jump from +0.32 m to −0.23 m in one step.
    for (double z : {0.3, 0.0, -0.05, -0.23, -T - 0.05}) {
      const Projection pr = plane.project(pose * Vector3d(u + 0.1, 0.0, z));
      EXPECT_GT(pr.signed_distance, 0.0) << "z = " << z;
    }
    std::vector<std::pair<Vector3d, Vector3d>> segments;
    for (double z : {0.2, 0.01, 0.0, -0.01, -0.05, -T / 2, -0.09, -T, -0.2}) {
      segments.emplace_back(pose * Vector3d(u - 0.15, 0.05, z), pose * Vector3d(u + 0.15, 0.05, z));
      segments.emplace_back(pose * Vector3d(-0.1, -v - 0.15, z), pose * Vector3d(-0.1, -v + 0.15, z));
    }
    segments.emplace_back(pose * Vector3d(u + 0.05, 0.0, 0.3), pose * Vector3d(u + 0.05, 0.0, -0.4));  // down past the edge
    segments.emplace_back(pose * Vector3d(u + 0.1, v + 0.1, 0.2), pose * Vector3d(u - 0.1, v - 0.1, -0.3));  // over a corner
    checkContinuityAcross(plane, segments, c.label);
    checkInsets(plane, pose, samples(rng, Vector3d(-2 * u, -2 * v, -0.5), Vector3d(2 * u, 2 * v, 0.5), 100),
                [=](const Vector3d& q) { return std::vector<double>{u - q.x(), u + q.x(), v - q.y(), v + q.y()}; },
                c.label);
  }
}

TEST(OpenSurfaces, CylinderWallIsTheSideOfASolid) {
  const double r = 0.25, L = 0.3;
  int pose_index = 0;
  for (const Eigen::Isometry3d& pose : poses()) {
    std::mt19937 rng(41 + pose_index);
    const Cylinder cyl(pose, r, L);
    OpenSurfaceCase c{"solid cylinder pose " + std::to_string(pose_index++), &cyl, pose, solidCylinderFaces(r, L),
                      rims(r, L),
                      [=](const Vector3d& q) { return std::hypot(q.x(), q.y()) <= r && std::abs(q.z()) <= L; },
                      {}};
    auto add = [&](const std::vector<Vector3d>& pts) { c.points.insert(c.points.end(), pts.begin(), pts.end()); };
    add(samples(rng, Vector3d(-1.6 * r, -1.6 * r, -1.5 * L), Vector3d(1.6 * r, 1.6 * r, 1.5 * L), 300));
    add(samples(rng, Vector3d(-r - 0.03, -0.05, L - 0.03), Vector3d(-r + 0.03, 0.05, L + 0.03), 100));  // at a rim
    add(samples(rng, Vector3d(-0.8 * r, -0.8 * r, L), Vector3d(0.8 * r, 0.8 * r, L + 0.3), 100));       // past an end, within r
    add(samples(rng, Vector3d(r, -0.1, -L - 0.3), Vector3d(r + 0.3, 0.1, -L), 100));                    // past an end, outside
    add(samples(rng, Vector3d(-r, -r, -L), Vector3d(r, r, L), 150));                                    // inside
    checkAgainstOracle(c);

    for (double rho : {0.0, 0.1, r - 0.01, r + 0.1}) {
      const Projection pr = cyl.project(pose * Vector3d(rho, 0.0, L + 0.05));
      EXPECT_GT(pr.signed_distance, 0.0) << "rho = " << rho;  // the open wall gave −0.08 m within the radius
    }
    std::vector<std::pair<Vector3d, Vector3d>> segments;
    for (double rho : {0.0, 0.1, 0.2, r - 0.01, r, r + 0.01, r + 0.1}) {
      segments.emplace_back(pose * Vector3d(rho, 0.02, L - 0.2), pose * Vector3d(rho, 0.02, L + 0.2));
    }
    segments.emplace_back(pose * Vector3d(r + 0.2, 0.0, L + 0.05), pose * Vector3d(0.0, 0.0, L + 0.05));  // over the cap
    checkContinuityAcross(cyl, segments, c.label);
    checkInsets(cyl, pose, samples(rng, Vector3d(-2 * r, -2 * r, -2 * L), Vector3d(2 * r, 2 * r, 2 * L), 100),
                [=](const Vector3d& q) { return std::vector<double>{L - q.z(), L + q.z()}; }, c.label);
  }
}

TEST(OpenSurfaces, TranslatedSurfacesMoveTheirBorderAndClosedOnesHaveNone) {
  const Plane plane(test::somePose(), 0.3, 0.2, 0.1);
  const Vector3d offset(0.01, -0.02, 0.03);
  const TranslatedSurface moved(plane, offset);
  std::mt19937 rng(5);
  for (const Vector3d& p : samples(rng, Vector3d(-1, -1, -1), Vector3d(1, 1, 1), 50)) {
    const BorderInsets a = moved.borderInsets(p), b = plane.borderInsets(p - offset);
    ASSERT_EQ(a.count, 4);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(a.value[static_cast<std::size_t>(i)], b.value[static_cast<std::size_t>(i)]);
    ASSERT_EQ(moved.distanceToBorder(p), plane.distanceToBorder(p - offset));
    ASSERT_EQ(moved.project(p).signed_distance, plane.project(p - offset).signed_distance);
  }
  EXPECT_EQ(moved.solidHalfThickness(), 0.05);
  const Sphere sphere(Vector3d(0.1, 0.2, 0.3), 0.4);
  EXPECT_EQ(sphere.borderInsets(Vector3d::Zero()).count, 0);
  EXPECT_TRUE(std::isinf(sphere.borderInsets(Vector3d::Zero()).smallest()));
  EXPECT_TRUE(std::isinf(sphere.distanceToBorder(Vector3d::Zero())));
  EXPECT_TRUE(std::isinf(sphere.solidHalfThickness()));
  EXPECT_THROW(plane.borderInsets(Vector3d(NAN, 0, 0)), std::invalid_argument);
  EXPECT_THROW(plane.distanceToBorder(Vector3d(0, INFINITY, 0)), std::invalid_argument);
  EXPECT_THROW(Plane(Eigen::Isometry3d::Identity(), 0.3, 0.2, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
