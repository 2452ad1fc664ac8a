// The joint-rate limit at the physics rate: the log's max_substep_velocity_ratio (the plant's
// state after every sub-step), what RunSummary makes of it, and that unlogged periods
// (log_every > 1) still count.
#include <gtest/gtest.h>

#include <algorithm>

#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

// Through the approach, the first contact and half a second of pressing.
constexpr int kSteps = 1150;

PaperScenario shortPaperRun(int log_every) {
  PaperScenario s = makePaperScenario(test::dataPath("pa10.urdf"));
  s.options.max_steps = kSteps;
  s.options.log_every = log_every;
  // Five ODE sub-steps, not paper.toml's one: what happens inside a period is the subject, and
  // one explicit step per period has no inside (docs/plant.md §9).
  s.options.ode.substeps = 5;
  return s;
}

TEST(SubstepRates, TheSubstepMaximumBoundsTheSampledRatesAndIsTheSummarysFigure) {
  const PaperScenario s = shortPaperRun(1);
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  sim.run();
  const SimulationLog& log = sim.log();
  ASSERT_EQ(log.size, kSteps);
  ASSERT_GE(sim.contactStep(), 0);
  double sampled = 0.0, substep = 0.0, above = 0.0;
  for (int k = 0; k < log.size; ++k) {
    EXPECT_GE(log.max_substep_velocity_ratio[k], log.max_velocity_ratio[k]);
    // The next row's state is the last sub-step of this row's period.
    if (k + 1 < log.size) {
      EXPECT_GE(log.max_substep_velocity_ratio[k], log.max_velocity_ratio[k + 1]);
    }
    sampled = std::max(sampled, log.max_velocity_ratio[k]);
    substep = std::max(substep, log.max_substep_velocity_ratio[k]);
    above = std::max(above, log.max_substep_velocity_ratio[k] - log.max_velocity_ratio[k]);
  }
  const RunSummary summary = summarizeRun(sim, s.summaryOptions());
  EXPECT_EQ(summary.max_joint_velocity_ratio, substep);
  EXPECT_LE(substep, 0.99);   // the paper's approach runs saturated at (1 − 2 %) u_max: measured 0.9804
  EXPECT_GT(above, 0.0);      // the sub-steps see rates the 400 Hz samples do not
  std::printf("[ substep ] sampled max %.6f, sub-step max %.6f, largest excess of a period over its start %.2e\n",
              sampled, substep, above);
}

TEST(SubstepRates, UnloggedPeriodsStillCount) {
  const PaperScenario every = shortPaperRun(1), sparse = shortPaperRun(7);
  Simulation a(every.model, every.scene, every.belt, every.plan, every.params, every.options, every.q0);
  Simulation b(sparse.model, sparse.scene, sparse.belt, sparse.plan, sparse.params, sparse.options, sparse.q0);
  a.run();
  b.run();
  ASSERT_EQ(b.log().size, (kSteps + 6) / 7);
  // Row j of the sparse log covers periods 7j .. 7j + 6 of the full one (the runs are identical).
  for (int j = 0; j < b.log().size; ++j) {
    double expected = 0.0;
    for (int k = 7 * j; k < std::min(7 * j + 7, kSteps); ++k) expected = std::max(expected, a.log().max_substep_velocity_ratio[k]);
    ASSERT_EQ(b.log().max_substep_velocity_ratio[j], expected) << "row " << j;
  }
  EXPECT_EQ(summarizeRun(a, every.summaryOptions()).max_joint_velocity_ratio,
            summarizeRun(b, sparse.summaryOptions()).max_joint_velocity_ratio);
}

TEST(SubstepRates, ACrossingAtTheSubstepsIsAnEventAndFailsTheClaim) {
  // Without the rate guard backstepping overshoots u_max while the approach saturates
  // (docs/navigation.md §3): the event and the claim come from the sub-step rates.
  PaperScenario s = shortPaperRun(1);
  s.params.rate_guard = false;
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  sim.run();
  const RunSummary summary = summarizeRun(sim, s.summaryOptions());
  EXPECT_GT(summary.max_joint_velocity_ratio, 1.0);
  const auto claim = std::find_if(summary.claims.begin(), summary.claims.end(),
                                  [](const Claim& c) { return c.name == "max_joint_velocity_ratio"; });
  ASSERT_NE(claim, summary.claims.end());
  EXPECT_EQ(claim->status, ClaimStatus::Fail);
  double worst_event = 0.0;
  int events = 0;
  for (const SimEvent& e : sim.events()) {
    if (e.type != SimEventType::VelocityLimit) continue;
    ++events;
    worst_event = std::max(worst_event, e.value);
    // Reported at the step whose period crossed, with that joint's ratio (the row: every joint).
    EXPECT_LE(e.value, sim.log().max_substep_velocity_ratio[e.step]);
    EXPECT_GT(e.value, 1.0);
  }
  EXPECT_GE(events, 1);
  EXPECT_GT(worst_event, 1.0);
}

}  // namespace
}  // namespace surfctl
