// Body spheres cover the URDF collision primitives; every clearance of the scene and its
// q-gradient against finite differences; allocation-free evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

/// The paper's scene (paper.toml) with its first two surface regions.
Scene paperScene(const RobotModel& model) {
  const ScenarioSpec& paper = test::paperSpec();
  Scene scene = buildScene(paper, model, buildSurface(paper));
  scene.regions.erase(scene.regions.begin() + 2, scene.regions.end());
  return scene;
}

TEST(BodySpheres, CoverEveryCollisionPrimitive) {
  RobotModel model = test::pa10();
  const BodySphereSet set = bodySpheresFromCollisionGeometry(model);
  EXPECT_TRUE(set.skipped.empty());
  ASSERT_GT(set.spheres.size(), 20u);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t li = 0; li < model.links().size(); ++li) {
    for (const CollisionShape& shape : model.links()[li].collisions) {
      for (int k = 0; k < 300; ++k) {
        // A random point of the primitive, in its own frame.
        Eigen::Vector3d x;
        if (shape.type == CollisionShape::Type::Box) {
          x = 0.5 * shape.size.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
        } else if (shape.type == CollisionShape::Type::Cylinder) {
          double a, b;
          do {
            a = u(rng);
            b = u(rng);
          } while (a * a + b * b > 1.0);
          x = Eigen::Vector3d(a * shape.size.x(), b * shape.size.x(), 0.5 * shape.size.y() * u(rng));
        } else {
          x = shape.size.x() * Eigen::Vector3d(u(rng), u(rng), u(rng)) / std::sqrt(3.0);
        }
        const Eigen::Vector3d p = shape.link_T_shape * x;
        bool covered = false;
        for (const BodySphere& s : set.spheres)
          if (s.link == static_cast<int>(li) && (p - s.center).norm() <= s.radius + 1e-12) covered = true;
        EXPECT_TRUE(covered) << model.links()[li].name;
      }
    }
  }
}

TEST(BodySpheres, RejectsBadSpheres) {
  RobotModel model = test::pa10();
  std::vector<BodySphere> bad(1);
  bad[0].link = 99;
  bad[0].radius = 0.1;
  EXPECT_THROW(validateBodySpheres(model, bad), std::invalid_argument);
  bad[0].link = 2;
  bad[0].radius = -0.1;
  try {
    validateBodySpheres(model, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius = -0.1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(bodySpheresFromCollisionGeometry(model, 0.0), std::invalid_argument);
}

TEST(ClearanceQuery, GradientsMatchFiniteDifferences) {
  RobotModel model = buildRobotModel(test::paperSpec());
  const Scene scene = paperScene(model);
  ClearanceQuery query(model, scene);
  ClearanceQuery probe(model, scene);
  RobotData data(model);
  std::mt19937 rng(4);
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.1);
    model.forwardKinematics(data, q);
    query.evaluate(model, data);
    for (int i = 0; i < query.size(); ++i) {
      if (std::abs(query.value(i)) < 1e-3 || query.value(i) < 0.0) continue;  // skip kinks at contact/inside
      Eigen::VectorXd fd(7);
      for (int j = 0; j < 7; ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        model.forwardKinematics(data, qp);
        probe.evaluate(model, data);
        const double vp = probe.value(i);
        model.forwardKinematics(data, qm);
        probe.evaluate(model, data);
        fd[j] = (vp - probe.value(i)) / 2e-6;
      }
      EXPECT_LT((fd - query.gradient(i)).cwiseAbs().maxCoeff(), 1e-6) << query.describe(i);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

/// Two clearance queries on the paper's model and scene, to compare two ways of evaluating.
/// A step of the given length (rad) in a random direction of the 7 joints, drawn from n.
Eigen::VectorXd randomStep(std::mt19937& rng, std::normal_distribution<double>& n, double length) {
  Eigen::VectorXd dir(7);
  for (int j = 0; j < 7; ++j) dir[j] = n(rng);
  return dir * (length / dir.norm());
}

struct TwoPaperQueries {
  RobotModel model = buildRobotModel(test::paperSpec());
  Scene scene = paperScene(model);
  ClearanceQuery full{model, scene}, other{model, scene};
  RobotData data{model};
};

TEST(ClearanceQuery, CutoffKeepsTheMinimumExact) {
  TwoPaperQueries q;
  ClearanceQuery &full = q.full, &cut = q.other;
  RobotModel& model = q.model;
  RobotData& data = q.data;
  std::mt19937 rng(8);
  for (int trial = 0; trial < 30; ++trial) {
    model.forwardKinematics(data, test::randomConfiguration(model, rng, 0.1));
    full.evaluate(model, data);
    cut.evaluate(model, data, 0.1);
    for (int i = 0; i < full.size(); ++i) {
      EXPECT_LE(cut.value(i), full.value(i) + 1e-12);  // a lower bound when not refined
      if (full.value(i) < 0.1) {
        EXPECT_DOUBLE_EQ(cut.value(i), full.value(i));
      }
    }
    if (full.minValue() < 0.1) {
      EXPECT_DOUBLE_EQ(cut.minValue(), full.minValue());
    }
  }
}

TEST(ClearanceQuery, NearWithMinimaGivesTheFullEvaluationsMinima) {
  // The navigation function's nominal evaluation: evaluateNear's culling, with the minima a
  // log reports (of each kind, also beyond the cutoff) exactly as evaluate() gives them.
  TwoPaperQueries q;
  ClearanceQuery &full = q.full, &lazy = q.other;
  RobotModel& model = q.model;
  RobotData& data = q.data;
  std::mt19937 rng(11);
  int skipped = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double cutoff = trial % 2 == 0 ? 0.08 : 0.02;
    model.forwardKinematics(data, test::randomConfiguration(model, rng, 0.1));
    full.evaluate(model, data, cutoff);
    lazy.evaluateNearWithMinima(model, data, cutoff);
    for (ClearanceKind kind : {ClearanceKind::BodyObstacle, ClearanceKind::BodySurface, ClearanceKind::TipRegion,
                               ClearanceKind::TipObstacle}) {
      EXPECT_EQ(lazy.minValue(kind), full.minValue(kind)) << "trial " << trial;
      EXPECT_EQ(lazy.minima().of(kind), full.minValue(kind)) << "trial " << trial;  // the one-pass minima
    }
    EXPECT_EQ(lazy.minValue(), full.minValue());
    EXPECT_EQ(lazy.argmin(), full.argmin());
    for (int i = 0; i < full.size(); ++i) {
      if (std::isinf(lazy.value(i))) {
        ++skipped;
        EXPECT_GT(full.value(i), cutoff);  // only pairs beyond the cutoff are left out
        continue;
      }
      EXPECT_EQ(lazy.value(i), full.value(i));
      EXPECT_EQ(lazy.exact(i), full.exact(i));
      EXPECT_TRUE(lazy.gradient(i) == full.gradient(i));
    }
  }
  EXPECT_GT(skipped, 1000);  // it does cull (else it would be evaluate() under another name)
}

/// The pairs below the cutoff, in index order, are the near list every pass reports.
void expectNearList(const ClearanceQuery& q, double cutoff, const char* what) {
  std::vector<int> below;
  for (int i = 0; i < q.size(); ++i)
    if (q.value(i) < cutoff) below.push_back(i);
  ASSERT_EQ(q.nearCount(), static_cast<int>(below.size())) << what;
  for (int k = 0; k < q.nearCount(); ++k) EXPECT_EQ(q.nearPair(k), below[static_cast<std::size_t>(k)]) << what;
}

TEST(ClearanceQuery, MinimaCompletedLaterAreTheNearPassWithMinima) {
  // The minima on demand: evaluateNear now, π1's probe evaluated around it, completeMinima
  // afterwards. Against evaluateNearWithMinima at the same kinematics, every value, flag,
  // gradient, near list, minimum and argmin bit for bit; the probe sees the nominal pass
  // before its minima and still gives evaluate()'s near pairs.
  TwoPaperQueries q;
  ClearanceQuery &with = q.full, &later = q.other;
  ClearanceQuery probe(q.model, q.scene), full(q.model, q.scene);
  RobotData moved(q.model);
  std::mt19937 rng(29);
  std::normal_distribution<double> n(0.0, 1.0);
  int completed_pairs = 0;
  for (int path = 0; path < 8; ++path) {
    const Eigen::VectorXd q0 = test::randomConfiguration(q.model, rng, 0.1);
    const Eigen::VectorXd dir = randomStep(rng, n, 2e-3);
    for (int step = 0; step < 40; ++step) {
      const double cutoff = path % 2 == 0 ? 0.08 : 0.02;
      const Eigen::VectorXd qk = q0 + step * dir;
      q.model.forwardKinematics(q.data, qk);
      with.evaluateNearWithMinima(q.model, q.data, cutoff);
      later.evaluateNear(q.model, q.data, cutoff);
      EXPECT_TRUE(later.minimaPending());
      int before = 0;
      for (int i = 0; i < later.size(); ++i) before += std::isfinite(later.value(i)) ? 1 : 0;
      q.model.forwardKinematics(moved, qk + 1e-6 * dir / dir.norm());
      probe.evaluateAround(q.model, moved, cutoff, later);
      full.evaluate(q.model, moved, cutoff);
      for (int i = 0; i < full.size(); ++i) {
        if (full.value(i) < cutoff) {
          EXPECT_EQ(probe.value(i), full.value(i)) << full.describe(i);
        }
      }
      later.completeMinima(q.model, q.data);
      EXPECT_FALSE(later.minimaPending());
      for (int i = 0; i < later.size(); ++i) {
        completed_pairs += std::isfinite(later.value(i)) ? 1 : 0;
        EXPECT_EQ(later.value(i), with.value(i)) << "path " << path << ", step " << step << ", " << with.describe(i);
        EXPECT_EQ(later.exact(i), with.exact(i));
        EXPECT_TRUE(later.gradient(i) == with.gradient(i));
      }
      completed_pairs -= before;
      for (ClearanceKind kind : {ClearanceKind::BodyObstacle, ClearanceKind::BodySurface, ClearanceKind::TipRegion,
                                 ClearanceKind::TipObstacle}) {
        EXPECT_EQ(later.minima().of(kind), with.minima().of(kind));
      }
      EXPECT_EQ(later.minValue(), with.minValue());
      EXPECT_EQ(later.argmin(), with.argmin());
      expectNearList(later, cutoff, "evaluateNear + completeMinima");
      later.completeMinima(q.model, q.data);  // a second call changes nothing
      EXPECT_EQ(later.minValue(), with.minValue());
    }
  }
  EXPECT_GT(completed_pairs, 100);  // completing did evaluate pairs evaluateNear had left out
  // After evaluate() or evaluateAround() there is nothing to complete.
  full.completeMinima(q.model, moved);
  EXPECT_FALSE(full.minimaPending());
  EXPECT_FALSE(probe.minimaPending());
}

TEST(ClearanceQuery, NearAlongAMotionKeepsTheFullEvaluationsValues) {
  // Consecutive evaluations along a motion, as the controller's nominal evaluation runs:
  // evaluateNear reuses its last group bounds lowered by the distance moved. Against a
  // fresh evaluate() at every step: the same near pairs bit for bit and the same minima.
  TwoPaperQueries q;
  ClearanceQuery &full = q.full, &along = q.other;
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 1.0);
  int near_pairs = 0;
  for (int path = 0; path < 12; ++path) {
    const Eigen::VectorXd q0 = test::randomConfiguration(q.model, rng, 0.1);
    const Eigen::VectorXd dir = randomStep(rng, n, path % 3 == 0 ? 1e-4 : 3e-3);  // rad: tracking, a fast approach
    for (int step = 0; step < 150; ++step) {
      q.model.forwardKinematics(q.data, q0 + step * dir);
      full.evaluate(q.model, q.data, 0.08);
      along.evaluateNearWithMinima(q.model, q.data, 0.08);
      for (ClearanceKind kind : {ClearanceKind::BodyObstacle, ClearanceKind::BodySurface, ClearanceKind::TipRegion,
                                 ClearanceKind::TipObstacle}) {
        EXPECT_EQ(along.minima().of(kind), full.minValue(kind)) << "path " << path << ", step " << step;
      }
      EXPECT_EQ(along.minValue(), full.minValue());
      for (int i = 0; i < full.size(); ++i) {
        if (!(full.value(i) < 0.08)) continue;
        ++near_pairs;
        EXPECT_EQ(along.value(i), full.value(i)) << "path " << path << ", step " << step;
        EXPECT_TRUE(along.gradient(i) == full.gradient(i));
      }
      expectNearList(along, 0.08, "evaluateNearWithMinima along a motion");
    }
  }
  EXPECT_GT(near_pairs, 1000);
}

TEST(ClearanceQuery, AroundAReferenceGivesTheFullEvaluationsNearPairs) {
  // π1's shifted points: the reference is the nominal evaluation (with or without the
  // minima), the probe is evaluated a step away with the reference as its broad phase.
  // The oracle is a full evaluate() at the moved configuration: every pair below the cutoff
  // must come out bit for bit (so the navigation field does), and only pairs at or beyond
  // it may be left out. Steps from π1's 1e-6 rad to 0.3 rad, where groups come into reach.
  TwoPaperQueries q;
  ClearanceQuery &full = q.full, &reference = q.other;
  ClearanceQuery probe(q.model, q.scene), near(q.model, q.scene);
  RobotModel& model = q.model;
  RobotData moved(model);
  std::mt19937 rng(13);
  std::normal_distribution<double> n(0.0, 1.0);
  const double steps[] = {1e-6, 1e-3, 0.03, 0.3};
  int probe_evaluated = 0, near_evaluated = 0, below = 0;  // the former two at π1's steps (≤ 1e-3)
  for (int trial = 0; trial < 240; ++trial) {
    const double cutoff = trial % 2 == 0 ? 0.08 : 0.02;
    const Eigen::VectorXd q0 = test::randomConfiguration(model, rng, 0.1);
    model.forwardKinematics(q.data, q0);
    if (trial % 3 == 0) {
      reference.evaluateNear(model, q.data, cutoff);
    } else {
      reference.evaluateNearWithMinima(model, q.data, cutoff);
    }
    Eigen::VectorXd dir(7);
    for (int j = 0; j < 7; ++j) dir[j] = n(rng);
    const Eigen::VectorXd q1 = q0 + steps[trial % 4] * dir / dir.norm();
    model.forwardKinematics(moved, q1);
    full.evaluate(model, moved, cutoff);
    probe.evaluateAround(model, moved, cutoff, reference);
    near.evaluateNear(model, moved, cutoff);
    for (int i = 0; i < full.size(); ++i) {
      if (steps[trial % 4] <= 1e-3) {
        probe_evaluated += std::isfinite(probe.value(i)) ? 1 : 0;
        near_evaluated += std::isfinite(near.value(i)) ? 1 : 0;
      }
      if (full.value(i) < cutoff) {
        ++below;
        EXPECT_EQ(probe.value(i), full.value(i)) << "trial " << trial << ", " << full.describe(i);
        EXPECT_EQ(probe.exact(i), full.exact(i));
        EXPECT_TRUE(probe.gradient(i) == full.gradient(i));
      } else {
        EXPECT_GE(probe.value(i), cutoff) << "trial " << trial << ", " << full.describe(i);
        if (std::isinf(probe.value(i))) {
          EXPECT_TRUE(probe.gradient(i).isZero(0.0));
        }
      }
    }
    expectNearList(probe, cutoff, "evaluateAround");
    expectNearList(full, cutoff, "evaluate");
    expectNearList(reference, cutoff, "evaluateNear(WithMinima)");
  }
  EXPECT_GT(below, 500);                              // the comparison covers many near pairs
  EXPECT_LT(probe_evaluated, near_evaluated * 3 / 4) << probe_evaluated << " vs " << near_evaluated;  // rules out more (measured 1021 vs 1431)
}

TEST(ClearanceQuery, AroundFallsBackWithoutAUsableReference) {
  // A reference last evaluated by evaluate() (no broad phase to reuse), or the probe itself:
  // evaluateAround is evaluateNear then, pair for pair.
  TwoPaperQueries q;
  ClearanceQuery &reference = q.other, near(q.model, q.scene);
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    q.model.forwardKinematics(q.data, test::randomConfiguration(q.model, rng, 0.1));
    reference.evaluate(q.model, q.data, 0.08);
    q.full.evaluateAround(q.model, q.data, 0.08, trial % 2 == 0 ? reference : q.full);
    near.evaluateNear(q.model, q.data, 0.08);
    for (int i = 0; i < near.size(); ++i) {
      EXPECT_EQ(q.full.value(i), near.value(i));
      EXPECT_TRUE(q.full.gradient(i) == near.gradient(i));
    }
  }
}

TEST(ClearanceQuery, PairsAndExclusions) {
  RobotModel model = test::pa10();
  const Scene scene = paperScene(model);
  ClearanceQuery query(model, scene);
  int surface_pairs = 0, regions = 0;
  for (int i = 0; i < query.size(); ++i) {
    const ClearancePair& p = query.pair(i);
    if (p.kind == ClearanceKind::BodySurface) {
      ++surface_pairs;
      const int link = scene.body_spheres[static_cast<std::size_t>(p.sphere)].link;
      EXPECT_LT(model.links()[static_cast<std::size_t>(link)].joints_before, 7);
    }
    if (p.kind == ClearanceKind::TipRegion) ++regions;
  }
  EXPECT_GT(surface_pairs, 10);
  EXPECT_EQ(regions, 2);
}

TEST(ClearanceQuery, EvaluateAllocatesNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP();
  RobotModel model = test::pa10();
  const Scene scene = paperScene(model);
  ClearanceQuery query(model, scene), probe(model, scene);
  RobotData data(model);
  model.forwardKinematics(data, Eigen::VectorXd::Constant(7, 0.4));
  test::AllocationCounter counter;
  query.evaluate(model, data);
  query.evaluate(model, data, 0.1);
  query.evaluateNearWithMinima(model, data, 0.08);
  probe.evaluateAround(model, data, 0.08, query);
  probe.evaluateAround(model, data, 0.08, query);
  query.evaluateNear(model, data, 0.08);
  query.completeMinima(model, data);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(query.minValue()));
}

}  // namespace
}  // namespace surfctl
