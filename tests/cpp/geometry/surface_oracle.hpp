#pragma once
// Independent oracles for the surface tests: a brute-force closest point (dense sampling of
// each surface in pole-free charts written here, then projected Newton on the chart
// parameters from every discrete local minimum), sample-point sets, and the checks of
// closest points, frames and gradients shared by test_ellipsoid.cpp and test_surfaces.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "surfctl/geometry/surface.hpp"

namespace surfctl::test {

constexpr double kPi = 3.14159265358979323846;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// ------------------------------------------------------------------ brute-force oracle

struct ChartEval {
  Vector3d g, gu, gv, guu, guv, gvv;
};

// A parametrization of (part of) a surface in its own local frame, with the second
// derivatives the Newton refinement needs.
struct Chart {
  std::function<ChartEval(double, double)> eval;
  double u_lo, u_hi;
  bool u_periodic;
  double v_lo, v_hi;
  int nu, nv;
};

// Ellipsoid chart with poles on ±z (the library's parametrization, written again here).
inline Chart ellipsoidChartZ(double a, double b, double c) {
  Chart ch;
  ch.eval = [a, b, c](double u, double v) {
    const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    ChartEval e;
    e.g = Vector3d(a * cv * cu, b * cv * su, c * sv);
    e.gu = Vector3d(-a * cv * su, b * cv * cu, 0.0);
    e.gv = Vector3d(-a * sv * cu, -b * sv * su, c * cv);
    e.guu = Vector3d(-a * cv * cu, -b * cv * su, 0.0);
    e.guv = Vector3d(a * sv * su, -b * sv * cu, 0.0);
    e.gvv = Vector3d(-a * cv * cu, -b * cv * su, -c * sv);
    return e;
  };
  ch.u_lo = -kPi;
  ch.u_hi = kPi;
  ch.u_periodic = true;
  ch.v_lo = -kPi / 2;
  ch.v_hi = kPi / 2;
  ch.nu = 160;
  ch.nv = 81;
  return ch;
}

// Ellipsoid chart with poles on ±x, regular where the first one is singular.
inline Chart ellipsoidChartX(double a, double b, double c) {
  Chart ch;
  ch.eval = [a, b, c](double u, double v) {
    const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    ChartEval e;
    e.g = Vector3d(a * sv, b * cv * cu, c * cv * su);
    e.gu = Vector3d(0.0, -b * cv * su, c * cv * cu);
    e.gv = Vector3d(a * cv, -b * sv * cu, -c * sv * su);
    e.guu = Vector3d(0.0, -b * cv * cu, -c * cv * su);
    e.guv = Vector3d(0.0, b * sv * su, -c * sv * cu);
    e.gvv = Vector3d(-a * sv, -b * cv * cu, -c * cv * su);
    return e;
  };
  ch.u_lo = -kPi;
  ch.u_hi = kPi;
  ch.u_periodic = true;
  ch.v_lo = -kPi / 2;
  ch.v_hi = kPi / 2;
  ch.nu = 160;
  ch.nv = 81;
  return ch;
}

class BruteForce {
 public:
  explicit BruteForce(std::vector<Chart> charts) : charts_(std::move(charts)) {
    for (const Chart& c : charts_) {
      Grid g;
      g.nu = c.nu;
      g.nv = c.nv;
      for (int i = 0; i < c.nu; ++i) {
        // Periodic: nu samples over one period; bounded: endpoints included.
        const double u = c.u_periodic ? c.u_lo + (c.u_hi - c.u_lo) * i / c.nu
                                      : c.u_lo + (c.u_hi - c.u_lo) * i / (c.nu - 1);
        for (int j = 0; j < c.nv; ++j) {
          const double v = c.v_lo + (c.v_hi - c.v_lo) * j / (c.nv - 1);
          g.u.push_back(u);
          g.v.push_back(v);
          g.x.push_back(c.eval(u, v).g);
        }
      }
      grids_.push_back(std::move(g));
    }
  }

  // Distance from q (chart-local frame) to the surface.
  double distance(const Vector3d& q) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < charts_.size(); ++k) best = std::min(best, distanceInChart(k, q));
    return best;
  }

 private:
  struct Grid {
    int nu, nv;
    std::vector<double> u, v;
    std::vector<Vector3d> x;
  };

  double distanceInChart(std::size_t k, const Vector3d& q) const {
    const Chart& c = charts_[k];
    const Grid& g = grids_[k];
    std::vector<double> d2(g.x.size());
    for (std::size_t i = 0; i < g.x.size(); ++i) d2[i] = (g.x[i] - q).squaredNorm();
    // Discrete local minima (≤ every neighbour): one seed per basin, so two nearly equal
    // basins are both refined.
    std::vector<std::pair<double, int>> seeds;
    for (int i = 0; i < g.nu; ++i) {
      for (int j = 0; j < g.nv; ++j) {
        const int idx = i * g.nv + j;
        bool is_min = true;
        for (int di = -1; di <= 1 && is_min; ++di) {
          int ii = i + di;
          if (c.u_periodic) {
            ii = (ii + g.nu) % g.nu;
          } else if (ii < 0 || ii >= g.nu) {
            continue;
          }
          for (int dj = -1; dj <= 1; ++dj) {
            const int jj = j + dj;
            if (jj < 0 || jj >= g.nv || (di == 0 && dj == 0)) continue;
            if (d2[ii * g.nv + jj] < d2[idx]) {
              is_min = false;
              break;
            }
          }
        }
        if (is_min) seeds.emplace_back(d2[idx], idx);
      }
    }
    std::sort(seeds.begin(), seeds.end());
    double best = std::numeric_limits<double>::infinity();
    const std::size_t n_refine = std::min<std::size_t>(seeds.size(), 6);
    for (std::size_t s = 0; s < n_refine; ++s) {
      const int idx = seeds[s].second;
      best = std::min(best, refine(c, g.u[idx], g.v[idx], q));
    }
    return best;
  }

  // Projected Newton on f(u, v) = ½‖g(u, v) − q‖² with a backtracking line search, a
  // Levenberg shift where the Hessian is not positive definite, and active bounds.
  static double refine(const Chart& c, double u, double v, const Vector3d& q) {
    const auto clampU = [&](double x) { return c.u_periodic ? x : std::clamp(x, c.u_lo, c.u_hi); };
    const auto clampV = [&](double x) { return std::clamp(x, c.v_lo, c.v_hi); };
    const auto f = [&](double uu, double vv) { return 0.5 * (c.eval(uu, vv).g - q).squaredNorm(); };
    double fu = f(u, v);
    for (int it = 0; it < 200; ++it) {
      const ChartEval e = c.eval(u, v);
      const Vector3d r = e.g - q;
      Vector2d grad(e.gu.dot(r), e.gv.dot(r));
      Eigen::Matrix2d H;
      H(0, 0) = e.gu.dot(e.gu) + e.guu.dot(r);
      H(0, 1) = H(1, 0) = e.gu.dot(e.gv) + e.guv.dot(r);
      H(1, 1) = e.gv.dot(e.gv) + e.gvv.dot(r);
      const bool fix_u = !c.u_periodic && ((u <= c.u_lo && grad[0] > 0) || (u >= c.u_hi && grad[0] < 0));
      const bool fix_v = (v <= c.v_lo && grad[1] > 0) || (v >= c.v_hi && grad[1] < 0);
      if (fix_u) {
        grad[0] = 0;
        H.row(0).setZero();
        H.col(0).setZero();
        H(0, 0) = 1;
      }
      if (fix_v) {
        grad[1] = 0;
        H.row(1).setZero();
        H.col(1).setZero();
        H(1, 1) = 1;
      }
      if (grad.norm() == 0.0) break;
      const double mean = 0.5 * (H(0, 0) + H(1, 1));
      const double rad = std::hypot(0.5 * (H(0, 0) - H(1, 1)), H(0, 1));
      const double lmin = mean - rad, lmax = mean + rad;  // eigenvalues of the symmetric 2x2
      const double shift = lmin > 1e-10 * std::abs(lmax) ? 0.0 : -lmin + 1e-8 * (std::abs(lmax) + 1e-30);
      const Eigen::Matrix2d A = H + shift * Eigen::Matrix2d::Identity();
      const Vector2d step = -A.inverse() * grad;  // 2x2: closed-form inverse
      double t = 1.0;
      bool accepted = false;
      for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
        const double un = clampU(u + t * step[0]), vn = clampV(v + t * step[1]);
        const double fn = f(un, vn);
        if (fn < fu) {
          u = un;
          v = vn;
          fu = fn;
          accepted = true;
          break;
        }
      }
      if (!accepted || t * step.norm() < 1e-16) break;
    }
    return std::sqrt(2.0 * fu);
  }

  std::vector<Chart> charts_;
  std::vector<Grid> grids_;
};

// ------------------------------------------------------------------ helpers

inline Matrix3d someRotation(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Vector3d::UnitX()))
      .toRotationMatrix();
}

inline Eigen::Isometry3d somePose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = someRotation(0.3, -0.7, 1.1);
  T.translation() = Vector3d(0.2, -0.4, 0.6);
  return T;
}

// Worst errors found, printed at the end of the run (the numbers the report quotes).
struct Worst {
  double closest = 0.0;
  double fd = 0.0;
  ~Worst() {
    std::printf("[geometry] worst |distance - brute force| = %.3g m, worst FD gradient error = %.3g\n", closest,
                fd);
  }
};
inline Worst g_worst;

// Local-frame sample points for a surface of "size" s (semi-axes, or extents), in the
// categories the brief asks for. `on_surface` samples points of the surface itself.
inline std::vector<Vector3d> samplePoints(const Vector3d& size, std::mt19937& rng,
                                   const std::function<Vector3d(std::mt19937&)>& on_surface, int scale = 1) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Vector3d> pts;
  const double smin = size.minCoeff(), smax = size.maxCoeff();
  const auto box = [&](double f) { return Vector3d(f * size.x() * uni(rng), f * size.y() * uni(rng), f * size.z() * uni(rng)); };
  for (int i = 0; i < 300 * scale; ++i) pts.push_back(box(1.5));                 // in and out
  for (int i = 0; i < 150 * scale; ++i) {                                        // inside (ellipsoidal ball)
    Vector3d d(gauss(rng), gauss(rng), gauss(rng));
    d.normalize();
    pts.push_back(std::cbrt(unit(rng)) * d.cwiseProduct(size));
  }
  pts.push_back(Vector3d::Zero());                                               // the centre
  for (int i = 0; i < 60 * scale; ++i) pts.push_back(box(1e-3 * smin / smax));   // near the centre
  for (int axis = 0; axis < 3; ++axis) {                                         // on the axes
    for (int i = 0; i < 30 * scale; ++i) {
      Vector3d p = Vector3d::Zero();
      p[axis] = 2.0 * size[axis] * uni(rng);
      pts.push_back(p);
    }
    pts.push_back(size[axis] * Vector3d::Unit(axis));                            // axis ends (vertices)
    pts.push_back(-size[axis] * Vector3d::Unit(axis));
  }
  for (int axis = 0; axis < 3; ++axis) {                                         // on the planes of symmetry
    for (int i = 0; i < 30 * scale; ++i) {
      Vector3d p = box(1.5);
      p[axis] = 0.0;
      pts.push_back(p);
    }
  }
  for (int i = 0; i < 100 * scale; ++i) pts.push_back(on_surface(rng));         // on the surface
  for (int i = 0; i < 100 * scale; ++i) {                                        // near the surface
    const Vector3d s = on_surface(rng);
    const double t = std::pow(10.0, -12.0 + 9.0 * unit(rng)) * (uni(rng) < 0 ? -1.0 : 1.0);
    pts.push_back(s + t * smin * Vector3d(uni(rng), uni(rng), uni(rng)));
  }
  for (int i = 0; i < 110 * scale; ++i) {                                        // far away (up to ~100 m)
    Vector3d d(gauss(rng), gauss(rng), gauss(rng));
    pts.push_back(d.normalized() * smax * std::pow(10.0, 1.0 + 1.3 * unit(rng)));
  }
  return pts;
}

// Checks every projection against the brute force and the basic invariants.
// `sign_of` is an independent inside/outside classification (-1, +1, or 0 when the
// point is too close to the surface to tell).
inline void checkClosestPoints(const Surface& surface, const BruteForce& brute,
                        const std::function<Vector3d(const Vector3d&)>& to_world,
                        const std::function<Vector3d(const Vector3d&)>& to_local,
                        const std::vector<Vector3d>& local_points,
                        const std::function<int(const Vector3d&)>& sign_of, const std::string& label) {
  ASSERT_GE(local_points.size(), 1000u) << label;
  double worst = 0.0;
  for (const Vector3d& q : local_points) {
    const Vector3d p = to_world(q);
    const Vector3d q_used = to_local(p);  // the point the surface actually sees
    const Projection pr = surface.project(p);
    const double ref = brute.distance(q_used);
    const double err = std::abs(std::abs(pr.signed_distance) - ref);
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-9) << label << ": p = " << p.transpose() << " (local " << q_used.transpose()
                         << "), sigma = " << pr.signed_distance << ", brute force " << ref;
    const int s = sign_of(q_used);
    if (s != 0 && ref > 1e-12) {
      ASSERT_EQ(pr.signed_distance > 0 ? 1 : -1, s) << label << ": sign of sigma at " << p.transpose();
    }
    // The reported closest point is a surface point at the reported distance, and the
    // reported parameters map to it.
    ASSERT_NEAR((pr.point - p).norm(), std::abs(pr.signed_distance), 1e-12 * (1.0 + ref)) << label;
    ASSERT_LE((surface.point(pr.params[0], pr.params[1]) - pr.point).norm(), 1e-12 * (1.0 + pr.point.norm()))
        << label << ": point(params) != point at " << p.transpose();
    ASSERT_NEAR(pr.normal.norm(), 1.0, 1e-14) << label;
    ASSERT_NEAR(pr.gradient.norm(), 1.0, 1e-12) << label;
    ASSERT_LE((surface.normal(pr.params[0], pr.params[1]) - pr.normal).norm(), 1e-12) << label;
    const ParamBounds b = surface.paramBounds();
    ASSERT_TRUE(pr.params[0] >= b.s1_min && (b.s1_periodic ? pr.params[0] < b.s1_max : pr.params[0] <= b.s1_max))
        << label << ": s1 = " << pr.params[0];
    ASSERT_TRUE(pr.params[1] >= b.s2_min && pr.params[1] <= b.s2_max) << label << ": s2 = " << pr.params[1];
    // Deterministic: the same point gives a bit-identical answer.
    const Projection again = surface.project(p);
    ASSERT_EQ(again.signed_distance, pr.signed_distance);
    ASSERT_EQ(again.point, pr.point);
  }
  g_worst.closest = std::max(g_worst.closest, worst);
  std::printf("[geometry] %s: %zu points, worst |distance - brute force| = %.3g m\n", label.c_str(),
              local_points.size(), worst);
}

// Random parameters in the bounds, away from the poles by `pole_margin` in s2 and from a
// non-periodic bound by `border_margin` (a patch's border, where its solid's side is near).
inline Vector2d randomParams(const Surface& s, std::mt19937& rng, double pole_margin = 0.0, double border_margin = 0.0) {
  const ParamBounds b = s.paramBounds();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double m1 = b.s1_periodic ? 0.0 : border_margin;
  const double m2 = std::max(pole_margin, b.s2_periodic ? 0.0 : border_margin);
  return Vector2d(b.s1_min + m1 + (b.s1_max - b.s1_min - 2 * m1) * unit(rng),
                  b.s2_min + m2 + (b.s2_max - b.s2_min - 2 * m2) * unit(rng));
}

// Tangents vs FD of point(), N ⟂ tangents, |N| = 1, N ∥ tangent cross product (outward
// orientation agrees), and project(point + t N) recovers the point for |t| < ρ_m / 2.
inline void checkFrames(const Surface& s, std::mt19937& rng, double offset_scale, const std::string& label,
                        double border_margin = 0.0) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int i = 0; i < 400; ++i) {
    const Vector2d st = randomParams(s, rng, 1e-3, border_margin);
    const SurfaceTangents t = s.tangents(st[0], st[1]);
    const Vector3d n = s.normal(st[0], st[1]);
    ASSERT_NEAR(n.norm(), 1.0, 1e-14) << label;
    ASSERT_LE(std::abs(n.dot(t.d_s1)), 1e-12 * (1 + t.d_s1.norm())) << label << " at " << st.transpose();
    ASSERT_LE(std::abs(n.dot(t.d_s2)), 1e-12 * (1 + t.d_s2.norm())) << label << " at " << st.transpose();
    const Vector3d cross = t.d_s1.cross(t.d_s2);
    ASSERT_GT(cross.norm(), 0.0) << label;
    ASSERT_LE((cross.normalized() - n).norm(), 1e-10) << label << ": N is not (g_s1 x g_s2)/|.| at " << st.transpose();
    const double h = 1e-6;
    const ParamBounds b = s.paramBounds();
    const double s2p = std::min(st[1] + h, b.s2_max), s2m = std::max(st[1] - h, b.s2_min);
    const Vector3d fd1 = (s.point(st[0] + h, st[1]) - s.point(st[0] - h, st[1])) / (2 * h);
    const Vector3d fd2 = (s.point(st[0], s2p) - s.point(st[0], s2m)) / (s2p - s2m);
    ASSERT_LE((fd1 - t.d_s1).norm(), 1e-7 * (1 + t.d_s1.norm())) << label;
    ASSERT_LE((fd2 - t.d_s2).norm(), 1e-7 * (1 + t.d_s2.norm())) << label;
    EXPECT_FALSE(s.isPole(st[0], st[1]));

    const double off = offset_scale * uni(rng);
    const Vector3d g = s.point(st[0], st[1]);
    const Projection pr = s.project(g + off * n);
    ASSERT_LE((pr.point - g).norm(), 1e-9) << label << ": offset " << off << " at " << st.transpose();
    ASSERT_NEAR(pr.signed_distance, off, 1e-12) << label;
    ASSERT_LE((pr.normal - n).norm(), 1e-9) << label;
  }
}

// ∇σ against central differences at points where σ is smooth (`smooth` filter).
inline void checkGradients(const Surface& s, const std::vector<Vector3d>& world_points,
                      const std::function<bool(const Vector3d&, const Projection&)>& smooth, const std::string& label) {
  double worst = 0.0;
  int n = 0;
  for (const Vector3d& p : world_points) {
    const Projection pr = s.project(p);
    if (!smooth(p, pr)) continue;
    const double h = 1e-6;
    Vector3d fd;
    for (int k = 0; k < 3; ++k) {
      const Vector3d dp = h * Vector3d::Unit(k);
      fd[k] = (s.signedDistance(p + dp) - s.signedDistance(p - dp)) / (2 * h);
    }
    const Vector3d g = s.signedDistanceGradient(p);
    ASSERT_EQ(g, pr.gradient);
    const double err = (g - fd).lpNorm<Eigen::Infinity>();
    worst = std::max(worst, err);
    ++n;
    ASSERT_LE(err, 1e-6) << label << ": grad sigma at " << p.transpose() << " = " << g.transpose() << ", FD "
                         << fd.transpose();
  }
  EXPECT_GE(n, 200) << label;
  g_worst.fd = std::max(g_worst.fd, worst);
  std::printf("[geometry] %s: %d points, worst |grad sigma - FD| = %.3g\n", label.c_str(), n, worst);
}


}  // namespace surfctl::test
