#include "surfctl/plant/collision_broad_phase.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace surfctl {

CollisionBroadPhase::CollisionBroadPhase(const std::vector<int>& sphere_body,
                                         const std::vector<Eigen::Vector3d>& sphere_center,
                                         const std::vector<double>& sphere_radius,
                                         const std::vector<const Surface*>& targets, const std::vector<int>& env_pair,
                                         const std::vector<int>& self_pair)
    : targets_(targets), env_pair_(env_pair) {
  const std::size_t n_s = sphere_body.size(), n_t = targets.size();
  if (sphere_center.size() != n_s || sphere_radius.size() != n_s || env_pair.size() != n_s * n_t ||
      self_pair.size() != n_s * n_s) {
    throw std::invalid_argument("CollisionBroadPhase: " + std::to_string(n_s) + " spheres and " + std::to_string(n_t) +
                                " targets, expected as many centres and radii, spheres x targets env_pair entries and "
                                "spheres x spheres self_pair entries");
  }
  sphere_group_.assign(n_s, 0);
  for (std::size_t i = 0; i < n_s;) {
    SphereGroup g;
    g.body = sphere_body[i];
    g.first = static_cast<int>(i);
    while (i < n_s && g.count < kGroupSize && sphere_body[i] == g.body) {
      sphere_group_[i] = static_cast<int>(groups_.size());
      ++g.count;
      ++i;
    }
    const auto first = static_cast<std::size_t>(g.first);
    Eigen::Vector3d lo = sphere_center[first], hi = sphere_center[first];
    for (int k = 0; k < g.count; ++k) {
      lo = lo.cwiseMin(sphere_center[first + static_cast<std::size_t>(k)]);
      hi = hi.cwiseMax(sphere_center[first + static_cast<std::size_t>(k)]);
    }
    g.center = 0.5 * (lo + hi);
    for (int k = 0; k < g.count; ++k) {
      const std::size_t s = first + static_cast<std::size_t>(k);
      g.radius = std::max(g.radius, (sphere_center[s] - g.center).norm() + sphere_radius[s]);
    }
    g.radius = g.radius * (1.0 + 1e-12) + 1e-9;  // the rounding of the centres, here and in the engine
    groups_.push_back(g);
  }
  group_world_.assign(groups_.size(), Eigen::Vector3d::Zero());
  group_far_.assign(groups_.size() * n_t, 0);
  group_bound_.assign(groups_.size() * n_t, 0.0);
  const std::size_t n_g = groups_.size();
  cand_begin_.assign(1, 0);
  for (std::size_t g = 0; g < n_g; ++g) {
    for (std::size_t k = g + 1; k < n_g; ++k) {
      bool any = false;
      for (int a = groups_[g].first; a < groups_[g].first + groups_[g].count && !any; ++a) {
        for (int b = groups_[k].first; b < groups_[k].first + groups_[k].count && !any; ++b) {
          any = self_pair[static_cast<std::size_t>(a) * n_s + static_cast<std::size_t>(b)] >= 0;
        }
      }
      if (any) cand_group_.push_back(static_cast<int>(k));
    }
    cand_begin_.push_back(static_cast<int>(cand_group_.size()));
  }
  cand_near_.assign(cand_group_.size(), 0);
  group_env_near_.assign(n_g, 1);
  group_self_near_.assign(n_g, 1);
  slot_begin_.assign(1, 0);
  sphere_slot_.assign(n_s, 0);
  for (std::size_t i = 0; i < n_s; ++i) {
    const auto g = static_cast<std::size_t>(sphere_group_[i]);
    sphere_slot_[i] = static_cast<int>(slot_begin_.size()) - 1;
    for (int m = cand_begin_[g]; m < cand_begin_[g + 1]; ++m) {
      const SphereGroup& other = groups_[static_cast<std::size_t>(cand_group_[static_cast<std::size_t>(m)])];
      for (int k = other.first; k < other.first + other.count; ++k) {
        const int p = self_pair[i * n_s + static_cast<std::size_t>(k)];
        if (p >= 0) slot_pairs_.push_back(p);
      }
      slot_begin_.push_back(static_cast<int>(slot_pairs_.size()));
    }
  }
}

void CollisionBroadPhase::update(const BodyPoseView* bodies) {
  const std::size_t n_g = groups_.size(), n_t = targets_.size();
  for (std::size_t g = 0; g < n_g; ++g) {
    const SphereGroup& gr = groups_[g];
    if (gr.body < 0) {
      group_world_[g] = gr.center;  // the base's spheres have no environment pairs: never far
      continue;
    }
    const BodyPoseView& b = bodies[static_cast<std::size_t>(gr.body)];
    const double* pos = b.position;
    const double* R = b.rotation;
    const Eigen::Vector3d& c = gr.center;
    const Eigen::Vector3d world(pos[0] + R[0] * c[0] + R[1] * c[1] + R[2] * c[2],
                                pos[1] + R[4] * c[0] + R[5] * c[1] + R[6] * c[2],
                                pos[2] + R[8] * c[0] + R[9] * c[1] + R[10] * c[2]);
    // The last sub-step's bounds less the distance moved are still lower bounds (1-Lipschitz)
    // and never above a fresh one: where they prove the group clear it is, and elsewhere a
    // fresh bound decides, so the candidates are exactly those of fresh bounds.
    const double moved = placed_ ? (world - group_world_[g]).norm() : 0.0;
    group_world_[g] = world;
    char* far = &group_far_[g * n_t];
    double* bound = &group_bound_[g * n_t];
    char any_near = 0;
    for (std::size_t t = 0; t < n_t; ++t) {
      if (placed_ && far[t] && bound[t] - moved > gr.radius) {
        bound[t] -= moved;
      } else {
        bound[t] = targets_[t]->signedDistanceLowerBound(world);
        far[t] = bound[t] > gr.radius;
      }
      any_near |= static_cast<char>(!far[t]);
    }
    group_env_near_[g] = any_near;
  }
  placed_ = true;
  for (std::size_t g = 0; g < n_g; ++g) {
    char any_near = 0;
    for (int m = cand_begin_[g]; m < cand_begin_[g + 1]; ++m) {
      const auto k = static_cast<std::size_t>(cand_group_[static_cast<std::size_t>(m)]);
      const double reach = groups_[g].radius + groups_[k].radius;
      cand_near_[static_cast<std::size_t>(m)] = !((group_world_[g] - group_world_[k]).squaredNorm() > reach * reach);
      any_near |= cand_near_[static_cast<std::size_t>(m)];
    }
    group_self_near_[g] = any_near;
  }
}

}  // namespace surfctl
