#include "surfctl/geometry/normal_reach.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "surfctl/model/format.hpp"

namespace surfctl {

namespace {

// The closest point the projection returns may differ from the true one by its own
// convergence tolerance; a foot that moved by more than this is another point.
constexpr double kSameFoot = 1e-6;

void checkOptions(const NormalReachOptions& o) {
  const auto positive = [](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string("NormalReachOptions: ") + field + " = " + formatNumber(v) +
                                  ", expected a finite value > 0");
    }
  };
  positive("cap", o.cap);
  positive("tolerance", o.tolerance);
  positive("sample_step", o.sample_step);
  positive("foot_spacing", o.foot_spacing);
}

// The foot is still the unique closest point of foot − t N: the projection finds no point
// nearer than t, and the point it finds is the foot itself (a tie on the medial axis, or a
// degenerate minimum at the focal point, returns another point or the same distance from a
// moved foot; either ends the interval, on the safe side).
bool footHolds(const Surface& surface, const Eigen::Vector3d& foot, const Eigen::Vector3d& normal, double t) {
  const Projection pr = surface.project(foot - t * normal);
  const double distance = -pr.signed_distance;
  return distance >= t * (1.0 - 1e-12) - 1e-12 && (pr.point - foot).norm() <= kSameFoot;
}

// The end of [0, reach) within [lo, hi], footHolds(lo) true: bisection to `tolerance`.
double bisectReach(const Surface& surface, const Eigen::Vector3d& foot, const Eigen::Vector3d& normal, double lo,
                   double hi, double tolerance) {
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    if (footHolds(surface, foot, normal, mid)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// The reach of the surface point `foot` (normal `normal`) if it is below `bound`, else bound.
double reachBelow(const Surface& surface, const Eigen::Vector3d& foot, const Eigen::Vector3d& normal, double bound,
                  double tolerance) {
  if (footHolds(surface, foot, normal, bound)) return bound;
  return bisectReach(surface, foot, normal, 0.0, bound, tolerance);
}

}  // namespace

double normalReach(const Surface& surface, const Eigen::Vector3d& p, const NormalReachOptions& options) {
  checkOptions(options);
  const Projection pr = surface.project(p);
  return reachBelow(surface, pr.point, pr.normal, options.cap, options.tolerance);
}

double workRegionReach(const Surface& surface, const std::vector<Eigen::Vector3d>& points, double radius,
                       const NormalReachOptions& options) {
  checkOptions(options);
  if (!(std::isfinite(radius) && radius >= 0.0)) {
    throw std::invalid_argument("workRegionReach: radius = " + formatNumber(radius) + ", expected a finite value >= 0");
  }
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("workRegionReach: points: a point is not finite");
  }
  double reach = options.cap;
  const double h = options.sample_step;
  // The disc of a centre foot, widened by how far the feet it stands for lie from it.
  const auto sampleDisc = [&](const Eigen::Vector3d& centre, double disc_radius) {
    const Projection c = surface.project(centre);
    const Eigen::Vector3d& n = c.normal;
    const Eigen::Vector3d t1 = n.unitOrthogonal();
    const Eigen::Vector3d t2 = n.cross(t1);
    reach = reachBelow(surface, c.point, n, reach, options.tolerance);
    const int rings = static_cast<int>(std::ceil(disc_radius / h));
    for (int k = 1; k <= rings; ++k) {
      const double ring = std::min(k * h, disc_radius);
      const int count = std::max(6, static_cast<int>(std::ceil(2.0 * M_PI * ring / h)));
      // The outer ring's polygon circumscribes the disc, so the samples reach at least its radius.
      const double rho = k == rings ? ring / std::cos(M_PI / count) : ring;
      for (int j = 0; j < count; ++j) {
        const double angle = 2.0 * M_PI * j / count;
        const Projection q = surface.project(c.point + rho * (std::cos(angle) * t1 + std::sin(angle) * t2));
        reach = reachBelow(surface, q.point, q.normal, reach, options.tolerance);
      }
    }
  };
  // The feet along the polyline, a chord longer than foot_spacing filled in between its ends.
  std::vector<Eigen::Vector3d> feet;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) {
      const Eigen::Vector3d& a = points[i - 1];
      const double chord = (points[i] - a).norm();
      const int pieces = static_cast<int>(std::ceil(chord / options.foot_spacing));
      for (int k = 1; k < pieces; ++k) feet.push_back(surface.project(a + (points[i] - a) * (double(k) / pieces)).point);
    }
    feet.push_back(surface.project(points[i]).point);
  }
  std::size_t i = 0;
  while (i < feet.size()) {
    // The feet that follow, up to foot_spacing away, share this disc, widened to cover them.
    double widen = 0.0;
    std::size_t j = i + 1;
    for (; j < feet.size(); ++j) {
      const double d = (feet[j] - feet[i]).norm();
      if (d > options.foot_spacing) break;
      widen = std::max(widen, d);
    }
    sampleDisc(feet[i], radius + widen);
    i = j;
  }
  return reach;
}

}  // namespace surfctl
