#include "surfctl/geometry/clearance_query.hpp"

#include <algorithm>
#include <cmath>


namespace surfctl {


ClearanceQuery::ClearanceQuery(const RobotModel& model, const Scene& scene) : scene_(scene) {
  scene_.validate(model);
  tool_link_ = model.toolLinkIndex();
  const int n_spheres = static_cast<int>(scene_.body_spheres.size());
  const int n_obstacles = static_cast<int>(scene_.obstacles.size());
  for (int s = 0; s < n_spheres; ++s) {
    for (int o = 0; o < n_obstacles; ++o) pairs_.push_back({ClearanceKind::BodyObstacle, s, o});
    const int link = scene_.body_spheres[static_cast<std::size_t>(s)].link;
    // Spheres rigidly attached to the last joint carry the tool, which touches the surface
    // by design; the tip sphere stands for it.
    const bool tool_side = model.links()[static_cast<std::size_t>(link)].joints_before == model.dof();
    if (scene_.surface && !tool_side) pairs_.push_back({ClearanceKind::BodySurface, s, -1});
  }
  for (int r = 0; r < static_cast<int>(scene_.regions.size()); ++r) pairs_.push_back({ClearanceKind::TipRegion, -1, r});
  for (int o = 0; o < n_obstacles; ++o) pairs_.push_back({ClearanceKind::TipObstacle, -1, o});
  first_tip_pair_ = static_cast<int>(pairs_.size()) - static_cast<int>(scene_.regions.size()) - n_obstacles;

  values_.setZero(size());
  exact_.assign(pairs_.size(), 0);
  gradients_.setZero(model.dof(), size());
  grad_zero_.assign(pairs_.size(), 1);
  sphere_world_.assign(scene_.body_spheres.size(), Eigen::Vector3d::Zero());

  // evaluateNear's broad phase. The pairs of one body sphere are consecutive (obstacles,
  // then the surface), and all body-sphere pairs come before the tip's.
  sphere_first_pair_.assign(static_cast<std::size_t>(n_spheres), 0);
  sphere_pair_count_.assign(static_cast<std::size_t>(n_spheres), 0);
  for (int i = size() - 1; i >= 0; --i) {
    const int s = pairs_[static_cast<std::size_t>(i)].sphere;
    if (s < 0) continue;
    sphere_first_pair_[static_cast<std::size_t>(s)] = i;
    ++sphere_pair_count_[static_cast<std::size_t>(s)];
  }
  constexpr int kGroupSize = 4;
  for (int s = 0; s < n_spheres;) {
    SphereGroup g;
    g.link = scene_.body_spheres[static_cast<std::size_t>(s)].link;
    g.first = s;
    while (s < n_spheres && g.count < kGroupSize && scene_.body_spheres[static_cast<std::size_t>(s)].link == g.link) {
      ++g.count;
      ++s;
    }
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (int k = g.first; k < g.first + g.count; ++k) {
      const BodySphere& b = scene_.body_spheres[static_cast<std::size_t>(k)];
      lo = lo.cwiseMin(b.center - Eigen::Vector3d::Constant(b.radius));
      hi = hi.cwiseMax(b.center + Eigen::Vector3d::Constant(b.radius));
    }
    g.center = 0.5 * (lo + hi);
    for (int k = g.first; k < g.first + g.count; ++k) {
      const BodySphere& b = scene_.body_spheres[static_cast<std::size_t>(k)];
      g.radius = std::max(g.radius, (b.center - g.center).norm() + b.radius);
    }
    g.radius *= 1.0 + 1e-12;  // rounding of the centre distances: the group must contain its spheres
    groups_.push_back(g);
  }
  group_far_.assign(groups_.size() * static_cast<std::size_t>(n_obstacles + 1), 0);
  group_bound_.assign(groups_.size() * static_cast<std::size_t>(n_obstacles + 1), 0.0);
  group_cleared_.assign(groups_.size() * static_cast<std::size_t>(n_obstacles + 1), 0);
  group_center_world_.assign(groups_.size(), Eigen::Vector3d::Zero());
  group_stale_.assign(groups_.size() * static_cast<std::size_t>(n_obstacles + 1), 0);
  lower_bound_.assign(pairs_.size(), -std::numeric_limits<double>::infinity());
  near_.assign(pairs_.size(), -1);
  around_written_.assign(pairs_.size(), -1);
  for (const BodySphere& s : scene_.body_spheres) sphere_names_.push_back(s.name.empty() ? "sphere" : s.name);
}

std::size_t ClearanceQuery::targetOf(int i) const {
  const ClearancePair& pr = pairs_[static_cast<std::size_t>(i)];
  return pr.kind == ClearanceKind::BodySurface ? scene_.obstacles.size() : static_cast<std::size_t>(pr.other);
}

double ClearanceQuery::targetLowerBound(std::size_t t, const Eigen::Vector3d& p) const {
  if (t < scene_.obstacles.size()) return scene_.obstacles[t].shape().signedDistanceLowerBound(p);
  // Without a surface there is no pair to reach: the target counts as left out.
  return scene_.surface ? scene_.surface->signedDistanceLowerBound(p) : std::numeric_limits<double>::infinity();
}

void ClearanceQuery::leaveOut(int i) {
  values_[i] = std::numeric_limits<double>::infinity();
  exact_[static_cast<std::size_t>(i)] = 0;
  zeroGradient(i);
}

void ClearanceQuery::beginPass() {
  near_count_ = 0;
  argmin_ = -1;
  for (double& b : kind_best_) b = std::numeric_limits<double>::infinity();
}

void ClearanceQuery::addGradient(const RobotModel& model, const RobotData& data, int i, int link,
                                 const Eigen::Vector3d& p, const Eigen::Vector3d& grad_p) {
  // (J_pᵀ g)_j = g · (z_j × (p − o_j)) for revolute joints upstream of the link.
  const int before = model.links()[static_cast<std::size_t>(link)].joints_before;
  auto col = gradients_.col(i);
  for (int j = 0; j < model.dof(); ++j) {
    if (j >= before) {
      col[j] = 0.0;
    } else if (model.joints()[static_cast<std::size_t>(j)].type == JointType::Prismatic) {
      col[j] = grad_p.dot(model.jointAxisWorld(data, j));
    } else {
      col[j] = grad_p.dot(model.jointAxisWorld(data, j).cross(p - model.jointOriginWorld(data, j)));
    }
  }
}

void ClearanceQuery::zeroGradient(int i) {
  char& z = grad_zero_[static_cast<std::size_t>(i)];
  if (!z) {
    gradients_.col(i).setZero();
    z = 1;
  }
}

void ClearanceQuery::evaluatePair(const RobotModel& model, const RobotData& data, int i, const Eigen::Vector3d& p,
                                  double cutoff, double& best) {
  const ClearancePair& pr = pairs_[static_cast<std::size_t>(i)];
  const bool is_tip = pr.sphere < 0;
  const double r = is_tip ? scene_.tip_radius : scene_.body_spheres[static_cast<std::size_t>(pr.sphere)].radius;
  const int link = is_tip ? tool_link_ : scene_.body_spheres[static_cast<std::size_t>(pr.sphere)].link;

  Clearance c;
  bool refined = true;
  switch (pr.kind) {
    case ClearanceKind::BodyObstacle:
    case ClearanceKind::TipObstacle: {
      const EllipsoidObstacle& o = scene_.obstacles[static_cast<std::size_t>(pr.other)];
      const double bound = o.shape().signedDistanceLowerBound(p) - r;
      lower_bound_[static_cast<std::size_t>(i)] = bound;
      if (bound > cutoff) {
        c.value = bound;
        refined = false;
      } else {
        c = o.clearance(p, r);
      }
      break;
    }
    case ClearanceKind::BodySurface: {
      const double bound = scene_.surface->signedDistanceLowerBound(p) - r;
      lower_bound_[static_cast<std::size_t>(i)] = bound;
      if (bound > cutoff) {
        c.value = bound;
        refined = false;
      } else {
        const SurfaceDistance sd = scene_.surface->distance(p);
        c.value = sd.signed_distance - r;
        c.gradient = sd.gradient;
      }
      break;
    }
    case ClearanceKind::TipRegion:
      c = scene_.regions[static_cast<std::size_t>(pr.other)].clearance(p, r);
      break;
  }
  values_[i] = c.value;
  double& kind_best = kind_best_[static_cast<int>(pr.kind)];
  kind_best = std::min(kind_best, c.value);
  if (c.value < cutoff) near_[static_cast<std::size_t>(near_count_++)] = i;  // callers visit pairs in index order
  exact_[static_cast<std::size_t>(i)] = refined ? 1 : 0;
  if (refined && c.value <= cutoff) {
    addGradient(model, data, i, link, p, c.gradient);
    grad_zero_[static_cast<std::size_t>(i)] = 0;
  } else {
    zeroGradient(i);
  }
  if (c.value < best) {
    best = c.value;
    argmin_ = i;
  }
}

void ClearanceQuery::evaluate(const RobotModel& model, const RobotData& data, double cutoff) {
  beginPass();
  groups_current_ = false;
  minima_pending_ = false;
  around_written_count_ = -1;
  std::fill(group_cleared_.begin(), group_cleared_.end(), 0);
  for (std::size_t s = 0; s < scene_.body_spheres.size(); ++s) {
    const BodySphere& b = scene_.body_spheres[s];
    sphere_world_[s] = model.pointPosition(data, b.link, b.center);
  }
  const Eigen::Vector3d tip = model.toolPoint(data);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i) {
    const int s = pairs_[static_cast<std::size_t>(i)].sphere;
    evaluatePair(model, data, i, s < 0 ? tip : sphere_world_[static_cast<std::size_t>(s)], cutoff, best);
  }
}

void ClearanceQuery::evaluateNear(const RobotModel& model, const RobotData& data, double cutoff) {
  const std::size_t n_targets = scene_.obstacles.size() + 1;  // obstacles, then the surface
  beginPass();
  around_written_count_ = -1;
  // The last evaluateNear()'s group bounds, lowered by the distance each group's centre has
  // moved since, are still lower bounds (1-Lipschitz): a group they still prove far is far
  // without a new bound; any other gets a fresh one, so which groups are far is exactly what
  // fresh bounds decide.
  const bool reuse = groups_current_;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const SphereGroup& g = groups_[gi];
    const Eigen::Vector3d c = model.pointPosition(data, g.link, g.center);
    const double moved = reuse ? (c - group_center_world_[gi]).norm() : 0.0;
    group_center_world_[gi] = c;
    // Every sphere of the group lies inside its bounding sphere, so (the lower bound being
    // 1-Lipschitz) its own bound minus its radius is ≥ the group's bound minus the group's
    // radius; the small margin absorbs the rounding of both.
    const double threshold = cutoff + g.radius + 1e-9;
    char* far = &group_far_[gi * n_targets];
    double* bound = &group_bound_[gi * n_targets];
    char* stale = &group_stale_[gi * n_targets];
    for (std::size_t t = 0; t < n_targets; ++t) {
      if (reuse && far[t] && bound[t] - moved > threshold) {
        bound[t] -= moved;
        stale[t] = 1;
      } else {
        bound[t] = targetLowerBound(t, c);
        stale[t] = 0;
        far[t] = bound[t] > threshold ? 1 : 0;
      }
    }
    // A pair left out by the previous call is still +inf, inexact, with a zero gradient:
    // a group left out against every target again has nothing to write.
    char* cleared = &group_cleared_[gi * n_targets];
    bool nothing_to_do = true;
    for (std::size_t t = 0; t < n_targets; ++t) nothing_to_do = nothing_to_do && far[t] && cleared[t];
    if (nothing_to_do) continue;
    for (int s = g.first; s < g.first + g.count; ++s) {
      const int first = sphere_first_pair_[static_cast<std::size_t>(s)];
      const int count = sphere_pair_count_[static_cast<std::size_t>(s)];
      bool have_position = false;
      for (int i = first; i < first + count; ++i) {
        const std::size_t target = targetOf(i);
        if (far[target]) {
          if (!cleared[target]) leaveOut(i);
          continue;
        }
        if (!have_position) {
          const BodySphere& b = scene_.body_spheres[static_cast<std::size_t>(s)];
          sphere_world_[static_cast<std::size_t>(s)] = model.pointPosition(data, b.link, b.center);
          have_position = true;
        }
        evaluatePair(model, data, i, sphere_world_[static_cast<std::size_t>(s)], cutoff, best);
      }
    }
    for (std::size_t t = 0; t < n_targets; ++t) cleared[t] = far[t];
  }
  const Eigen::Vector3d tip = model.toolPoint(data);
  for (int i = first_tip_pair_; i < size(); ++i) evaluatePair(model, data, i, tip, cutoff, best);
  groups_current_ = true;
  minima_pending_ = true;
  near_cutoff_ = cutoff;
}

void ClearanceQuery::evaluateAround(const RobotModel& model, const RobotData& data, double cutoff,
                                    const ClearanceQuery& reference) {
  if (&reference == this || !reference.groups_current_ || reference.pairs_.size() != pairs_.size() ||
      reference.groups_.size() != groups_.size()) {
    evaluateNear(model, data, cutoff);
    return;
  }
  const std::size_t n_targets = scene_.obstacles.size() + 1;
  beginPass();
  groups_current_ = false;
  minima_pending_ = false;
  std::fill(group_cleared_.begin(), group_cleared_.end(), 0);  // evaluateNear() must write every pair next
  if (around_written_count_ < 0) {
    for (int i = 0; i < size(); ++i) leaveOut(i);
  } else {
    for (int k = 0; k < around_written_count_; ++k) leaveOut(around_written_[static_cast<std::size_t>(k)]);
  }
  around_written_count_ = 0;
  double best = std::numeric_limits<double>::infinity();
  // The margin 1e-9 covers the rounding of the bounds and of the distances moved, as in
  // evaluateNear(); every test below is evaluateNear()'s with the bound lowered by the
  // distance moved, so a pair it leaves out would be beyond the cutoff there too.
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const SphereGroup& g = groups_[gi];
    const double moved = (model.pointPosition(data, g.link, g.center) - reference.group_center_world_[gi]).norm();
    const double threshold = cutoff + g.radius + 1e-9;
    const char* was_far = &reference.group_far_[gi * n_targets];
    const double* was_bound = &reference.group_bound_[gi * n_targets];
    bool all_far = true;
    for (std::size_t t = 0; t < n_targets; ++t) all_far = all_far && was_far[t] && was_bound[t] - moved > threshold;
    if (all_far) continue;
    for (int s = g.first; s < g.first + g.count; ++s) {
      const int first = sphere_first_pair_[static_cast<std::size_t>(s)];
      const int count = sphere_pair_count_[static_cast<std::size_t>(s)];
      bool have_position = false;
      double sphere_moved = 0.0;
      for (int i = first; i < first + count; ++i) {
        const std::size_t t = targetOf(i);
        if (was_far[t] && was_bound[t] - moved > threshold) continue;
        if (!have_position) {
          const BodySphere& b = scene_.body_spheres[static_cast<std::size_t>(s)];
          sphere_world_[static_cast<std::size_t>(s)] = model.pointPosition(data, b.link, b.center);
          sphere_moved =
              (sphere_world_[static_cast<std::size_t>(s)] - reference.sphere_world_[static_cast<std::size_t>(s)]).norm();
          have_position = true;
        }
        // A pair of a group `reference` did not leave out has its own bound there.
        if (!was_far[t] && reference.lower_bound_[static_cast<std::size_t>(i)] - sphere_moved > cutoff + 1e-9) continue;
        evaluatePair(model, data, i, sphere_world_[static_cast<std::size_t>(s)], cutoff, best);
        around_written_[static_cast<std::size_t>(around_written_count_++)] = i;
      }
    }
  }
  const Eigen::Vector3d tip = model.toolPoint(data);
  for (int i = first_tip_pair_; i < size(); ++i) {
    evaluatePair(model, data, i, tip, cutoff, best);
    around_written_[static_cast<std::size_t>(around_written_count_++)] = i;
  }
}

void ClearanceQuery::evaluateNearWithMinima(const RobotModel& model, const RobotData& data, double cutoff) {
  evaluateNear(model, data, cutoff);
  completeMinima(model, data);
}

void ClearanceQuery::completeMinima(const RobotModel& model, const RobotData& data) {
  if (!minima_pending_) return;
  minima_pending_ = false;
  const double cutoff = near_cutoff_;
  const std::size_t n_targets = scene_.obstacles.size() + 1;
  double best = minValue();
  const ClearanceMinima found = minima();
  double best_obstacle = found.body_obstacle;
  double best_surface = found.body_surface;
  for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
    const SphereGroup& g = groups_[gi];
    for (std::size_t t = 0; t < n_targets; ++t) {
      if (!group_far_[gi * n_targets + t]) continue;
      const bool surface = t == n_targets - 1;
      double& kind_best = surface ? best_surface : best_obstacle;
      // Every member's value is ≥ this (1-Lipschitz bound; the margin covers rounding), so
      // a group above the kind's minimum cannot change it. A lowered bound that cannot tell
      // is made fresh first: the groups looked at are those fresh bounds choose.
      const std::size_t k = gi * n_targets + t;
      if (group_bound_[k] - g.radius - 1e-9 > kind_best) continue;
      if (group_stale_[k]) {
        group_bound_[k] = targetLowerBound(t, group_center_world_[gi]);
        group_stale_[k] = 0;
        if (group_bound_[k] - g.radius - 1e-9 > kind_best) continue;
      }
      group_cleared_[gi * n_targets + t] = 0;  // its pairs get values now
      for (int s = g.first; s < g.first + g.count; ++s) {
        const int first = sphere_first_pair_[static_cast<std::size_t>(s)];
        const int count = sphere_pair_count_[static_cast<std::size_t>(s)];
        for (int i = first; i < first + count; ++i) {
          if (targetOf(i) != t) continue;
          const BodySphere& b = scene_.body_spheres[static_cast<std::size_t>(s)];
          sphere_world_[static_cast<std::size_t>(s)] = model.pointPosition(data, b.link, b.center);
          evaluatePair(model, data, i, sphere_world_[static_cast<std::size_t>(s)], cutoff, best);
          kind_best = std::min(kind_best, values_[i]);
        }
      }
    }
  }
}

double ClearanceQuery::minValue() const {
  return argmin_ < 0 ? std::numeric_limits<double>::infinity() : values_[argmin_];
}

double ClearanceQuery::minValue(ClearanceKind kind) const {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i)
    if (pairs_[static_cast<std::size_t>(i)].kind == kind) best = std::min(best, values_[i]);
  return best;
}

double ClearanceMinima::of(ClearanceKind kind) const {
  switch (kind) {
    case ClearanceKind::BodyObstacle:
      return body_obstacle;
    case ClearanceKind::BodySurface:
      return body_surface;
    case ClearanceKind::TipRegion:
      return tip_region;
    case ClearanceKind::TipObstacle:
      return tip_obstacle;
  }
  return std::numeric_limits<double>::infinity();
}

ClearanceMinima ClearanceQuery::minima() const {
  // Every pair of a pass goes through evaluatePair() or is left out at +inf, so the minima
  // of the values are those evaluatePair() kept (indexed by ClearanceKind's values, 0..3).
  ClearanceMinima m;
  m.body_obstacle = kind_best_[static_cast<int>(ClearanceKind::BodyObstacle)];
  m.body_surface = kind_best_[static_cast<int>(ClearanceKind::BodySurface)];
  m.tip_region = kind_best_[static_cast<int>(ClearanceKind::TipRegion)];
  m.tip_obstacle = kind_best_[static_cast<int>(ClearanceKind::TipObstacle)];
  return m;
}

std::string ClearanceQuery::describe(int i) const {
  const ClearancePair& pr = pair(i);
  const std::string who = pr.sphere < 0 ? std::string("tip") : sphere_names_[static_cast<std::size_t>(pr.sphere)];
  switch (pr.kind) {
    case ClearanceKind::BodyObstacle:
    case ClearanceKind::TipObstacle:
      return who + " x obstacle " + std::to_string(pr.other);
    case ClearanceKind::BodySurface:
      return who + " x surface";
    case ClearanceKind::TipRegion:
      return who + " x region " + std::to_string(pr.other);
  }
  return who;
}

}  // namespace surfctl
