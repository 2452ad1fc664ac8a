#include "surfctl/geometry/ellipsoid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surfctl {

namespace {

// The closest point x of y on Σ (xₖ/eₖ)² = 1 satisfies the Lagrange conditions
// xₖ − yₖ + λ xₖ/eₖ² = 0, i.e. xₖ = eₖ² yₖ / (eₖ² + λ). With the axes sorted
// e₀ ≥ e₁ ≥ … ≥ e_last and y in the first orthant, the multiplier of the closest point
// satisfies λ > −e_last². We solve for the shifted multiplier μ = λ + e_last² > 0, not
// for λ: near the medial disk μ is tiny (x_last = e_last² y_last/μ), and only a
// variable that is itself tiny there can be bisected to full relative precision.
//
// With aₖ = eₖ yₖ and dₖ = eₖ² − e_last² the constraint becomes
//   S(μ) = Σₖ (aₖ / (μ + dₖ))² = 1.
// S is strictly decreasing on μ > 0, S(a_last) ≥ 1 (the last term alone is 1) and
// S(‖a‖) ≤ 1 (every term is at most aₖ²/‖a‖²), so [a_last, ‖a‖] brackets the one root.
// Eberly bisects that bracket. We keep his bracket and therefore his guarantee, but
// step with Newton on Φ(μ) = 1 − S(μ)^(−1/2), which is exactly linear when one term
// dominates (S ≈ a²/μ² near the pole μ → 0 and far away), so it typically converges
// in about five evaluations instead of sixty. A bisection step replaces any Newton step
// that leaves the bracket or does not at least halve the previous step.
template <int N>
void multiplierEquation(const double (&a)[N], const double (&d)[N], double mu, double& phi, double& dphi) {
  double S = 0.0, dS = 0.0;
  for (int k = 0; k < N; ++k) {
    const double inv = 1.0 / (mu + d[k]);
    const double r = a[k] * inv;
    S += r * r;
    dS -= 2.0 * r * r * inv;
  }
  const double inv_sqrt = 1.0 / std::sqrt(S);
  phi = 1.0 - inv_sqrt;
  dphi = 0.5 * inv_sqrt * inv_sqrt * inv_sqrt * dS;  // < 0
}

// Requires a[N-1] > 0, d[N-1] = 0, every a and d ≥ 0.
template <int N>
double solveShiftedMultiplier(const double (&a)[N], const double (&d)[N]) {
  double lo = a[N - 1];
  // ‖a‖, scaled by the largest entry so that squaring cannot overflow.
  double a_max = 0.0;
  for (int k = 0; k < N; ++k) a_max = std::max(a_max, a[k]);
  double sum_sq = 0.0;
  for (int k = 0; k < N; ++k) sum_sq += (a[k] / a_max) * (a[k] / a_max);
  double hi = a_max * std::sqrt(sum_sq);
  if (!(hi > lo)) return lo;  // every other aₖ is 0: S(a_last) = 1 exactly
  double mu = lo;
  double previous_step = hi - lo;
  // Each pass shrinks the bracket by bisection (geometric while it spans orders of
  // magnitude) or takes a Newton step at most half the previous one, so the loop
  // reaches machine precision long before the cap, which is only a backstop.
  for (int iteration = 0; iteration < 256; ++iteration) {
    double phi, dphi;
    multiplierEquation(a, d, mu, phi, dphi);
    if (phi == 0.0) return mu;
    if (phi > 0.0) {
      lo = mu;
    } else {
      hi = mu;
    }
    double next = mu - phi / dphi;
    const bool newton_ok = next > lo && next < hi && std::abs(next - mu) <= 0.5 * previous_step;
    if (!newton_ok) next = hi > 16.0 * lo ? std::sqrt(lo) * std::sqrt(hi) : lo + 0.5 * (hi - lo);
    const double step = std::abs(next - mu);
    if (!(next > lo && next < hi) || step <= 2.0 * std::numeric_limits<double>::epsilon() * mu) {
      return newton_ok ? next : mu;
    }
    previous_step = step;
    mu = next;
  }
  return mu;
}

// A coordinate below kNegligible·(its semi-axis) is treated as lying on the plane of
// symmetry. The multiplier near that plane is ~ e·y, and for subnormal y its inverse
// overflows; the distance is 1-Lipschitz in y, so snapping moves it by at most that
// coordinate (≤ 1e-18 semi-axes), far below anything measurable.
constexpr double kNegligible = 1e-18;

// Closest point of (y0, y1) ≥ 0 on the ellipse with semi-axes e0 ≥ e1 > 0.
void closestOnEllipse(double e0, double e1, double y0, double y1, double& x0, double& x1) {
  const double d0 = (e0 - e1) * (e0 + e1);
  if (y1 > kNegligible * e1) {
    const double a[2] = {e0 * y0, e1 * y1};
    const double d[2] = {d0, 0.0};
    const double mu = solveShiftedMultiplier(a, d);
    x0 = e0 * (a[0] / (mu + d0));
    x1 = e1 * (a[1] / mu);
    return;
  }
  // On the major axis. Inside the evolute's cusp (e0 y0 < e0² − e1²) the multiplier
  // sits at its bound λ = −e1² and the closest point leaves the axis; we take the one
  // with x1 > 0. Elsewhere the vertex (e0, 0) is closest.
  if (d0 > 0.0 && e0 * y0 < d0) {
    const double u = e0 * y0 / d0;
    x0 = e0 * u;
    x1 = e1 * std::sqrt(std::max(0.0, 1.0 - u * u));
  } else {
    x0 = e0;
    x1 = 0.0;
  }
}

// Closest point of y ≥ 0 on the ellipsoid with semi-axes e0 ≥ e1 ≥ e2 > 0;
// d[k] = eₖ² − e2².
void closestOnEllipsoid(const double (&e)[3], const double (&d)[3], const double (&y)[3], double (&x)[3]) {
  if (y[2] > kNegligible * e[2]) {
    // Zero y0 or y1 need no special case here: their terms vanish from G and the
    // formula gives xₖ = 0, which symmetry demands.
    const double a[3] = {e[0] * y[0], e[1] * y[1], e[2] * y[2]};
    const double mu = solveShiftedMultiplier(a, d);
    for (int k = 0; k < 3; ++k) x[k] = e[k] * (a[k] / (mu + d[k]));
    return;
  }
  // y in the plane of the two longest axes. Inside the region bounded by the evolute
  // (the medial disk and its neighbourhood) λ = −e2² and the closest point leaves the
  // plane: two mirror solutions, we return the one with x2 > 0. With e1 = e2 the
  // ellipsoid is a spheroid about axis 0 and the in-plane solution below is exact.
  if (d[1] > 0.0 && e[0] * y[0] < d[0] && e[1] * y[1] < d[1]) {
    const double u0 = e[0] * y[0] / d[0];
    const double u1 = e[1] * y[1] / d[1];
    const double s = u0 * u0 + u1 * u1;
    if (s < 1.0) {
      x[0] = e[0] * u0;
      x[1] = e[1] * u1;
      x[2] = e[2] * std::sqrt(1.0 - s);
      return;
    }
  }
  x[2] = 0.0;
  closestOnEllipse(e[0], e[1], y[0], y[1], x[0], x[1]);
}

}  // namespace

Ellipsoid::Ellipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes,
                     const Eigen::Matrix3d& rotation)
    : center_(center), semi_axes_(semi_axes), rotation_(rotation) {
  detail::requireFinite("Ellipsoid", "center", center);
  detail::requirePositive("Ellipsoid", "semi_axes", semi_axes);
  detail::requireRotation("Ellipsoid", "rotation", rotation);
  order_[0] = 0;
  order_[1] = 1;
  order_[2] = 2;
  // Stable, so equal axes keep their order: the tie-break documented in the header.
  std::stable_sort(order_, order_ + 3, [&](int i, int j) { return semi_axes_[i] > semi_axes_[j]; });
  for (int k = 0; k < 3; ++k) sorted_[k] = semi_axes_[order_[k]];
  for (int k = 0; k < 3; ++k) gap_sq_[k] = (sorted_[k] - sorted_[2]) * (sorted_[k] + sorted_[2]);
}

double Ellipsoid::implicitValue(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = rotation_.transpose() * (p - center_);
  return q.cwiseQuotient(semi_axes_).squaredNorm() - 1.0;
}

// For the implicit F(x) = Σ xᵢ²/aᵢ² − 1 the normal curvature in a unit tangent
// direction v is κ(v) = vᵀ∇²F v / ‖∇F‖ = (Σ vᵢ²/aᵢ²) / ‖(xᵢ/aᵢ²)‖. With a ≥ b ≥ c₃ the
// numerator is at most 1/c₃², and with w = (xᵢ/aᵢ) (a unit vector on the surface) the
// denominator ‖(wᵢ/aᵢ)‖ is at least 1/a. So κ ≤ a/c₃², with equality at the vertex
// x = (±a, 0, 0) in the direction v = e₃ (the ellipse of semi-axes a, c₃ through the
// longest and shortest axes). Hence ρ_m = c₃²/a; for a sphere it is the radius.
double Ellipsoid::minRadiusOfCurvature() const { return sorted_[2] * sorted_[2] / sorted_[0]; }

ParamBounds Ellipsoid::paramBounds() const {
  return detail::longitudeLatitudeBounds();
}

std::unique_ptr<Surface> Ellipsoid::clone() const { return std::make_unique<Ellipsoid>(*this); }

Eigen::Vector3d Ellipsoid::pointAt(double s1, double s2) const {
  const double c1 = std::cos(s1), n1 = std::sin(s1), c2 = std::cos(s2), n2 = std::sin(s2);
  const Eigen::Vector3d local(semi_axes_[0] * c2 * c1, semi_axes_[1] * c2 * n1, semi_axes_[2] * n2);
  return center_ + rotation_ * local;
}

SurfaceTangents Ellipsoid::tangentsAt(double s1, double s2) const {
  const double c1 = std::cos(s1), n1 = std::sin(s1), c2 = std::cos(s2), n2 = std::sin(s2);
  SurfaceTangents t;
  t.d_s1 = rotation_ * Eigen::Vector3d(-semi_axes_[0] * c2 * n1, semi_axes_[1] * c2 * c1, 0.0);
  t.d_s2 = rotation_ * Eigen::Vector3d(-semi_axes_[0] * n2 * c1, -semi_axes_[1] * n2 * n1, semi_axes_[2] * c2);
  return t;
}

Eigen::Vector3d Ellipsoid::normalAt(double s1, double s2) const {
  // ∇F at g(s1, s2), up to a positive factor; ∂g/∂s1 × ∂g/∂s2 equals it times
  // abc·cos s2, which vanishes at the poles while this does not.
  const double c1 = std::cos(s1), n1 = std::sin(s1), c2 = std::cos(s2), n2 = std::sin(s2);
  const Eigen::Vector3d grad(c2 * c1 / semi_axes_[0], c2 * n1 / semi_axes_[1], n2 / semi_axes_[2]);
  return rotation_ * grad.normalized();
}

bool Ellipsoid::poleAt(double, double s2) const { return std::abs(s2) >= M_PI / 2.0 - kPoleTolerance; }

Ellipsoid::Closest Ellipsoid::closest(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = rotation_.transpose() * (p - center_);
  Closest c;
  Eigen::Vector3d& x_local = c.x_local;

  // Reflect into the first octant with the axes sorted; mirror back afterwards.
  // A zero coordinate maps to the positive side, which fixes the tie-breaks.
  double y[3], x[3];
  for (int k = 0; k < 3; ++k) y[k] = std::abs(q[order_[k]]);
  closestOnEllipsoid(sorted_, gap_sq_, y, x);

  double diff[3];
  double diff_max = 0.0;
  for (int k = 0; k < 3; ++k) {
    const int i = order_[k];
    x_local[i] = q[i] < 0.0 ? -x[k] : x[k];
    diff[k] = y[k] - x[k];
    diff_max = std::max(diff_max, std::abs(diff[k]));
  }
  double dist = 0.0;
  if (diff_max > 0.0) {
    // Scaled, so that neither 1e200 m nor 1e-200 m over- or underflows when squared.
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) sum += (diff[k] / diff_max) * (diff[k] / diff_max);
    dist = diff_max * std::sqrt(sum);
  }
  const bool inside = q.cwiseQuotient(semi_axes_).squaredNorm() < 1.0;
  c.scaled = x_local.cwiseQuotient(semi_axes_);
  c.distance.signed_distance = inside ? -dist : dist;
  c.distance.gradient = rotation_ * c.scaled.cwiseQuotient(semi_axes_).normalized();
  return c;
}

Projection Ellipsoid::projectPoint(const Eigen::Vector3d& p) const {
  const Closest c = closest(p);
  const Eigen::Vector3d& scaled = c.scaled;  // (cos s2 cos s1, cos s2 sin s1, sin s2)
  const double rho = std::sqrt(scaled[0] * scaled[0] + scaled[1] * scaled[1]);  // ≤ 1: no overflow

  Projection out;
  out.params[0] = rho > 0.0 ? detail::wrapAngle(std::atan2(scaled[1], scaled[0])) : 0.0;
  out.params[1] = std::atan2(scaled[2], rho);
  out.point = center_ + rotation_ * c.x_local;
  out.normal = c.distance.gradient;
  out.signed_distance = c.distance.signed_distance;
  out.gradient = out.normal;
  return out;
}

// projectPoint() without the parameters' two atan2 (a third of its cost).
SurfaceDistance Ellipsoid::distanceAt(const Eigen::Vector3d& p) const { return closest(p).distance; }

double Ellipsoid::signedDistanceLowerBound(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d local = rotation_.transpose() * (p - center_);
  const double rho = local.cwiseQuotient(semi_axes_).norm();
  if (!(rho >= 1.0)) return -std::numeric_limits<double>::infinity();
  return std::max((rho - 1.0) * semi_axes_.minCoeff(), local.norm() - semi_axes_.maxCoeff());
}

}  // namespace surfctl
