// BSplineSurface against independent oracles: a de Boor evaluation written in the test,
// finite differences for the tangents, the normal and the curvatures, a dense-grid ρ_m, a
// brute-force closest point near, far, past the border and behind the patch, and the
// named errors for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>

#include "alloc_counter.hpp"
#include "bspline_fixture.hpp"
#include "surfctl/geometry/belt_zone.hpp"

namespace surfctl {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using test::Grid;

void expectThrowsWith(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one containing: " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(BSplineSurface, PointMatchesDeBoorForEveryDegree) {
  for (int degree : {3, 4, 5}) {
    const Grid g = test::curvedPanelGrid(7, 8);
    const BSplineSurface s(g, degree);
    std::mt19937 rng(degree);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int k = 0; k < 200; ++k) {
      const double a = k == 0 ? 0.0 : k == 1 ? 1.0 : u(rng), b = k == 0 ? 1.0 : k == 1 ? 0.0 : u(rng);
      worst = std::max(worst, (s.point(a, b) - test::deBoorPoint(g, degree, a, b)).norm());
    }
    EXPECT_LT(worst, 1e-14) << "degree " << degree;
    // Clamped knots: the corners interpolate the corner control points.
    EXPECT_LT((s.point(0, 0) - g[0][0]).norm(), 1e-15);
    EXPECT_LT((s.point(1, 1) - g.back().back()).norm(), 1e-15);
  }
}

TEST(BSplineSurface, DerivativesAndNormalMatchFiniteDifferences) {
  const Grid g = test::curvedPanelGrid();
  for (bool flip : {false, true}) {
    const BSplineSurface s(g, 3, flip);
    const double h = 1e-6;
    for (double a : {0.013, 0.31, 0.5, 0.77, 0.99}) {
      for (double b : {0.02, 0.4, 0.66, 0.98}) {
        const BSplineDerivatives d = s.derivatives(a, b);
        const Vector3d fd1 = (s.point(a + h, b) - s.point(a - h, b)) / (2 * h);
        const Vector3d fd2 = (s.point(a, b + h) - s.point(a, b - h)) / (2 * h);
        EXPECT_LT((d.d1 - fd1).norm(), 1e-8);
        EXPECT_LT((d.d2 - fd2).norm(), 1e-8);
        EXPECT_LT((d.d11 - (s.derivatives(a + h, b).d1 - s.derivatives(a - h, b).d1) / (2 * h)).norm(), 1e-5);
        EXPECT_LT((d.d12 - (s.derivatives(a, b + h).d1 - s.derivatives(a, b - h).d1) / (2 * h)).norm(), 1e-5);
        EXPECT_LT((d.d22 - (s.derivatives(a, b + h).d2 - s.derivatives(a, b - h).d2) / (2 * h)).norm(), 1e-5);
        const Vector3d n = s.normal(a, b);
        const Vector3d cross = fd1.cross(fd2).normalized();
        EXPECT_LT((n - (flip ? -cross : cross)).norm(), 1e-8);
        EXPECT_NEAR(n.norm(), 1.0, 1e-14);
      }
    }
  }
}

// κ from the Weingarten map: ∂N/∂s = S ∂g/∂s, S from finite differences of the normal.
TEST(BSplineSurface, PrincipalCurvaturesMatchFiniteDifferencesOfTheNormal) {
  const BSplineSurface s(test::curvedPanelGrid(6, 7, 3.0));
  const double h = 1e-6;
  for (double a : {0.1, 0.45, 0.8}) {
    for (double b : {0.15, 0.5, 0.9}) {
      const SurfaceTangents t = s.tangents(a, b);
      Eigen::Matrix<double, 3, 2> J, dN;
      J << t.d_s1, t.d_s2;
      dN << (s.normal(a + h, b) - s.normal(a - h, b)) / (2 * h), (s.normal(a, b + h) - s.normal(a, b - h)) / (2 * h);
      const Eigen::Matrix2d S = (J.transpose() * J).inverse() * J.transpose() * dN;
      Eigen::Vector2d ev = S.eigenvalues().real();
      if (ev[0] > ev[1]) std::swap(ev[0], ev[1]);
      const Vector2d k = s.principalCurvatures(a, b);
      EXPECT_NEAR(k[0], ev[0], 1e-6);
      EXPECT_NEAR(k[1], ev[1], 1e-6);
    }
  }
}

TEST(BSplineSurface, MinRadiusOfCurvatureIsTheDenseGridsWithinATenthOfAPercent) {
  const BSplineSurface s(test::curvedPanelGrid(6, 7, 3.0));
  double kmax = 0.0;
  const int n = 301;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      kmax = std::max(kmax, s.principalCurvatures(i / (n - 1.0), j / (n - 1.0)).cwiseAbs().maxCoeff());
  // The refined value is at least the sampled maximum (ρ_m no larger) and close to it.
  EXPECT_LE(s.minRadiusOfCurvature(), 1.0 / kmax * (1 + 1e-12));
  EXPECT_GT(s.minRadiusOfCurvature(), 1.0 / kmax * (1 - 1e-3));
}

// ------------------------------------------------------------------ the closest point

// Brute force: the library's point() (checked against de Boor above) on a 161² grid,
// then 30 rounds of a 7×7 grid shrinking around the best sample.
Vector2d bruteFoot(const BSplineSurface& s, const Vector3d& p) {
  Vector2d best(0, 0);
  double bd = std::numeric_limits<double>::infinity();
  const int n = 161;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double d = (s.point(i / (n - 1.0), j / (n - 1.0)) - p).squaredNorm();
      if (d < bd) {
        bd = d;
        best = Vector2d(i / (n - 1.0), j / (n - 1.0));
      }
    }
  double h = 1.0 / (n - 1);
  for (int round = 0; round < 30; ++round, h *= 0.5) {
    const Vector2d c = best;
    for (int j = -3; j <= 3; ++j)
      for (int i = -3; i <= 3; ++i) {
        const Vector2d t = (c + Vector2d(i, j) * h / 3.0).cwiseMax(0.0).cwiseMin(1.0);
        const double d = (s.point(t.x(), t.y()) - p).squaredNorm();
        if (d < bd) {
          bd = d;
          best = t;
        }
      }
  }
  return best;
}

TEST(BSplineSurface, ProjectFindsTheBruteForceClosestPointNearFarPastTheBorderAndBehind) {
  const BSplineSurface s(test::curvedPanelGrid(6, 7, 3.0));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.45, 0.45), height(-0.6, 0.6);
  int checked = 0, past_border = 0, behind = 0;
  for (int k = 0; k < 120; ++k) {
    // Near (|height| < 5 cm) for a third of the points, far otherwise; x, y reach past
    // the 0.3 / 0.25 m border.
    const double z = k % 3 == 0 ? 0.05 * height(rng) : height(rng);
    const Vector3d p(u(rng), u(rng), z + 0.2);
    const Projection pr = s.project(p);
    const Vector2d ref = bruteFoot(s, p);
    const double d_lib = (s.point(pr.params.x(), pr.params.y()) - p).norm();
    const double d_ref = (s.point(ref.x(), ref.y()) - p).norm();
    EXPECT_NEAR(d_lib, d_ref, 1e-9) << "p = " << p.transpose();
    EXPECT_LE(d_lib, d_ref + 1e-12);
    past_border += (pr.params.array() <= 0.0).any() || (pr.params.array() >= 1.0).any();
    behind += pr.normal.dot(p - s.point(pr.params.x(), pr.params.y())) < 0.0;
    ++checked;
  }
  EXPECT_GT(past_border, 20);
  EXPECT_GT(behind, 20);
}

TEST(BSplineSurface, SignedDistanceOfTheSlab) {
  const BSplineSurface s(test::curvedPanelGrid(6, 7, 3.0), 3, false, 0.1);
  const Vector2d mid(0.5, 0.5);
  const Vector3d x = s.point(mid.x(), mid.y()), n = s.normal(mid.x(), mid.y());
  EXPECT_NEAR(s.signedDistance(x + 0.03 * n), 0.03, 1e-10);   // above
  EXPECT_NEAR(s.signedDistance(x - 0.03 * n), -0.03, 1e-10);  // in the slab, the patch nearest
  EXPECT_NEAR(s.signedDistance(x - 0.07 * n), -0.03, 1e-10);  // in the slab, the back nearest
  EXPECT_NEAR(s.signedDistance(x - 0.25 * n), 0.15, 1e-10);   // behind the slab: positive
  EXPECT_LT((s.project(x - 0.07 * n).gradient + n).norm(), 1e-9);
  // Past the border above the patch's edge: the distance to the border point.
  const Vector3d e = s.point(1.0, 0.5);
  const Vector3d out = e + 0.05 * s.tangents(1.0, 0.5).d_s1.normalized() + 0.02 * s.normal(1.0, 0.5);
  double to_edge = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 100000; ++i) to_edge = std::min(to_edge, (s.point(1.0, i / 100000.0) - out).norm());
  EXPECT_NEAR(s.signedDistance(out), to_edge, 1e-9);
  EXPECT_GT(s.signedDistance(out), 0.0);
}

// σ is continuous and 1-Lipschitz along segments across the border, through the slab and
// behind it (up to the slab's side, where the inset is an approximate distance).
TEST(BSplineSurface, SignedDistanceIsContinuousAcrossTheBorderAndTheSlab) {
  const BSplineSurface s(test::curvedPanelGrid(6, 7, 3.0), 3, false, 0.1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.45, 0.45), z(-0.2, 0.3);
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    const Vector3d a(u(rng), u(rng), z(rng)), b(u(rng), u(rng), z(rng));
    const int n = 400;
    double prev = s.signedDistance(a);
    for (int i = 1; i <= n; ++i) {
      const double cur = s.signedDistance(a + (b - a) * (i / double(n)));
      worst = std::max(worst, std::abs(cur - prev) / ((b - a).norm() / n));
      prev = cur;
    }
  }
  EXPECT_LT(worst, 1.5);  // a jump would show as a ratio of hundreds
}

TEST(BSplineSurface, GradientAndInsetsMatchFiniteDifferences) {
  const BSplineSurface s(test::curvedPanelGrid());
  const double h = 1e-6;
  for (const Vector2d& st : {Vector2d(0.3, 0.4), Vector2d(0.7, 0.2), Vector2d(0.5, 0.8)}) {
    for (double t : {0.05, -0.02, 0.2}) {
      const Vector3d p = s.point(st.x(), st.y()) + t * s.normal(st.x(), st.y());
      const Projection pr = s.project(p);
      const BorderInsets e = s.borderInsets(p);
      for (int a = 0; a < 3; ++a) {
        const Vector3d dp = Vector3d::Unit(a) * h;
        EXPECT_NEAR(pr.gradient[a], (s.signedDistance(p + dp) - s.signedDistance(p - dp)) / (2 * h), 1e-6);
        const BorderInsets ep = s.borderInsets(p + dp), em = s.borderInsets(p - dp);
        for (int i = 0; i < 4; ++i) {
          const auto k = static_cast<std::size_t>(i);
          EXPECT_NEAR(e.gradient[k][a], (ep.value[k] - em.value[k]) / (2 * h), 1e-6) << "inset " << i;
        }
      }
    }
  }
}

TEST(BSplineSurface, DistanceToBorderMatchesDenseSamplesOfTheEdges) {
  const BSplineSurface s(test::curvedPanelGrid(6, 7, 3.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int k = 0; k < 30; ++k) {
    const Vector3d p(u(rng), u(rng), u(rng));
    double ref = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 20000; ++i) {
      const double a = i / 20000.0;
      for (const Vector2d& st : {Vector2d(a, 0), Vector2d(a, 1), Vector2d(0, a), Vector2d(1, a)})
        ref = std::min(ref, (s.point(st.x(), st.y()) - p).norm());
    }
    EXPECT_LE(s.distanceToBorder(p), ref + 1e-12);
    EXPECT_GT(s.distanceToBorder(p), ref - 1e-6);
  }
}

TEST(BSplineSurface, QueriesAllocateNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP() << "allocation counting disabled (sanitizer)";
  const BSplineSurface s(test::curvedPanelGrid());
  const Vector3d p(0.1, 0.05, 0.2);
  test::AllocationCounter counter;
  const Projection pr = s.project(p);
  const BorderInsets e = s.borderInsets(p);
  const double d = s.distanceToBorder(p) + s.signedDistanceLowerBound(p);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(pr.signed_distance + e.value[0] + d));
}

TEST(BSplineSurface, LowerBoundNeverExceedsSigma) {
  const BSplineSurface s(test::curvedPanelGrid(6, 7, 3.0));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 300; ++k) {
    const Vector3d p(u(rng), u(rng), u(rng) * 0.3);
    EXPECT_LE(s.signedDistanceLowerBound(p), s.signedDistance(p) + 1e-12);
  }
}

// ------------------------------------------------------------------ bad input

TEST(BSplineSurface, BadInputIsANamedError) {
  Grid g = test::curvedPanelGrid(4, 4);
  expectThrowsWith([&] { BSplineSurface(test::curvedPanelGrid(3, 5)); },
                   "BSplineSurface: control_points has 3 rows, expected at least degree + 1 = 4");
  expectThrowsWith([&] { BSplineSurface(test::curvedPanelGrid(5, 3)); },
                   "control_points[0] has 3 points, expected at least degree + 1 = 4");
  Grid ragged = test::curvedPanelGrid(5, 5);
  ragged[2].pop_back();
  expectThrowsWith([&] { BSplineSurface{ragged}; }, "control_points[2] has 4 points, expected 5");
  Grid nan = g;
  nan[1][2].y() = std::numeric_limits<double>::quiet_NaN();
  expectThrowsWith([&] { BSplineSurface{nan}; }, "control_points[1][2] = (");
  Grid collapsed = g;
  for (auto& q : collapsed[0]) q = collapsed[0][0];  // the edge s2 = 0 shrinks to a point
  expectThrowsWith([&] { BSplineSurface{collapsed}; }, "control_points: the normal vanishes at (s1, s2) = (0.0, 0.0)");
  expectThrowsWith([&] { BSplineSurface(g, 2); }, "BSplineSurface: degree = 2, expected 3, 4 or 5");
  expectThrowsWith([&] { BSplineSurface(g, 6); }, "BSplineSurface: degree = 6, expected 3, 4 or 5");
  expectThrowsWith([&] { BSplineSurface(g, 3, false, -1.0); }, "BSplineSurface: thickness = -1");
  const BSplineSurface tight(test::curvedPanelGrid(6, 7, 12.0), 3, false, 0.02);
  expectThrowsWith([&] { BSplineSurface(test::curvedPanelGrid(6, 7, 12.0), 3, false, 0.2); },
                   "BSplineSurface: thickness = 0.2, expected a value below rho_m = ");
  // A patch too curved for the requested δ: the belt refuses it, naming ρ_m.
  expectThrowsWith([&] { BeltZone(tight, 0.5 * tight.minRadiusOfCurvature(), 0.0, 0.0); },
                   "(the smallest radius of curvature of the BSplineSurface)");
  expectThrowsWith([&] { tight.point(1.5, 0.2); }, "BSplineSurface: s1 = 1.5, expected a value in [0.0, 1.0]");
  expectThrowsWith([&] { tight.project(Vector3d(0, std::nan(""), 0)); }, "BSplineSurface: p = (0.0, nan, 0.0)");
}

}  // namespace
}  // namespace surfctl
