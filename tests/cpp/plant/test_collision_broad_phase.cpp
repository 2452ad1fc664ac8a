// CollisionBroadPhase without a physics engine: body poses as plain arrays, spheres on
// random bodies, sphere surfaces as targets. The oracle is brute force: every pair the
// exact tests could accept (centre distance ≤ r_a + r_b; the target's lower bound at the
// centre ≤ r) must be listed, in the documented order, and far-apart pairs are culled.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <stdexcept>
#include <vector>

#include "alloc_counter.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/plant/collision_broad_phase.hpp"

namespace surfctl {
namespace {

struct Scene {
  std::vector<int> body;             // per sphere, −1 = base
  std::vector<Eigen::Vector3d> local;  // centre in the body frame (world for the base)
  std::vector<double> radius;
  std::vector<Sphere> target_shapes;
  std::vector<const Surface*> targets;
  std::vector<int> env_pair, self_pair;
  int pair_count = 0;
};

// Spheres on the base and three bodies; every moving sphere has a pair with every target,
// and every two spheres on different bodies (not both on the base) a self pair.
Scene makeScene(std::mt19937& rng) {
  Scene s;
  const int per_body[] = {3, 6, 2, 5};  // base, bodies 0, 1, 2
  std::uniform_real_distribution<double> coord(-0.15, 0.15), rad(0.01, 0.06);
  for (int b = -1; b < 3; ++b) {
    for (int k = 0; k < per_body[b + 1]; ++k) {
      s.body.push_back(b);
      s.local.emplace_back(coord(rng), coord(rng), coord(rng));
      s.radius.push_back(rad(rng));
    }
  }
  s.target_shapes = {Sphere(Eigen::Vector3d(0.4, 0.0, 0.0), 0.2), Sphere(Eigen::Vector3d(-0.3, 0.5, 0.1), 0.3)};
  for (const Sphere& t : s.target_shapes) s.targets.push_back(&t);
  const std::size_t n = s.body.size(), nt = s.targets.size();
  s.env_pair.assign(n * nt, -1);
  s.self_pair.assign(n * n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (s.body[i] < 0) continue;
    for (std::size_t t = 0; t < nt; ++t) s.env_pair[i * nt + t] = s.pair_count++;
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = i + 1; k < n; ++k) {
      if (s.body[i] == s.body[k] || (s.body[i] < 0 && s.body[k] < 0)) continue;
      s.self_pair[i * n + k] = s.pair_count++;
    }
  }
  return s;
}

struct Poses {
  std::vector<std::array<double, 3>> p;
  std::vector<std::array<double, 12>> R;
  std::vector<BodyPoseView> views;
};

Poses randomPoses(std::mt19937& rng, int bodies, double spread) {
  Poses P;
  std::uniform_real_distribution<double> u(-spread, spread);
  P.p.resize(static_cast<std::size_t>(bodies));
  P.R.resize(static_cast<std::size_t>(bodies));
  for (std::size_t b = 0; b < P.p.size(); ++b) {
    const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    for (int r = 0; r < 3; ++r) {
      P.p[b][static_cast<std::size_t>(r)] = u(rng);
      for (int c = 0; c < 3; ++c) P.R[b][static_cast<std::size_t>(4 * r + c)] = R(r, c);
      P.R[b][static_cast<std::size_t>(4 * r + 3)] = 0.0;
    }
  }
  for (std::size_t b = 0; b < P.p.size(); ++b) P.views.push_back(BodyPoseView{P.p[b].data(), P.R[b].data()});
  return P;
}

Eigen::Vector3d worldCentre(const Scene& s, const Poses& P, std::size_t i) {
  if (s.body[i] < 0) return s.local[i];
  const auto b = static_cast<std::size_t>(s.body[i]);
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = P.R[b][static_cast<std::size_t>(4 * r + c)];
  return R * s.local[i] + Eigen::Vector3d(P.p[b][0], P.p[b][1], P.p[b][2]);
}

CollisionBroadPhase make(const Scene& s) {
  return CollisionBroadPhase(s.body, s.local, s.radius, s.targets, s.env_pair, s.self_pair);
}

TEST(CollisionBroadPhase, GroupsAreShortRunsOfOneBodyWhoseBoundsHoldTheirSpheres) {
  std::mt19937 rng(5);
  const Scene s = makeScene(rng);
  const CollisionBroadPhase bp = make(s);
  int next = 0;
  for (std::size_t g = 0; g < bp.groups().size(); ++g) {
    const SphereGroup& gr = bp.groups()[g];
    EXPECT_EQ(gr.first, next) << "groups cover the spheres in order";
    EXPECT_GE(gr.count, 1);
    EXPECT_LE(gr.count, CollisionBroadPhase::kGroupSize);
    for (int k = gr.first; k < gr.first + gr.count; ++k) {
      const auto i = static_cast<std::size_t>(k);
      EXPECT_EQ(s.body[i], gr.body);
      EXPECT_EQ(bp.groupOf(i), static_cast<int>(g));
      EXPECT_LE((s.local[i] - gr.center).norm() + s.radius[i], gr.radius);
    }
    next = gr.first + gr.count;
  }
  EXPECT_EQ(next, static_cast<int>(s.body.size()));
  // 3 base spheres, then bodies of 6 (4 + 2), 2 and 5 (4 + 1) spheres.
  EXPECT_EQ(bp.groups().size(), 6u);
}

TEST(CollisionBroadPhase, ListsEveryPairTheExactTestsCouldAcceptInOrder) {
  std::mt19937 rng(11);
  const Scene s = makeScene(rng);
  CollisionBroadPhase bp = make(s);
  const std::size_t n = s.body.size(), nt = s.targets.size();
  long long culled = 0, listed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Poses P = randomPoses(rng, 3, trial % 2 == 0 ? 0.2 : 0.8);
    bp.update(P.views.data());
    std::vector<int> env, self;
    bp.forEachEnvironmentCandidate([&](std::size_t p) { env.push_back(static_cast<int>(p)); });
    bp.forEachSelfCandidate([&](std::size_t p) { self.push_back(static_cast<int>(p)); });
    // Environment pairs were numbered by sphere, then target: the listing is ascending.
    EXPECT_TRUE(std::is_sorted(env.begin(), env.end()));
    EXPECT_EQ(std::adjacent_find(env.begin(), env.end()), env.end());
    std::vector<int> self_sorted = self;
    std::sort(self_sorted.begin(), self_sorted.end());
    EXPECT_EQ(std::adjacent_find(self_sorted.begin(), self_sorted.end()), self_sorted.end()) << "no pair twice";
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d ci = worldCentre(s, P, i);
      for (std::size_t t = 0; t < nt; ++t) {
        const int p = s.env_pair[i * nt + t];
        if (p < 0) continue;
        const bool may_touch = !(s.targets[t]->signedDistanceLowerBound(ci) > s.radius[i]);
        const bool is_listed = std::binary_search(env.begin(), env.end(), p);
        EXPECT_TRUE(!may_touch || is_listed) << "trial " << trial << " sphere " << i << " target " << t;
      }
      for (std::size_t k = i + 1; k < n; ++k) {
        const int p = s.self_pair[i * n + k];
        if (p < 0) continue;
        const double reach = s.radius[i] + s.radius[k];
        const bool may_touch = !((ci - worldCentre(s, P, k)).squaredNorm() > reach * reach);
        const bool is_listed = std::binary_search(self_sorted.begin(), self_sorted.end(), p);
        EXPECT_TRUE(!may_touch || is_listed) << "trial " << trial << " spheres " << i << ", " << k;
      }
    }
    listed += static_cast<long long>(env.size() + self.size());
    culled += s.pair_count - static_cast<long long>(env.size() + self.size());
  }
  EXPECT_GT(culled, listed) << "most random pairs are far apart and should be culled";
}

TEST(CollisionBroadPhase, ConsecutiveUpdatesListWhatAFreshOneLists) {
  // Sub-step after sub-step the bodies move a little, and update() reuses its last bounds
  // lowered by the distance moved: the candidates, in order, must be a fresh instance's.
  std::mt19937 rng(19);
  const Scene s = makeScene(rng);
  CollisionBroadPhase along = make(s);
  std::normal_distribution<double> n(0.0, 1.0);
  int listed = 0;
  for (int path = 0; path < 8; ++path) {
    Poses P = randomPoses(rng, 3, 0.5);
    std::vector<Eigen::Vector3d> velocity(3);
    for (Eigen::Vector3d& v : velocity) v = Eigen::Vector3d(n(rng), n(rng), n(rng)) * (path % 2 == 0 ? 1e-3 : 1e-2);
    for (int step = 0; step < 100; ++step) {
      for (std::size_t b = 0; b < 3; ++b)
        for (int r = 0; r < 3; ++r) P.p[b][static_cast<std::size_t>(r)] += velocity[b][r];
      along.update(P.views.data());
      CollisionBroadPhase fresh = make(s);
      fresh.update(P.views.data());
      std::vector<int> a, f;
      along.forEachEnvironmentCandidate([&](std::size_t p) { a.push_back(static_cast<int>(p)); });
      along.forEachSelfCandidate([&](std::size_t p) { a.push_back(static_cast<int>(p)); });
      fresh.forEachEnvironmentCandidate([&](std::size_t p) { f.push_back(static_cast<int>(p)); });
      fresh.forEachSelfCandidate([&](std::size_t p) { f.push_back(static_cast<int>(p)); });
      EXPECT_EQ(a, f) << "path " << path << ", step " << step;
      for (std::size_t g = 0; g < along.groups().size(); ++g)
        for (std::size_t t = 0; t < s.targets.size(); ++t) EXPECT_EQ(along.groupFar(g, t), fresh.groupFar(g, t));
      listed += static_cast<int>(a.size());
    }
  }
  EXPECT_GT(listed, 500);
}

TEST(CollisionBroadPhase, FarBodiesListNothing) {
  std::mt19937 rng(3);
  const Scene s = makeScene(rng);
  CollisionBroadPhase bp = make(s);
  Poses P = randomPoses(rng, 3, 0.0);
  for (std::size_t b = 0; b < 3; ++b) P.p[b] = {100.0 * static_cast<double>(b + 1), 0.0, 0.0};
  bp.update(P.views.data());
  int count = 0;
  bp.forEachEnvironmentCandidate([&](std::size_t) { ++count; });
  bp.forEachSelfCandidate([&](std::size_t) { ++count; });
  EXPECT_EQ(count, 0);
  for (std::size_t g = 0; g < bp.groups().size(); ++g) {
    if (bp.groups()[g].body < 0) continue;
    for (std::size_t t = 0; t < bp.targetCount(); ++t) EXPECT_TRUE(bp.groupFar(g, t));
  }
}

TEST(CollisionBroadPhase, UpdateAndVisitsAllocateNothing) {
  std::mt19937 rng(7);
  const Scene s = makeScene(rng);
  CollisionBroadPhase bp = make(s);
  const Poses P = randomPoses(rng, 3, 0.2);
  std::size_t sum = 0;
  test::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    bp.update(P.views.data());
    bp.forEachEnvironmentCandidate([&](std::size_t p) { sum += p; });
    bp.forEachSelfCandidate([&](std::size_t p) { sum += p; });
  }
  if (test::AllocationCounter::available()) {
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_GT(sum, 0u);
}

TEST(CollisionBroadPhase, RejectsInconsistentSizes) {
  std::mt19937 rng(1);
  Scene s = makeScene(rng);
  s.env_pair.pop_back();
  EXPECT_THROW(make(s), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
