// BSplineSurface: the closest patch point, the border and σ of the slab behind the patch
// (docs/geometry.md, "B-spline patch"). Everything here is allocation-free.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "surfctl/geometry/bspline_surface.hpp"

namespace surfctl {

namespace {

constexpr int kSeeds = 3;          // grid samples a closest-point search starts from
constexpr int kMaxIterations = 60;

bool atBound(double s) { return s <= 0.0 || s >= 1.0; }

}  // namespace

BSplineSurface::Foot BSplineSurface::descend(const Eigen::Vector3d& p, Eigen::Vector2d s, const bool fixed[2]) const {
  BSplineDerivatives d = evaluate(s.x(), s.y(), 2);
  double f = 0.5 * (d.point - p).squaredNorm();
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::Vector3d r = d.point - p;
    const Eigen::Vector2d grad(d.d1.dot(r), d.d2.dot(r));
    Eigen::Matrix2d jtj;
    jtj << d.d1.dot(d.d1), d.d1.dot(d.d2), d.d1.dot(d.d2), d.d2.dot(d.d2);
    Eigen::Matrix2d hess = jtj;
    hess(0, 0) += d.d11.dot(r);
    hess(0, 1) += d.d12.dot(r);
    hess(1, 0) += d.d12.dot(r);
    hess(1, 1) += d.d22.dot(r);
    // Active set: a fixed coordinate, or one on a bound that the gradient pushes out.
    bool free[2];
    for (int i = 0; i < 2; ++i) {
      const bool pushed_out = (s[i] <= 0.0 && grad[i] > 0.0) || (s[i] >= 1.0 && grad[i] < 0.0);
      free[i] = !fixed[i] && !pushed_out;
    }
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    if (free[0] && free[1]) {
      // Newton where the Hessian is positive definite, Gauss–Newton elsewhere (far from
      // a concave patch the Hessian is indefinite; JᵀJ is positive definite, checked
      // at construction).
      const Eigen::Matrix2d& m = (hess(0, 0) > 0.0 && hess.determinant() > 0.0) ? hess : jtj;
      step = -m.inverse() * grad;
    } else {
      for (int i = 0; i < 2; ++i) {
        if (!free[i]) continue;
        const double h = hess(i, i) > 0.0 ? hess(i, i) : jtj(i, i);
        step[i] = -grad[i] / h;
      }
    }
    if (!free[0] && !free[1]) break;
    // Backtrack until the clamped step does not increase the distance.
    double scale = 1.0;
    Eigen::Vector2d next = s;
    BSplineDerivatives dn;
    double fn = f;
    bool accepted = false;
    for (int k = 0; k < 40; ++k, scale *= 0.5) {
      next = (s + scale * step).cwiseMax(0.0).cwiseMin(1.0);
      for (int i = 0; i < 2; ++i)
        if (fixed[i]) next[i] = s[i];
      dn = evaluate(next.x(), next.y(), 2);
      fn = 0.5 * (dn.point - p).squaredNorm();
      // Near the minimum f changes by less than its rounding (f is quadratic in the
      // parameter error), so a full, short Newton step is taken on trust: it is what
      // gives the foot to full precision rather than to sqrt(machine epsilon).
      if (fn <= f || (k == 0 && step.cwiseAbs().maxCoeff() < 1e-6)) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    const double moved = (next - s).cwiseAbs().maxCoeff();
    s = next;
    d = dn;
    f = fn;
    // Newton converges quadratically: after a step this short the next would be below
    // rounding (|Δs| ~ 1e-24).
    if (moved < 1e-12) break;
  }
  Foot out;
  out.s = s;
  out.on_bound[0] = atBound(s.x());
  out.on_bound[1] = atBound(s.y());
  out.half_sq = f;
  return out;
}

double BSplineSurface::spanBoxDistanceSq(std::size_t span, const Eigen::Vector3d& p, double grow) const {
  const Eigen::Vector3d out =
      (span_lo_[span].array() - grow - p.array()).max(p.array() - span_hi_[span].array() - grow).max(0.0);
  return out.squaredNorm();
}

// The seed samples of span (a, b), each sample in one span (the last span also holds
// s = 1), inserted into the sorted best list of `seeds` entries.
void BSplineSurface::scanSpan(int a, int b, const Eigen::Vector3d& p, double* best_d, int* best_i, int seeds) const {
  const int i_end = a == basis1_.spans() - 1 ? grid_n1_ - 1 : (a + 1) * per_span1_ - 1;
  const int j_end = b == basis2_.spans() - 1 ? grid_n2_ - 1 : (b + 1) * per_span2_ - 1;
  for (int j = b * per_span2_; j <= j_end; ++j) {
    for (int i = a * per_span1_; i <= i_end; ++i) {
      const int k = j * grid_n1_ + i;
      const double dk = (grid_points_[static_cast<std::size_t>(k)] - p).squaredNorm();
      if (!(dk < best_d[seeds - 1])) continue;
      int pos = seeds - 1;
      while (pos > 0 && dk < best_d[pos - 1]) {
        best_d[pos] = best_d[pos - 1];
        best_i[pos] = best_i[pos - 1];
        --pos;
      }
      best_d[pos] = dk;
      best_i[pos] = k;
    }
  }
}

BSplineSurface::Foot BSplineSurface::foot(const Eigen::Vector3d& p) const {
  // The kSeeds nearest grid samples: first those of the nearest span box, then of every
  // span whose box is nearer than the kSeeds-th sample found so far.
  std::array<double, kSeeds> best_d;
  std::array<int, kSeeds> best_i;
  best_d.fill(std::numeric_limits<double>::infinity());
  best_i.fill(0);
  const int spans1 = basis1_.spans();
  const auto span_count = span_lo_.size();
  std::size_t nearest = 0;
  double nearest_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < span_count; ++k) {
    const double d = spanBoxDistanceSq(k, p, 0.0);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = k;
    }
  }
  const int na = static_cast<int>(nearest) % spans1, nb = static_cast<int>(nearest) / spans1;
  scanSpan(na, nb, p, best_d.data(), best_i.data(), kSeeds);
  for (std::size_t k = 0; k < span_count; ++k) {
    if (k == nearest || !(spanBoxDistanceSq(k, p, 0.0) < best_d[kSeeds - 1])) continue;
    scanSpan(static_cast<int>(k) % spans1, static_cast<int>(k) / spans1, p, best_d.data(), best_i.data(), kSeeds);
  }
  const bool none_fixed[2] = {false, false};
  Foot result;
  result.half_sq = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kSeeds; ++k) {
    const int g = best_i[static_cast<std::size_t>(k)];
    if (!std::isfinite(best_d[static_cast<std::size_t>(k)])) break;
    // A seed next to an earlier one (on the grid) starts in the same basin: skip it.
    bool repeat = false;
    for (int e = 0; e < k; ++e) {
      const int o = best_i[static_cast<std::size_t>(e)];
      repeat = repeat || (std::abs(o % grid_n1_ - g % grid_n1_) <= 1 && std::abs(o / grid_n1_ - g / grid_n1_) <= 1);
    }
    if (repeat) continue;
    const Eigen::Vector2d seed(static_cast<double>(g % grid_n1_) / (grid_n1_ - 1),
                               static_cast<double>(g / grid_n1_) / (grid_n2_ - 1));
    const Foot f = descend(p, seed, none_fixed);
    if (f.half_sq < result.half_sq) result = f;
  }
  return result;
}

BorderInsets BSplineSurface::insetsAt(const Eigen::Vector3d& p, const Foot& f, const BSplineDerivatives& d) const {
  const Eigen::Vector3d n = unitNormal(d);
  const Eigen::Vector3d v = p - d.point;
  const Eigen::Vector3d w = v - v.dot(n) * n;  // tangential part: the way past the border
  // ∂s/∂p of the free parameters: H_FF⁻¹ J_Fᵀ (implicit function theorem on Jᵀ(g − p) = 0).
  Eigen::Matrix2d hess;
  hess << d.d1.dot(d.d1) - d.d11.dot(v), d.d1.dot(d.d2) - d.d12.dot(v), d.d1.dot(d.d2) - d.d12.dot(v),
      d.d2.dot(d.d2) - d.d22.dot(v);
  const std::array<Eigen::Vector3d, 2> tangent = {d.d1, d.d2};
  std::array<Eigen::Vector3d, 2> ds;
  if (!f.on_bound[0] && !f.on_bound[1] && std::abs(hess.determinant()) > 0.0) {
    const Eigen::Matrix2d inv = hess.inverse();
    ds[0] = inv(0, 0) * d.d1 + inv(0, 1) * d.d2;
    ds[1] = inv(1, 0) * d.d1 + inv(1, 1) * d.d2;
  } else {
    for (int i = 0; i < 2; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double h = hess(i, i) > 0.0 ? hess(i, i) : tangent[k].squaredNorm();
      ds[k] = f.on_bound[i] ? Eigen::Vector3d::Zero() : Eigen::Vector3d(tangent[k] / h);
    }
  }
  BorderInsets e;
  e.count = 4;
  const std::array<double, 2> speed = {speed1_, speed2_};
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double s = f.s[i];
    const Eigen::Vector3d u = tangent[k].normalized();
    // Edge s_i = 0 is e[2i], edge s_i = 1 is e[2i + 1].
    e.value[2 * k] = s <= 0.0 ? std::min(0.0, w.dot(u)) : speed[k] * s;
    e.gradient[2 * k] = s <= 0.0 ? u : Eigen::Vector3d(speed[k] * ds[k]);
    e.value[2 * k + 1] = s >= 1.0 ? std::min(0.0, -w.dot(u)) : speed[k] * (1.0 - s);
    e.gradient[2 * k + 1] = s >= 1.0 ? Eigen::Vector3d(-u) : Eigen::Vector3d(-speed[k] * ds[k]);
  }
  return e;
}

Projection BSplineSurface::projectPoint(const Eigen::Vector3d& p) const {
  const Foot f = foot(p);
  const BSplineDerivatives d = evaluate(f.s.x(), f.s.y(), 2);
  const Eigen::Vector3d n = unitNormal(d);
  const Eigen::Vector3d v = p - d.point;
  const double t = v.dot(n);
  Projection out;
  out.params = f.s;
  out.normal = n;
  const double T = thickness_;
  if (!f.on_bound[0] && !f.on_bound[1]) {
    if (t >= 0.0) {  // above the patch
      out.signed_distance = t;
      out.gradient = n;
    } else if (t < -T) {  // behind the slab
      out.signed_distance = -T - t;
      out.gradient = -n;
    } else {  // within the slab: the nearest of the patch, the back and the side (ties: the patch)
      out.signed_distance = t;
      out.gradient = n;
      if (-T - t > out.signed_distance) {
        out.signed_distance = -T - t;
        out.gradient = -n;
      }
      const BorderInsets e = insetsAt(p, f, d);
      int k = 0;
      for (int i = 1; i < e.count; ++i)
        if (e.value[static_cast<std::size_t>(i)] < e.value[static_cast<std::size_t>(k)]) k = i;
      const auto kk = static_cast<std::size_t>(k);
      const double side_norm = e.gradient[kk].norm();
      if (-e.value[kk] > out.signed_distance && side_norm > 0.0) {
        out.signed_distance = -e.value[kk];
        out.gradient = -e.gradient[kk] / side_norm;
      }
    }
  } else {
    // The foot is on the border: the distance to its normal segment {x − τN, τ ∈ [0, T]}.
    const Eigen::Vector3d w = v - t * n;
    const double above = std::max(0.0, t), below = std::max(0.0, -T - t);
    const Eigen::Vector3d diff = w + (above - below) * n;
    out.signed_distance = diff.norm();
    out.gradient = out.signed_distance > 0.0 ? Eigen::Vector3d(diff / out.signed_distance) : n;
  }
  out.point = p - out.signed_distance * out.gradient;
  return out;
}

BorderInsets BSplineSurface::borderInsetsAt(const Eigen::Vector3d& p) const {
  const Foot f = foot(p);
  return insetsAt(p, f, evaluate(f.s.x(), f.s.y(), 2));
}

double BSplineSurface::distanceToBorderAt(const Eigen::Vector3d& p) const {
  // Each edge curve from its nearest seed sample, by the same projected Newton with the
  // edge's parameter held.
  double best = std::numeric_limits<double>::infinity();
  for (int edge = 0; edge < 4; ++edge) {
    const int axis = edge / 2;  // the parameter held: s1 (edges 0, 1) or s2 (edges 2, 3)
    const double held = (edge % 2 == 0) ? 0.0 : 1.0;
    const int n_along = axis == 0 ? grid_n2_ : grid_n1_;
    int best_k = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n_along; ++k) {
      const int i = axis == 0 ? (held > 0.0 ? grid_n1_ - 1 : 0) : k;
      const int j = axis == 0 ? k : (held > 0.0 ? grid_n2_ - 1 : 0);
      const double dk = (grid_points_[static_cast<std::size_t>(j * grid_n1_ + i)] - p).squaredNorm();
      if (dk < best_d) {
        best_d = dk;
        best_k = k;
      }
    }
    const double along = static_cast<double>(best_k) / (n_along - 1);
    const Eigen::Vector2d seed = axis == 0 ? Eigen::Vector2d(held, along) : Eigen::Vector2d(along, held);
    const bool fixed[2] = {axis == 0, axis == 1};
    best = std::min(best, std::sqrt(2.0 * descend(p, seed, fixed).half_sq));
  }
  return best;
}

double BSplineSurface::signedDistanceLowerBound(const Eigen::Vector3d& p) const {
  // Each span's patch lies in its box, the slab within T of the patch: the nearest box
  // grown by T bounds σ from below outside; within the slab σ >= −T/2.
  double d2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < span_lo_.size(); ++k) d2 = std::min(d2, spanBoxDistanceSq(k, p, thickness_));
  return d2 > 0.0 ? std::sqrt(d2) : -0.5 * thickness_;
}

}  // namespace surfctl
