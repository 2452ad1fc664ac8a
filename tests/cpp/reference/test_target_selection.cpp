// How solveSurfaceTarget picks among its feasible candidates (docs/reference.md §3): the
// shortest saturated travel time T = max_i |q_i − seed_i| / u_max,i from the caller's seed,
// never a candidate that misses a margin threshold. Each candidate's T and feasibility are
// recomputed here from its q (the joint limits, a fresh ClearanceQuery), not read from the
// solver's own bookkeeping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/reference/surface_ik.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

struct Paper {
  RobotModel model;
  Scene scene;
  BeltZone belt;
  Eigen::VectorXd q0;  ///< the start configuration (the IK of paper.toml's start tool point)
};

Paper paper() {
  const ScenarioSpec& spec = test::paperSpec();
  RobotModel model = buildRobotModel(spec);
  Scene scene = buildScene(spec, model, buildSurface(spec));
  BeltZone belt(*scene.surface, spec.task.delta, spec.epsD(), scene.tip_radius);
  const Eigen::Vector3d p = *spec.task.start_tool_position;
  const Eigen::VectorXd q0 = solveToolTarget(model, scene, p, -scene.surface->project(p).normal).q;
  return Paper{model, scene, belt, q0};
}

double travelTime(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& from) {
  double t = 0.0;
  for (int i = 0; i < model.dof(); ++i) t = std::max(t, std::abs(q[i] - from[i]) / model.velocityLimit()[i]);
  return t;
}

/// The thresholds of `options`, checked from q alone.
bool meetsMargins(const Paper& s, const Eigen::VectorXd& q, const SurfaceIkOptions& options) {
  for (int i = 0; i < s.model.dof(); ++i) {
    if (q[i] < s.model.positionLower()[i] + options.joint_margin) return false;
    if (q[i] > s.model.positionUpper()[i] - options.joint_margin) return false;
  }
  ClearanceQuery query(s.model, s.scene);
  RobotData data(s.model);
  s.model.forwardKinematics(data, q);
  query.evaluate(s.model, data);
  return query.minValue() >= options.clearance_margin;
}

/// The smallest travel time from `from` among the converged candidates that meet the thresholds.
double minFeasibleTravel(const Paper& s, const SurfaceIkResult& r, const SurfaceIkOptions& options,
                         const Eigen::VectorXd& from) {
  double best = std::numeric_limits<double>::infinity();
  for (const SurfaceIkCandidate& c : r.candidates) {
    if (c.converged && meetsMargins(s, c.q, options)) best = std::min(best, travelTime(s.model, c.q, from));
  }
  return best;
}

TEST(TargetSelection, PaperTargetHasTheShortestTravelTimeAmongFeasibleCandidates) {
  const Paper s = paper();
  const Eigen::Vector3d target = test::paperSpec().task.target;
  const SurfaceIkOptions options;
  const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, target, s.q0, options);
  SurfaceIkOptions by_margin;
  by_margin.selection = TargetSelection::Margin;
  const SurfaceIkResult m = solveSurfaceTarget(s.model, s.scene, s.belt, target, s.q0, by_margin);

  const double t = travelTime(s.model, r.q, s.q0);
  std::printf("[ IK ] paper target: T = %.4f s (candidate %s seed %d) vs %.4f s by margin; %zu candidates\n", t,
              r.travel_descent ? "travel-descent" : "margin-descent", r.seed_index, travelTime(s.model, m.q, s.q0),
              r.candidates.size());
  EXPECT_NEAR(r.travel_time, t, 1e-12);
  EXPECT_TRUE(meetsMargins(s, r.q, options));
  EXPECT_LE(t, minFeasibleTravel(s, r, options, s.q0) + 1e-9);
  // The travel-time candidate is one more than the seeds (the caller's seed with the travel descent).
  EXPECT_EQ(static_cast<int>(r.candidates.size()), r.seeds_tried + 1);
  EXPECT_EQ(static_cast<int>(m.candidates.size()), m.seeds_tried);
  // The margin rule keeps the largest score; the travel rule is never slower than it.
  EXPECT_LE(t, travelTime(s.model, m.q, s.q0) + 1e-9);
  for (const SurfaceIkCandidate& c : m.candidates) {
    if (c.feasible) {
      EXPECT_LE(c.score, std::min(m.min_normalized_joint_margin, m.min_clearance / 0.10) + 1e-12);
    }
  }
  // Regression bounds near the measured values (2026-12-15: T = 2.339 s by travel, 2.381 s by
  // margin; j2's 1.40 rad at 0.6 rad/s is most of either).
  EXPECT_LE(t, 2.35);
  EXPECT_GE(travelTime(s.model, m.q, s.q0), 2.37);
}

TEST(TargetSelection, ACandidateMissingAThresholdIsNeverChosen) {
  const Paper s = paper();
  const Eigen::Vector3d target = test::paperSpec().task.target;
  const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, target, s.q0);
  // Seed the solver with its feasible candidate of the smallest joint margin: the travel
  // candidate then stays there (T ≈ 0), so it wins with that small margin ...
  const SurfaceIkCandidate* thin = nullptr;
  for (const SurfaceIkCandidate& c : r.candidates) {
    if (c.feasible && (!thin || c.min_joint_margin < thin->min_joint_margin)) thin = &c;
  }
  ASSERT_NE(thin, nullptr);
  const Eigen::VectorXd seed = thin->q;
  const SurfaceIkResult near = solveSurfaceTarget(s.model, s.scene, s.belt, target, seed);
  std::printf("[ IK ] seeded at the thinnest candidate (margin %.3f rad): T = %.3g s, margin %.3f rad\n",
              thin->min_joint_margin, near.travel_time, near.min_joint_margin);
  EXPECT_LE(near.travel_time, 0.05);
  // ... and a joint-margin threshold just above it must move the choice to another candidate,
  // the fastest of those that meet it. The candidates do not depend on the threshold (it only
  // ranks them): the same list, so the choice is the only thing that can change.
  SurfaceIkOptions strict;
  strict.joint_margin = near.min_joint_margin + 1e-3;
  int still_feasible = 0;
  for (const SurfaceIkCandidate& c : near.candidates) still_feasible += c.converged && meetsMargins(s, c.q, strict);
  ASSERT_GT(still_feasible, 0) << "no candidate meets the raised threshold: the test needs one";
  const SurfaceIkResult t = solveSurfaceTarget(s.model, s.scene, s.belt, target, seed, strict);
  ASSERT_EQ(t.candidates.size(), near.candidates.size());
  for (std::size_t i = 0; i < t.candidates.size(); ++i) {
    EXPECT_EQ((t.candidates[i].q - near.candidates[i].q).cwiseAbs().maxCoeff(), 0.0) << "candidate " << i;
  }
  EXPECT_GT((t.q - near.q).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GE(t.min_joint_margin, strict.joint_margin);
  EXPECT_TRUE(meetsMargins(s, t.q, strict));
  EXPECT_LE(travelTime(s.model, t.q, seed), minFeasibleTravel(s, t, strict, seed) + 1e-9);
  EXPECT_GT(t.travel_time, near.travel_time);  // a stricter threshold cannot make it faster
  // A clearance threshold above every candidate's clearance: nothing may be chosen.
  SurfaceIkOptions clear;
  double max_clearance = 0.0;
  for (const SurfaceIkCandidate& c : near.candidates) max_clearance = std::max(max_clearance, c.min_clearance);
  clear.clearance_margin = max_clearance + 1e-3;
  EXPECT_THROW(solveSurfaceTarget(s.model, s.scene, s.belt, target, seed, clear), std::runtime_error);
}

TEST(TargetSelection, WithoutASeedTheMarginRuleApplies) {
  const Paper s = paper();
  const Eigen::Vector3d target = test::paperSpec().task.target;
  const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, target);
  SurfaceIkOptions by_margin;
  by_margin.selection = TargetSelection::Margin;
  const SurfaceIkResult m = solveSurfaceTarget(s.model, s.scene, s.belt, target, Eigen::VectorXd(), by_margin);
  EXPECT_EQ((r.q - m.q).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(r.travel_time, 0.0);
  EXPECT_EQ(static_cast<int>(r.candidates.size()), r.seeds_tried);
}

TEST(TargetSelection, RejectsANegativeTravelGain) {
  const Paper s = paper();
  SurfaceIkOptions bad;
  bad.travel_gain = -1.0;
  try {
    solveSurfaceTarget(s.model, s.scene, s.belt, test::paperSpec().task.target, s.q0, bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("travel_gain = -1, expected >= 0"), std::string::npos) << e.what();
  }
}

TEST(TargetSelection, WhereNoCandidateIsFeasibleTheSolverSearchesMoreSeedsAndSaysHowMany) {
  const Paper s = paper();
  const Eigen::Vector3d target = test::paperSpec().task.target;
  SurfaceIkOptions options;
  options.joint_margin = 1.7;  // more than j2's half range (1.6 rad): no configuration keeps it
  options.generated_seeds = 4;
  try {
    solveSurfaceTarget(s.model, s.scene, s.belt, target, s.q0, options);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    // The caller's seed and 4 generated ones, then batches of 8 while a batch improves.
    EXPECT_NE(m.find("generated after the first 5, until a batch no longer improved"), std::string::npos) << m;
    EXPECT_NE(m.find("margin"), std::string::npos) << m;
    EXPECT_NE(m.find("the least violation of the"), std::string::npos) << m;
  }
  options.max_generated_seeds = 4;  // no search beyond the generated seeds
  try {
    solveSurfaceTarget(s.model, s.scene, s.belt, target, s.q0, options);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("from 5 seeds; best candidate"), std::string::npos) << e.what();
  }
  // A feasible set as large as min_feasible needs no search: the paper's target as before.
  const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, target, s.q0);
  EXPECT_EQ(r.seeds_tried, 17);
  EXPECT_GE(r.feasible_seeds, SurfaceIkOptions().min_feasible);
}

}  // namespace
}  // namespace surfctl
