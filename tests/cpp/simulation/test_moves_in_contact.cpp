// Moves in contact and the nearest approach (docs/navigation.md §4.2): whole runs of the paper
// scenario's robot on the ODE plant (dynamic controller). A move between two points on either
// side of a region goes around it — the logged tip keeps the clearance margin from the region,
// every claim of the run holds and the force is held; "nearest" lands at the surface point
// nearest the start, then moves in contact to the target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "surfctl/reference/surface_route.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

/// The paper's spec without its path, with a short stabilization.
ScenarioSpec pointSpec() {
  ScenarioSpec s = test::paperSpec();
  s.task.stabilize_duration = 1.0;
  s.task.path = PathSpec{};
  return s;
}

/// What a run did in its Move rows.
struct MoveRun {
  RunSummary summary;
  int move_rows = 0;
  double min_region_clearance = INFINITY;  ///< m, logged, over the Move rows
  double max_force_deviation = 0.0;        ///< N, |F − F_d| over the Move rows
  double max_error = 0.0;                  ///< m, tool vs the route's point, over the Move rows
  double end_error = NAN;                  ///< m, tool vs the last move's end at the last Move row
  double landing_error = NAN;              ///< m, tool vs the landing target at the last Stabilize row
  int contact_step = -1;
};

MoveRun runMoves(const BuiltScenario& built) {
  auto sim = makeSimulation(built);
  sim->run();
  EXPECT_TRUE(sim->finished()) << sim->stopReason();
  MoveRun r;
  r.summary = summarizeRun(*sim, built.summaryOptions());
  r.contact_step = sim->contactStep();
  const SimulationLog& log = sim->log();
  int last_move = -1, last_stabilize = -1;
  for (int k = 0; k < log.size; ++k) {
    if (log.phase[k] == static_cast<int>(TaskPhase::Stabilize)) last_stabilize = k;
    if (log.phase[k] != static_cast<int>(TaskPhase::Move)) continue;
    ++r.move_rows;
    last_move = k;
    r.min_region_clearance = std::min(r.min_region_clearance, log.min_region_clearance[k]);
    r.max_force_deviation = std::max(r.max_force_deviation, std::abs(log.normal_force[k] - built.desired_force));
    r.max_error = std::max(r.max_error, (log.tool.col(k) - log.target.col(k)).norm());
  }
  if (last_move >= 0) {
    const Eigen::Vector2d end = built.moves.back().to;
    r.end_error = (log.tool.col(last_move) - built.belt.tipCenterAt(end.x(), end.y(), built.belt.delta())).norm();
  }
  if (last_stabilize >= 0) r.landing_error = (log.tool.col(last_stabilize) - log.target.col(last_stabilize)).norm();
  return r;
}

void expectEveryClaim(const RunSummary& s) {
  for (const Claim& c : s.claims) {
    EXPECT_NE(c.status, ClaimStatus::Fail) << c.name << " = " << c.value << " (" << c.threshold << ")";
  }
}

/// A region of radius 0.07 m added halfway between the target and a point 0.46 rad to its
/// left on the front of the ellipsoid (where the paper's loop runs), its centre 0.02 m under
/// the surface: the straight move from the target to that point crosses it.
Eigen::Vector2d withARegionInTheWay(ScenarioSpec& spec) {
  const BuiltScenario plain = buildScenario(spec);
  const Eigen::Vector2d t = plain.target.params, to = t - Eigen::Vector2d(0.46, 0.0), mid = 0.5 * (t + to);
  const Surface& surface = plain.belt.surface();
  spec.regions.push_back(RegionSpec{surface.point(mid.x(), mid.y()) - 0.02 * surface.normal(mid.x(), mid.y()), 0.07});
  return to;
}

TEST(MovesInContact, AMoveAcrossARegionGoesAroundItHoldingTheForce) {
  ScenarioSpec spec = pointSpec();
  const Eigen::Vector2d to = withARegionInTheWay(spec);
  spec.task.moves = {MoveSpec{to, 0.5}};
  const BuiltScenario built = buildScenario(spec);
  ASSERT_EQ(built.moves.size(), 1u);
  ASSERT_EQ(built.plan.moves.size(), 1u);
  // The straight segment crosses the new region (index 3); the route goes around it.
  const Eigen::Vector2d from = built.target.params;
  double straight = INFINITY;
  for (int k = 0; k <= 1000; ++k) {
    const Eigen::Vector2d s = from + (to - from) * (k / 1000.0);
    straight = std::min(straight, built.scene.regions[3].clearance(built.belt.tipCenterAt(s.x(), s.y(),
                                                                                           built.belt.delta()),
                                                                   built.scene.tip_radius).value);
  }
  ASSERT_LT(straight, 0.0);
  EXPECT_GT(built.moves[0].route.grid_nodes, 0);
  const MoveRun r = runMoves(built);
  std::printf("around a region: (%.3f, %.3f) -> (%.3f, %.3f), straight clearance %.3f m, route %zu waypoints, "
              "%.2f s, %d rows; logged region clearance >= %.4f m, max error %.2e m, end error %.2e m, max |F - F_d| "
              "%.3f N\n",
              from.x(), from.y(), to.x(), to.y(), straight, built.moves[0].route.path->waypoints().size(),
              built.moves[0].lifted.duration, r.move_rows, r.min_region_clearance, r.max_error, r.end_error,
              r.max_force_deviation);
  expectEveryClaim(r.summary);
  EXPECT_GT(r.move_rows, 0);
  // The margin of the plan (0.02 m) less the tracking error.
  EXPECT_GE(r.min_region_clearance, 0.02 - r.max_error);
  EXPECT_LE(r.max_error, 0.005);
  EXPECT_LE(r.end_error, 0.002);
  EXPECT_LE(r.max_force_deviation, 0.1 * spec.task.desired_force);
}

TEST(MovesInContact, AMoveIntoARegionIsRefusedNamingTheMoveAndTheRegion) {
  ScenarioSpec spec = pointSpec();
  const BuiltScenario plain = buildScenario(spec);
  spec.task.moves = {MoveSpec{plain.belt.surface().project(plain.scene.regions[1].center()).params, 0.5}};
  const std::string e = test::buildError(spec);
  EXPECT_NE(e.find("task.moves[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("region 1"), std::string::npos) << e;
}

TEST(MovesInContact, NearestApproachIsRefusedWhereTheArmCannotMakeTheMove) {
  // From the paper's start the landing lies in a pocket on the left of the ellipsoid that
  // regions 0 and 2 and the s1 seam close but for a gap between the two regions; every route
  // through the gap takes the forearm (link5) under O1, 0.0193-0.0196 m from it (margin
  // 0.02 m). The re-planning keeps the tip out of where that happened until the keep-outs
  // and the regions enclose the landing, and the refusal names them all.
  ScenarioSpec spec = pointSpec();
  spec.task.approach = "nearest";
  const std::string e = test::buildError(spec);
  EXPECT_NE(e.find("task.approach: the move from"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot be planned: no route in contact"), std::string::npos) << e;
  EXPECT_NE(e.find("enclosed by region 0, region 2, the arm's body ('link5/"), std::string::npos) << e;
  EXPECT_NE(e.find("x obstacle 0' at (s1, s2) = "), std::string::npos) << e;
  EXPECT_NE(e.find("(after 3 re-plans around the arm's body"), std::string::npos) << e;
}

TEST(MovesInContact, NearestApproachLandsNearTheStartThenMovesToTheTarget) {
  // A start to the right of the paper's target, 0.165 m off the surface.
  ScenarioSpec spec = pointSpec();
  spec.task.approach = "nearest";
  spec.task.start_tool_position = Eigen::Vector3d(0.62, -0.32, 0.0);
  const BuiltScenario built = buildScenario(spec);
  ASSERT_TRUE(built.landing);
  ASSERT_EQ(built.moves.size(), 1u);
  EXPECT_EQ(built.moves[0].field, "task.approach");
  // The landing is the surface point nearest the start's tool point.
  RobotData data(built.model);
  built.model.forwardKinematics(data, built.q0);
  const Eigen::Vector3d start_tip = built.model.toolPoint(data);
  const Eigen::Vector3d nearest = built.belt.surface().project(start_tip).point;
  const Eigen::Vector2d lp = built.landing->params;
  EXPECT_LE((built.belt.surface().point(lp.x(), lp.y()) - nearest).norm(), 1e-6);
  EXPECT_LE((built.moves[0].to - built.target.params).norm(), 1e-12);
  const MoveRun r = runMoves(built);
  std::printf("nearest: start tip %.3f m from the surface, contact at step %d, landing error %.2e m, move of %.2f s, "
              "max error %.2e m, end error %.2e m, max |F - F_d| %.3f N\n",
              (start_tip - nearest).norm(), r.contact_step, r.landing_error, built.moves[0].lifted.duration,
              r.max_error, r.end_error, r.max_force_deviation);
  expectEveryClaim(r.summary);
  // The plan refuses a move that does not start where the stage before it ends, or a negative hold.
  TaskPlan bad = built.plan;
  bad.moves[0].hold = -1.0;
  EXPECT_THROW(bad.validate(built.model.dof()), std::invalid_argument);
  bad = built.plan;
  bad.q_target[0] += 0.01;
  try {
    bad.validate(built.model.dof());
    ADD_FAILURE() << "a move away from q_target was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("moves[0] starts 0.01"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("away from where the stabilization (q_target) ends"), std::string::npos)
        << e.what();
  }
  EXPECT_GE(r.contact_step, 0);
  EXPECT_LE(r.contact_step, 190);     // measured 168 from above the landing (the direct approach from the paper's start: 934)
  EXPECT_LE(r.landing_error, 0.002);  // it stabilized at the nearest point first
  EXPECT_LE(r.end_error, 0.002);      // and reached the target
  EXPECT_LE(r.max_force_deviation, 0.1 * spec.task.desired_force);
}

TEST(MovesInContact, TheWholeChainNearestLandingMoveThenThePathWithItsLeadIn) {
  // approach → stabilize at the nearest point → move to the target → the paper's loop, which
  // starts 0.19 m away (lead-in) → done. This run also caught the route parameter rounding to
  // 1 + 2e-16 at the end of a move (a throw inside step()).
  ScenarioSpec spec = test::paperSpec();  // with the paper's 4 s stabilization and hold
  spec.task.approach = "nearest";
  spec.task.start_tool_position = Eigen::Vector3d(0.62, -0.32, 0.0);
  const BuiltScenario built = buildScenario(spec);
  ASSERT_EQ(built.moves.size(), 1u);
  auto sim = makeSimulation(built);
  sim->run();
  ASSERT_TRUE(sim->finished()) << sim->stopReason();
  const RunSummary summary = summarizeRun(*sim, built.summaryOptions());
  std::printf("whole chain: contact at step %d, track error initial %.4f m, second half max %.2e m, track force "
              "mean %.5f N\n", summary.contact_step, summary.track_error_initial, summary.track_error_max_second_half,
              summary.track_force_mean);
  expectEveryClaim(summary);
  EXPECT_NEAR(summary.track_error_initial, 0.19, 0.005);  // the loop's start from the target
  EXPECT_LE(summary.track_error_max_second_half, 1e-4);
}

}  // namespace
}  // namespace surfctl
