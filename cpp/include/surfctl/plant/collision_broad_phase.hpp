#pragma once
// CollisionBroadPhase: which of a plant's fixed collision pairs are worth the exact test
// in a sub-step. Pure geometry, no physics-engine types: the OdePlant feeds it its
// bodies' poses and tests the candidates it lists with ODE.
//
// The body spheres are cut into groups of at most kGroupSize consecutive spheres of one
// body, each with a bounding sphere fixed in that body's frame (in the world for the
// static base). Per sub-step, update() places the bounds and decides
//   * for a group and a target surface: L(bound centre) > R_group, L the surface's
//     signed-distance lower bound (1-Lipschitz), proves every sphere of the group clear
//     of the target (σ − r ≥ L − R_group > 0), so its pairs are skipped;
//   * for two groups sharing a pair: bounds that do not overlap prove every sphere pair
//     between them apart (their centre distance exceeds r_a + r_b).
// Both tests only skip pairs that the exact tests (the collider's L(centre) > r, the
// centre distance) would reject too, so the outcome is that of testing every pair; the
// bounds are padded for the rounding of the centres. The candidates come out in a fixed
// order (determinism): environment pairs by sphere, then target; self pairs by sphere,
// then candidate group, then the other sphere.
//
// Allocation-free after construction; update() and the visitors touch no heap.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "surfctl/geometry/surface.hpp"

namespace surfctl {

/// A rigid body's pose as a physics engine keeps it: the position (3 values) and the
/// rotation as 3 rows of 4 (row-major, the 4th column unused: ODE's dMatrix3 layout).
struct BodyPoseView {
  const double* position = nullptr;
  const double* rotation = nullptr;
};

struct SphereGroup {
  int body = -1;                                   ///< −1: the static base
  int first = 0, count = 0;                        ///< spheres first .. first + count − 1
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< bound centre, body frame (world for the base)
  double radius = 0.0;                             ///< bound radius, padded
};

class CollisionBroadPhase {
 public:
  static constexpr int kGroupSize = 4;

  CollisionBroadPhase() = default;
  /// sphere_body[i]: the body sphere i moves with (−1: the static base), sphere_center[i]
  /// its centre in that body's frame (in the world for the base), sphere_radius[i].
  /// targets: the surfaces a sphere is checked against (e.g. the obstacles, then the
  /// working surface); not owned, they must outlive this. env_pair[i · targets + t]: the
  /// index of the pair (sphere i, target t), −1 for none; self_pair[i · spheres + k],
  /// i < k: the index of the pair (sphere i, sphere k), −1 for none.
  CollisionBroadPhase(const std::vector<int>& sphere_body, const std::vector<Eigen::Vector3d>& sphere_center,
                      const std::vector<double>& sphere_radius, const std::vector<const Surface*>& targets,
                      const std::vector<int>& env_pair, const std::vector<int>& self_pair);

  std::size_t sphereCount() const { return sphere_group_.size(); }
  std::size_t targetCount() const { return targets_.size(); }
  const std::vector<SphereGroup>& groups() const { return groups_; }
  int groupOf(std::size_t sphere) const { return sphere_group_[sphere]; }
  /// The groups k > g sharing at least one self pair with group g.
  const int* candidateGroupsBegin(std::size_t g) const { return cand_group_.data() + cand_begin_[g]; }
  const int* candidateGroupsEnd(std::size_t g) const { return cand_group_.data() + cand_begin_[g + 1]; }

  /// Place the bounds for this sub-step: bodies[b] is body b's pose (its frame, in which
  /// the moving spheres' centres were given).
  void update(const BodyPoseView* bodies);

  /// After update(): bound centre of group g in the world.
  const Eigen::Vector3d& groupCenterWorld(std::size_t g) const { return group_world_[g]; }
  /// After update(): group g is proven clear of target t.
  bool groupFar(std::size_t g, std::size_t t) const { return group_far_[g * targets_.size() + t] != 0; }

  /// visit(pair) for every sphere–target pair not proven clear by update(), by sphere, then target.
  template <class Visit>
  void forEachEnvironmentCandidate(Visit&& visit) const {
    const std::size_t n_t = targets_.size();
    for (std::size_t i = 0; i < sphere_group_.size(); ++i) {
      if (!group_env_near_[static_cast<std::size_t>(sphere_group_[i])]) continue;
      const char* far = &group_far_[static_cast<std::size_t>(sphere_group_[i]) * n_t];
      const int* row = &env_pair_[i * n_t];
      for (std::size_t t = 0; t < n_t; ++t) {
        if (row[t] >= 0 && !far[t]) visit(static_cast<std::size_t>(row[t]));
      }
    }
  }

  /// visit(pair) for every self pair whose groups' bounds overlap after update(): by
  /// sphere, then candidate group, then the other sphere (ascending).
  template <class Visit>
  void forEachSelfCandidate(Visit&& visit) const {
    for (std::size_t i = 0; i < sphere_group_.size(); ++i) {
      const auto g = static_cast<std::size_t>(sphere_group_[i]);
      if (!group_self_near_[g]) continue;
      const int* slot = &slot_begin_[static_cast<std::size_t>(sphere_slot_[i])];
      for (int m = cand_begin_[g], j = 0; m < cand_begin_[g + 1]; ++m, ++j) {
        if (!cand_near_[static_cast<std::size_t>(m)]) continue;
        for (int e = slot[j]; e < slot[j + 1]; ++e) visit(static_cast<std::size_t>(slot_pairs_[static_cast<std::size_t>(e)]));
      }
    }
  }

 private:
  std::vector<const Surface*> targets_;
  std::vector<SphereGroup> groups_;
  std::vector<int> sphere_group_;
  std::vector<int> env_pair_;               // [sphere × target] → pair index, −1 none
  std::vector<Eigen::Vector3d> group_world_;  // this sub-step
  std::vector<char> group_far_;             // [group × target]: beyond reach of that target
  std::vector<double> group_bound_;         // [group × target]: a lower bound of the target's distance at the centre
  bool placed_ = false;                     // update() has run: group_world_ and group_bound_ are the last sub-step's
  // For group g, the candidate groups cand_group_[cand_begin_[g] .. cand_begin_[g + 1])
  // and whether their bounds overlap this sub-step (cand_near_, same index); for sphere i
  // and the m-th candidate group of its group, its pairs in ascending order
  // slot_pairs_[slot_begin_[sphere_slot_[i] + m] .. slot_begin_[sphere_slot_[i] + m + 1]).
  std::vector<int> cand_begin_, cand_group_, sphere_slot_, slot_begin_, slot_pairs_;
  std::vector<char> cand_near_;
  // Per group, this sub-step: some target not proven clear / some candidate group near
  // (lets the visits skip a whole group's spheres without changing their order).
  std::vector<char> group_env_near_, group_self_near_;
};

}  // namespace surfctl
