#include "surfctl/clearance_query.hpp"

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

  values_.setZero(size());
  exact_.assign(pairs_.size(), 0);
  gradients_.setZero(model.dof(), size());
  sphere_world_.assign(scene_.body_spheres.size(), Eigen::Vector3d::Zero());
  for (const BodySphere& s : scene_.body_spheres) sphere_names_.push_back(s.name.empty() ? "sphere" : s.name);
}

void ClearanceQuery::addGradient(const RobotModel& model, int i, int link, const Eigen::Vector3d& p,
                                 const Eigen::Vector3d& grad_p) {
  // (J_pᵀ g)_j = g · (z_j × (p − o_j)) for revolute joints upstream of the link.
  const int before = model.links()[static_cast<std::size_t>(link)].joints_before;
  auto col = gradients_.col(i);
  for (int j = 0; j < model.dof(); ++j) {
    if (j >= before) {
      col[j] = 0.0;
    } else if (model.joints()[static_cast<std::size_t>(j)].type == JointType::Prismatic) {
      col[j] = grad_p.dot(model.jointAxisWorld(j));
    } else {
      col[j] = grad_p.dot(model.jointAxisWorld(j).cross(p - model.jointOriginWorld(j)));
    }
  }
}

void ClearanceQuery::evaluate(const RobotModel& model, double cutoff) {
  for (std::size_t s = 0; s < scene_.body_spheres.size(); ++s) {
    const BodySphere& b = scene_.body_spheres[s];
    sphere_world_[s] = model.pointPosition(b.link, b.center);
  }
  const Eigen::Vector3d tip = model.toolPoint();
  const double r_tip = scene_.tip_radius;
  argmin_ = -1;
  double best = std::numeric_limits<double>::infinity();

  for (int i = 0; i < size(); ++i) {
    const ClearancePair& pr = pairs_[static_cast<std::size_t>(i)];
    const bool is_tip = pr.sphere < 0;
    const Eigen::Vector3d& p = is_tip ? tip : sphere_world_[static_cast<std::size_t>(pr.sphere)];
    const double r = is_tip ? r_tip : scene_.body_spheres[static_cast<std::size_t>(pr.sphere)].radius;
    const int link = is_tip ? tool_link_ : scene_.body_spheres[static_cast<std::size_t>(pr.sphere)].link;

    Clearance c;
    bool refined = true;
    switch (pr.kind) {
      case ClearanceKind::BodyObstacle:
      case ClearanceKind::TipObstacle: {
        const EllipsoidObstacle& o = scene_.obstacles[static_cast<std::size_t>(pr.other)];
        const double bound = o.shape().signedDistanceLowerBound(p) - r;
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
        if (bound > cutoff) {
          c.value = bound;
          refined = false;
        } else {
          const Projection proj = scene_.surface->project(p);
          c.value = proj.signed_distance - r;
          c.gradient = proj.gradient;
        }
        break;
      }
      case ClearanceKind::TipRegion:
        c = scene_.regions[static_cast<std::size_t>(pr.other)].clearance(p, r);
        break;
    }
    values_[i] = c.value;
    exact_[static_cast<std::size_t>(i)] = refined ? 1 : 0;
    if (refined && c.value <= cutoff) {
      addGradient(model, i, link, p, c.gradient);
    } else {
      gradients_.col(i).setZero();
    }
    if (c.value < best) {
      best = c.value;
      argmin_ = i;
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
