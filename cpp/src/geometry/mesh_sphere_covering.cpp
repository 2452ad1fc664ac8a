#include "surfctl/geometry/mesh_sphere_covering.hpp"
#include "surfctl/model/format.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

namespace surfctl {
namespace {

constexpr int kMaxSlabs = 64;
constexpr double kRadiusSlack = 1e-9;  // m: rounding of the transforms applied afterwards
constexpr double kPi = 3.14159265358979323846;

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Signed solid angle of the triangle seen from p (Van Oosterom & Strackee), for the winding number.
double solidAngle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double num = x.dot(y.cross(z));
  const double den = lx * ly * lz + x.dot(y) * lz + x.dot(z) * ly + y.dot(z) * lx;
  return 2.0 * std::atan2(num, den);
}

// Every undirected edge (by vertex position, so that split vertices count as one) used by
// exactly two triangles.
bool isClosed(const TriangleMesh& mesh) {
  std::map<std::array<double, 3>, int> id;
  std::vector<int> weld(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    weld[i] = id.emplace(std::array<double, 3>{v.x(), v.y(), v.z()}, static_cast<int>(id.size())).first->second;
  }
  std::map<std::pair<int, int>, int> edges;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const int a = weld[t[e]], b = weld[t[(e + 1) % 3]];
      if (a == b) return false;  // a degenerate triangle: no consistent solid
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  return std::all_of(edges.begin(), edges.end(), [](const auto& kv) { return kv.second == 2; });
}

struct Corner {
  Eigen::Vector3d p;
  double t;  // coordinate along the slab axis
};

// Sutherland–Hodgman against one bound: keeps t >= bound (keep_above) or t <= bound.
std::vector<Corner> clip(const std::vector<Corner>& poly, double bound, bool keep_above) {
  std::vector<Corner> out;
  const auto inside = [&](const Corner& c) { return keep_above ? c.t >= bound : c.t <= bound; };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Corner& a = poly[i];
    const Corner& b = poly[(i + 1) % poly.size()];
    if (inside(a)) out.push_back(a);
    if (inside(a) != inside(b)) {
      const double f = (bound - a.t) / (b.t - a.t);
      out.push_back({a.p + f * (b.p - a.p), bound});
    }
  }
  return out;
}

// A sphere containing every point: Bădoiu–Clarkson steps from the box centre, keeping the
// centre whose farthest point is nearest; the radius is that farthest distance.
void boundingSphere(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d& center, double& radius) {
  Eigen::Vector3d lo = pts.front(), hi = pts.front();
  for (const Eigen::Vector3d& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3d c = 0.5 * (lo + hi);
  radius = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 64; ++it) {
    std::size_t far = 0;
    double d2 = -1.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double q = (pts[i] - c).squaredNorm();
      if (q > d2) {
        d2 = q;
        far = i;
      }
    }
    if (std::sqrt(d2) < radius) {
      radius = std::sqrt(d2);
      center = c;
    }
    c += (pts[far] - c) / (it + 2.0);
  }
}

}  // namespace

double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  if (ab.cross(ac).squaredNorm() <= 1e-30 * std::max(ab.squaredNorm(), ac.squaredNorm()) * ac.squaredNorm()) {
    return std::min({pointSegmentDistance(p, a, b), pointSegmentDistance(p, b, c), pointSegmentDistance(p, a, c)});
  }
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (a + (d1 / (d1 - d3)) * ab - p).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (a + (d2 / (d2 - d6)) * ac - p).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b) - p).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (a + ab * (vb * denom) + ac * (vc * denom) - p).norm();
}

MeshCovering coverMesh(const TriangleMesh& mesh, double spacing_ratio) {
  if (!std::isfinite(spacing_ratio) || spacing_ratio <= 0.0) {
    throw std::invalid_argument("coverMesh: spacing_ratio = " + formatNumber(spacing_ratio) +
                                ", expected a finite value > 0");
  }
  if (mesh.triangles.empty()) throw std::invalid_argument("the mesh has no triangles");
  const auto& V = mesh.vertices;
  // Principal axes of the vertex cloud; axis 0 the longest.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : V) mean += v;
  mean /= static_cast<double>(V.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& v : V) cov += (v - mean) * (v - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d axis = eig.eigenvectors().col(2);
  std::vector<double> t(V.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < V.size(); ++i) {
    const Eigen::Vector3d q = eig.eigenvectors().transpose() * (V[i] - mean);
    t[i] = V[i].dot(axis);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d extent = hi - lo;
  const double length = extent[2];
  const double section = 0.5 * std::hypot(extent[0], extent[1]);
  int n = 1;
  if (length > 0.0) {
    n = section > 0.0 ? static_cast<int>(std::ceil(std::min(length / (spacing_ratio * section), 1.0 * kMaxSlabs) - 1e-12))
                      : kMaxSlabs;
  }
  n = std::clamp(n, 1, kMaxSlabs);
  const double t_min = *std::min_element(t.begin(), t.end());
  const double t_max = *std::max_element(t.begin(), t.end());
  std::vector<double> bound(n + 1);
  for (int k = 0; k < n; ++k) bound[k] = t_min + (t_max - t_min) * k / n;
  bound[n] = t_max;
  const auto slabOf = [&](double value) {
    const auto it = std::upper_bound(bound.begin() + 1, bound.end() - 1, value);
    return static_cast<int>(it - bound.begin()) - 1;
  };

  std::vector<std::vector<Eigen::Vector3d>> points(n);
  for (std::size_t i = 0; i < V.size(); ++i) points[slabOf(t[i])].push_back(V[i]);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const std::vector<Corner> corners{{V[tri[0]], t[tri[0]]}, {V[tri[1]], t[tri[1]]}, {V[tri[2]], t[tri[2]]}};
    const double a = std::min({corners[0].t, corners[1].t, corners[2].t});
    const double b = std::max({corners[0].t, corners[1].t, corners[2].t});
    const int k0 = std::max(0, slabOf(a) - 1), k1 = std::min(n - 1, slabOf(b) + 1);
    for (int k = k0; k <= k1; ++k) {
      if (b < bound[k] || a > bound[k + 1]) continue;
      for (const Corner& c : clip(clip(corners, bound[k], true), bound[k + 1], false)) points[k].push_back(c.p);
    }
  }

  MeshCovering out;
  out.closed = isClosed(mesh);
  out.triangles = static_cast<int>(mesh.triangles.size());
  out.vertices = static_cast<int>(V.size());
  for (int k = 0; k < n; ++k) {
    if (points[k].empty()) continue;  // a gap between disconnected parts
    Eigen::Vector3d c;
    double r = 0.0;
    boundingSphere(points[k], c, r);
    r += kRadiusSlack;
    double d = std::numeric_limits<double>::infinity();
    double winding = 0.0;
    for (const Eigen::Vector3i& tri : mesh.triangles) {
      d = std::min(d, pointTriangleDistance(c, V[tri[0]], V[tri[1]], V[tri[2]]));
      if (out.closed) winding += solidAngle(c, V[tri[0]], V[tri[1]], V[tri[2]]);
    }
    const bool inside = out.closed && std::abs(winding) > 2.0 * kPi;  // |winding number| > 1/2
    out.overshoot = std::max(out.overshoot, inside ? r - d : r + d);
    out.centers.push_back(c);
    out.radii.push_back(r);
  }
  return out;
}

}  // namespace surfctl
