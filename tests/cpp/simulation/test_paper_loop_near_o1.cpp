// The paper scenario's loop passes O1 within its influence distance, as the paper's Fig. 4
// path passes an obstacle (docs/scenario.md §5): a whole run on the ODE plant with the
// rate-aware time scaling. The same loop with the uniform scaling needs 49.9 s
// (tests/cpp/reference/test_rate_aware_scaling.cpp); here it runs in 18.6 s, starts 0.19 m
// from the stabilization target (Fig. 6) and keeps every claim.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

TEST(PaperLoopNearO1, RateAwareLoopPassingO1KeepsEveryClaimAndTracksFrom019m) {
  const ScenarioSpec& spec = test::paperSpec();
  ASSERT_EQ(spec.task.path.time_scaling, "rate_aware");
  const BuiltScenario built = buildScenario(spec);
  auto sim = makeSimulation(built);
  sim->run();
  ASSERT_TRUE(sim->finished()) << sim->stopReason();
  const RunSummary s = summarizeRun(*sim, built.summaryOptions());
  const SimulationLog& log = sim->log();
  double obstacle = INFINITY;
  for (int k = 0; k < log.size; ++k) obstacle = std::min(obstacle, log.min_obstacle_clearance[k]);
  std::printf("loop near O1: T = %.2f s, contact at step %d, track error %.4f m -> %.2e m (second half), force "
              "%.5f N, obstacle clearance %.4f m, rows %d\n",
              built.lifted->duration, s.contact_step, s.track_error_initial, s.track_error_max_second_half,
              s.track_force_mean, obstacle, log.size);
  for (const Claim& c : s.claims) {
    EXPECT_EQ(c.status, ClaimStatus::Pass) << c.name << " = " << c.value << " (" << c.threshold << ")";
  }
  EXPECT_LT(obstacle, 0.1);  // inside O1's influence distance, where φ_B's barrier acts
  EXPECT_NEAR(s.track_error_initial, 0.19, 5e-3);
  EXPECT_LE(s.track_error_max_second_half, 1e-2);
  // Regression bounds near the measured values: 18.58 s, 0.1899 m, 1.06e-5 m, 0.0233 m.
  EXPECT_LE(built.lifted->duration, 19.5);
  EXPECT_LE(s.track_error_max_second_half, 5e-5);
  EXPECT_GE(obstacle, 0.02);
  // The plan carries u(t); a plan whose path is removed in code still validates, a table of
  // the wrong length does not.
  ASSERT_EQ(built.plan.path_parameter.size(), built.plan.path->sampleCount());
  TaskPlan plan = built.plan;
  plan.path.reset();
  EXPECT_NO_THROW(plan.validate(built.model.dof()));
  plan = built.plan;
  plan.path_parameter.conservativeResize(plan.path_parameter.size() - 1);
  EXPECT_THROW(plan.validate(built.model.dof()), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
