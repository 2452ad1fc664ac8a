#include "surfctl/reference/surface_route.hpp"
#include "surfctl/model/format.hpp"
#include "surfctl/reference/path_border.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>
#include <stdexcept>

namespace surfctl {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The uniform grid over the parameter bounds, with each node's tip centre and clearance
/// computed once.
struct Grid {
  const Scene& scene;
  const BeltZone& belt;
  ParamBounds bounds;
  double h = 0.0;
  int n1 = 0, n2 = 0;  // intervals
  const SurfaceRouteOptions& options;
  std::vector<Eigen::Vector3d> tip;
  std::vector<PointClearance> clear;
  std::vector<double> weight;  // the cost factor 1 + w (1 − c_O/d_O)² at each node

  Grid(const Scene& sc, const BeltZone& b, const SurfaceRouteOptions& o)
      : scene(sc), belt(b), bounds(b.surface().paramBounds()), options(o) {
    const int cells = o.cells;
    const double r1 = bounds.s1_max - bounds.s1_min, r2 = bounds.s2_max - bounds.s2_min;
    h = std::max(r1, r2) / cells;
    n1 = std::max(1, static_cast<int>(std::ceil(r1 / h - 1e-9)));
    n2 = std::max(1, static_cast<int>(std::ceil(r2 / h - 1e-9)));
    const int count = (n1 + 1) * (n2 + 1);
    tip.resize(count);
    clear.resize(count);
    weight.resize(count);
    for (int i = 0; i <= n1; ++i) {
      for (int j = 0; j <= n2; ++j) {
        const Eigen::Vector2d s = at(i, j);
        const int k = index(i, j);
        tip[k] = b.tipCenterAt(s.x(), s.y(), b.delta());
        clear[k] = clearanceAt(s, tip[k]);
        weight[k] = costFactor(tip[k]);
      }
    }
  }
  /// tipClearanceAt, and the keep-outs as regions (x the tip centre at s).
  PointClearance clearanceAt(const Eigen::Vector2d& s, const Eigen::Vector3d& x) const {
    PointClearance c = tipClearanceAt(scene, belt, s);
    for (const RouteKeepOut& k : options.keep_outs) {
      const double d = (x - k.center).norm() - k.radius;
      if (d < c.clearance) c = {d, k.what};
    }
    return c;
  }
  PointClearance clearanceAt(const Eigen::Vector2d& s) const {
    return clearanceAt(s, belt.tipCenterAt(s.x(), s.y(), belt.delta()));
  }
  double costFactor(const Eigen::Vector3d& x) const {
    if (!(options.obstacle_standoff > 0.0)) return 1.0;
    double c = kInf;
    for (const EllipsoidObstacle& o : scene.obstacles) c = std::min(c, o.clearance(x, scene.tip_radius).value);
    const double shortfall = std::max(0.0, 1.0 - c / options.obstacle_standoff);
    return 1.0 + options.standoff_weight * shortfall * shortfall;
  }
  /// The cost of the straight segment a → b: chords times the cost factor (or 1), sampled at h/4.
  double segmentCost(const Eigen::Vector2d& a, const Eigen::Vector2d& b, bool weighted = true) const {
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * h))));
    double cost = 0.0;
    Eigen::Vector3d prev = belt.tipCenterAt(a.x(), a.y(), belt.delta());
    for (int k = 1; k <= samples; ++k) {
      const Eigen::Vector2d s = a + (b - a) * (static_cast<double>(k) / samples);
      const Eigen::Vector3d x = belt.tipCenterAt(s.x(), s.y(), belt.delta());
      cost += (x - prev).norm() * (weighted ? costFactor(0.5 * (x + prev)) : 1.0);
      prev = x;
    }
    return cost;
  }
  int index(int i, int j) const { return i * (n2 + 1) + j; }
  Eigen::Vector2d at(int i, int j) const {
    return {std::min(bounds.s1_min + i * h, bounds.s1_max), std::min(bounds.s2_min + j * h, bounds.s2_max)};
  }
  Eigen::Vector2d at(int k) const { return at(k / (n2 + 1), k % (n2 + 1)); }
  bool inside(const Eigen::Vector2d& s) const {
    return s.x() >= bounds.s1_min && s.x() <= bounds.s1_max && s.y() >= bounds.s2_min && s.y() <= bounds.s2_max;
  }
  /// The straight segment a → b in (s1, s2) keeps `margin`, sampled at h/4.
  bool segmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double margin) const {
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * h))));
    for (int k = 0; k <= samples; ++k) {
      const Eigen::Vector2d s = a + (b - a) * (static_cast<double>(k) / samples);
      if (!inside(s) || clearanceAt(s).clearance < margin) return false;
    }
    return true;
  }
};

/// The nodes of the cell around s (and its neighbours) that a free straight segment joins to s.
std::vector<int> attach(const Grid& g, const Eigen::Vector2d& s, double node_margin, double margin) {
  std::vector<int> out;
  const int i0 = static_cast<int>(std::floor((s.x() - g.bounds.s1_min) / g.h));
  const int j0 = static_cast<int>(std::floor((s.y() - g.bounds.s2_min) / g.h));
  for (int i = i0 - 1; i <= i0 + 2; ++i) {
    for (int j = j0 - 1; j <= j0 + 2; ++j) {
      if (i < 0 || j < 0 || i > g.n1 || j > g.n2) continue;
      const int k = g.index(i, j);
      if (g.clear[k].clearance >= node_margin && g.segmentFree(s, g.at(i, j), margin)) out.push_back(k);
    }
  }
  return out;
}

/// A spline through `points`, or null when its curve leaves the bounds, the border margin, or
/// comes closer than the margin to a region or obstacle (`why` says which).
std::shared_ptr<const SplinePath> smoothed(const Grid& g, const std::vector<Eigen::Vector2d>& points,
                                           const SurfaceRouteOptions& o, SurfaceRoute& route, std::string& why) {
  auto spline = std::make_shared<const SplinePath>(points);
  double worst = kInf, length = 0.0;
  std::string what = "none";
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  for (int k = 0; k <= o.check_samples; ++k) {
    const double u = static_cast<double>(k) / o.check_samples;
    const Eigen::Vector2d s = spline->params(u);
    if (!g.inside(s)) {
      why = "the smoothed curve leaves the parameter bounds at u = " + formatNumber(u);
      return nullptr;
    }
    const Eigen::Vector3d x = g.belt.tipCenterAt(s.x(), s.y(), g.belt.delta());
    const PointClearance c = g.clearanceAt(s, x);
    if (c.clearance < worst) worst = c.clearance, what = c.what;
    if (k > 0) length += (x - prev).norm();
    prev = x;
  }
  if (worst < o.clearance_margin) {
    why = "the smoothed curve comes within " + formatNumber(worst) + " m of " + what;
    return nullptr;
  }
  route.min_clearance = worst;
  route.min_clearance_what = what;
  route.length = length;
  return spline;
}

}  // namespace

PointClearance tipClearanceAt(const Scene& scene, const BeltZone& belt, const Eigen::Vector2d& s) {
  PointClearance out{kInf, "none"};
  if (!belt.borderProblem(belt.surface().point(s.x(), s.y())).empty()) return {-kInf, "the border"};
  const Eigen::Vector3d x = belt.tipCenterAt(s.x(), s.y(), belt.delta());
  for (std::size_t r = 0; r < scene.regions.size(); ++r) {
    const double c = scene.regions[r].clearance(x, scene.tip_radius).value;
    if (c < out.clearance) out = {c, "region " + std::to_string(r)};
  }
  for (std::size_t o = 0; o < scene.obstacles.size(); ++o) {
    const double c = scene.obstacles[o].clearance(x, scene.tip_radius).value;
    if (c < out.clearance) out = {c, "obstacle " + std::to_string(o)};
  }
  return out;
}

SurfaceRoute planSurfaceRoute(const Scene& scene, const BeltZone& belt, const Eigen::Vector2d& from,
                              const Eigen::Vector2d& to, const SurfaceRouteOptions& o) {
  if (!from.allFinite()) throw std::invalid_argument("planSurfaceRoute: from = " + formatVector(from) + " is not finite");
  if (!to.allFinite()) throw std::invalid_argument("planSurfaceRoute: to = " + formatVector(to) + " is not finite");
  if (!(o.clearance_margin >= 0.0) || !std::isfinite(o.clearance_margin)) {
    throw std::invalid_argument("planSurfaceRoute: clearance_margin = " + formatNumber(o.clearance_margin) +
                                ", expected a finite value >= 0");
  }
  if (!(o.inflation >= 0.0) || !std::isfinite(o.inflation)) {
    throw std::invalid_argument("planSurfaceRoute: inflation = " + formatNumber(o.inflation) +
                                ", expected a finite value >= 0");
  }
  if (!(o.obstacle_standoff >= 0.0) || !std::isfinite(o.obstacle_standoff) || !(o.standoff_weight >= 0.0) ||
      !std::isfinite(o.standoff_weight)) {
    throw std::invalid_argument("planSurfaceRoute: obstacle_standoff = " + formatNumber(o.obstacle_standoff) +
                                ", standoff_weight = " + formatNumber(o.standoff_weight) +
                                ", expected finite values >= 0");
  }
  for (std::size_t k = 0; k < o.keep_outs.size(); ++k) {
    const RouteKeepOut& ko = o.keep_outs[k];
    if (!ko.center.allFinite() || !(ko.radius > 0.0) || !std::isfinite(ko.radius)) {
      throw std::invalid_argument("planSurfaceRoute: keep_outs[" + std::to_string(k) + "] has centre " +
                                  formatVector(ko.center) + " and radius " + formatNumber(ko.radius) +
                                  ", expected a finite centre and a finite radius > 0");
    }
  }
  if (o.cells < 8) throw std::invalid_argument("planSurfaceRoute: cells = " + std::to_string(o.cells) + ", expected >= 8");
  if (o.check_samples < 10) {
    throw std::invalid_argument("planSurfaceRoute: check_samples = " + std::to_string(o.check_samples) +
                                ", expected >= 10");
  }
  if ((to - from).norm() <= 1e-9) {
    throw std::runtime_error("the move ends where it starts, at " + formatVector(to));
  }
  const auto endpoint = [&](const char* which, const Eigen::Vector2d& s) {
    const PointClearance c = tipClearanceAt(scene, belt, s);
    if (c.clearance < o.clearance_margin) {
      throw std::runtime_error(std::string("the ") + which + " (s1, s2) = " + formatVector(s) + " lies " +
                               (c.what == "the border" ? "within the border margin of the surface"
                                                       : "inside the clearance margin of " + c.what + " (tip clearance " +
                                                             formatNumber(c.clearance) + " m, expected >= " +
                                                             formatNumber(o.clearance_margin) + " m)"));
    }
  };
  endpoint("start", from);
  endpoint("end", to);
  const Grid g(scene, belt, o);
  if (!g.inside(from) || !g.inside(to)) {
    throw std::runtime_error("the move from " + formatVector(from) + " to " + formatVector(to) +
                             " leaves the surface's parameter bounds");
  }
  const double node_margin = o.clearance_margin + o.inflation;

  std::vector<Eigen::Vector2d> waypoints;
  int grid_nodes = 0;
  std::vector<Eigen::Vector2d> nodes;  // the A* path's node parameters, from → to
  // The straight segment when it is free and stays out of every obstacle's standoff.
  if (g.segmentFree(from, to, node_margin) && g.segmentCost(from, to) <= g.segmentCost(from, to, false)) {
    waypoints = {from, to};
  } else {
    const int count = static_cast<int>(g.tip.size());
    std::vector<double> cost(count, kInf);
    std::vector<int> parent(count, -1);
    std::vector<char> done(count, 0), goal(count, 0);
    const Eigen::Vector3d x_to = belt.tipCenterAt(to.x(), to.y(), belt.delta());
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    for (int k : attach(g, from, node_margin, node_margin)) {
      cost[k] = g.segmentCost(from, g.at(k));
      open.push({cost[k] + (x_to - g.tip[k]).norm(), k});
    }
    for (int k : attach(g, to, node_margin, node_margin)) goal[k] = 1;
    std::set<std::string> blockers;
    int reached = -1;
    while (!open.empty()) {
      const int k = open.top().second;
      open.pop();
      if (done[k]) continue;
      done[k] = 1;
      if (goal[k]) {
        reached = k;
        break;
      }
      const int i = k / (g.n2 + 1), j = k % (g.n2 + 1);
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          if ((di == 0 && dj == 0) || i + di < 0 || j + dj < 0 || i + di > g.n1 || j + dj > g.n2) continue;
          const int m = g.index(i + di, j + dj);
          if (g.clear[m].clearance < node_margin) {
            blockers.insert(g.clear[m].what);
            continue;
          }
          const double c = cost[k] + (g.tip[m] - g.tip[k]).norm() * 0.5 * (g.weight[k] + g.weight[m]);
          if (c < cost[m]) {
            cost[m] = c;
            parent[m] = k;
            open.push({c + (x_to - g.tip[m]).norm(), m});
          }
        }
      }
    }
    if (reached < 0) {
      std::string names;
      for (const std::string& b : blockers) names += (names.empty() ? "" : ", ") + b;
      throw std::runtime_error("no route in contact from " + formatVector(from) + " to " + formatVector(to) +
                               ": the end is enclosed by " + (names.empty() ? std::string("nothing reachable") : names) +
                               " (tip clearance margin " + formatNumber(o.clearance_margin) + " m + " +
                               formatNumber(o.inflation) + " m of inflation, a grid of " + std::to_string(g.n1) +
                               " x " + std::to_string(g.n2) + " cells)");
    }
    for (int k = reached; k >= 0; k = parent[k]) nodes.push_back(g.at(k));
    std::reverse(nodes.begin(), nodes.end());
    nodes.insert(nodes.begin(), from);
    nodes.push_back(to);
    // `from` or `to` may sit on a grid node: a spline needs distinct consecutive waypoints.
    nodes.erase(std::unique(nodes.begin(), nodes.end(),
                            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm() <= 1e-12; }),
                nodes.end());
    grid_nodes = static_cast<int>(nodes.size());
    // Greedy string pulling: from each waypoint, the farthest node a free segment reaches
    // at no more cost than the grid path between them (it must not cut toward an obstacle).
    std::vector<double> along(nodes.size(), 0.0);  // the grid path's cost from `from`
    for (std::size_t k = 1; k < nodes.size(); ++k) along[k] = along[k - 1] + g.segmentCost(nodes[k - 1], nodes[k]);
    std::size_t i = 0;
    waypoints.push_back(from);
    while (i + 1 < nodes.size()) {
      std::size_t j = nodes.size() - 1;
      while (j > i + 1 && !(g.segmentFree(nodes[i], nodes[j], node_margin) &&
                            g.segmentCost(nodes[i], nodes[j]) <= along[j] - along[i] + 1e-12)) {
        --j;
      }
      waypoints.push_back(nodes[j]);
      i = j;
    }
  }

  SurfaceRoute route;
  route.grid_nodes = grid_nodes;
  std::string why;
  route.path = smoothed(g, waypoints, o, route, why);
  for (int stride : {4, 1}) {
    if (route.path || nodes.empty()) break;
    std::vector<Eigen::Vector2d> dense;
    for (std::size_t k = 0; k + 1 < nodes.size(); k += stride) dense.push_back(nodes[k]);
    dense.push_back(to);
    route.path = smoothed(g, dense, o, route, why);
  }
  if (!route.path) {
    throw std::runtime_error("no smooth route in contact from " + formatVector(from) + " to " + formatVector(to) + ": " +
                             why + " (expected >= " + formatNumber(o.clearance_margin) + " m)");
  }
  return route;
}

}  // namespace surfctl
