// SurfaceTaskController's phases on whole runs of the paper scenario (double-integrator
// plant: the dynamic controller's own loop, fast), the paper's cross term closed loop on
// the ODE plant, and regression bounds near today's measured values beside the paper's.
#include <gtest/gtest.h>

#include <cmath>

#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

const PaperScenario& paper() {
  static const PaperScenario s = makePaperScenario(test::dataPath("pa10.urdf"));
  return s;
}

struct PhaseSpan {
  int first = -1, last = -1;
  int count() const { return first < 0 ? 0 : last - first + 1; }
};

PhaseSpan span(const SimulationLog& log, TaskPhase phase) {
  PhaseSpan s;
  for (int k = 0; k < log.size; ++k) {
    if (log.phase[k] != static_cast<int>(phase)) continue;
    if (s.first < 0) s.first = k;
    s.last = k;
  }
  return s;
}

TEST(TaskPhases, ApproachStabilizeTrackDoneInOrderWithTheirDurations) {
  const PaperScenario& s = paper();
  SimulationOptions options = s.options;
  options.plant = PlantKind::DoubleIntegrator;
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, options, s.q0);
  sim.run();
  ASSERT_TRUE(sim.finished()) << sim.stopReason();
  const SimulationLog& log = sim.log();
  const double T = options.ode.period;
  const PhaseSpan a = span(log, TaskPhase::Approach), st = span(log, TaskPhase::Stabilize),
                  tr = span(log, TaskPhase::Track), done = span(log, TaskPhase::Done);
  ASSERT_GT(a.count(), 0);
  ASSERT_GT(st.count(), 0);
  ASSERT_GT(tr.count(), 0);
  // The phases follow each other without gaps or returns.
  EXPECT_EQ(a.first, 0);
  EXPECT_EQ(st.first, a.last + 1);
  EXPECT_EQ(tr.first, st.last + 1);
  EXPECT_EQ(a.count() + st.count() + tr.count() + done.count(), log.size);
  // Stabilize begins at the step where the tip entered the belt zone (mode B).
  EXPECT_EQ(st.first, sim.modeSwitchStep());
  for (int k = st.first; k < log.size; ++k) ASSERT_EQ(log.mode[k], static_cast<int>(NavigationMode::B)) << k;
  // Stabilize lasts its duration; Track the path's duration plus the settle time.
  EXPECT_NEAR(st.count() * T, s.plan.stabilize_duration, 1.5 * T);
  EXPECT_NEAR(tr.count() * T, s.plan.trackDuration() + s.plan.track_settle, 1.5 * T);
  // One PhaseChange event per transition, in order.
  std::vector<int> changes;
  for (const SimEvent& e : sim.events()) {
    if (e.type == SimEventType::PhaseChange) changes.push_back(e.index);
  }
  const std::vector<int> expected{static_cast<int>(TaskPhase::Stabilize), static_cast<int>(TaskPhase::Track),
                                  static_cast<int>(TaskPhase::Done)};
  EXPECT_EQ(changes, expected);
}

TEST(TaskPhases, WithoutAPathStabilizeIsFollowedByDone) {
  const PaperScenario& s = paper();
  SimulationOptions options = s.options;
  options.plant = PlantKind::DoubleIntegrator;
  TaskPlan plan = s.plan;
  plan.path.reset();
  plan.stabilize_duration = 1.0;
  Simulation sim(s.model, s.scene, s.belt, plan, s.params, options, s.q0);
  sim.run();
  ASSERT_TRUE(sim.finished()) << sim.stopReason();
  EXPECT_EQ(span(sim.log(), TaskPhase::Track).count(), 0);
  EXPECT_GT(span(sim.log(), TaskPhase::Stabilize).count(), 0);
  // Without a path both tracking claims are n/a (NaN), not failed; the obstacles and regions
  // are still there, so their claims apply. The same rule as surfctl.summarize.
  const RunSummary summary = summarizeRun(sim, s.summaryOptions());
  for (const Claim& c : summary.claims) {
    const bool tracking = c.name == "track_error_max_second_half" || c.name == "track_force_mean";
    EXPECT_EQ(c.status == ClaimStatus::NotApplicable, tracking) << c.name << ": " << toString(c.status);
    EXPECT_EQ(c.passed, c.status == ClaimStatus::Pass) << c.name;
    if (tracking) {
      EXPECT_TRUE(std::isnan(c.value)) << c.name;
    }
  }
  EXPECT_TRUE(std::isnan(summary.track_path_coverage));
  EXPECT_FALSE(std::isnan(summary.min_obstacle_clearance));
}

TEST(TaskPhases, AnApproachThatTakesTooLongStopsWithTheReason) {
  const PaperScenario& s = paper();
  SimulationOptions options = s.options;
  options.plant = PlantKind::DoubleIntegrator;
  TaskPlan plan = s.plan;
  plan.approach_timeout = 0.5;  // the approach takes ~2.4 s
  Simulation sim(s.model, s.scene, s.belt, plan, s.params, options, s.q0);
  sim.run();
  EXPECT_TRUE(sim.stopped());
  EXPECT_NE(sim.stopReason().find("approach"), std::string::npos) << sim.stopReason();
  bool timeout_event = false;
  for (const SimEvent& e : sim.events()) timeout_event |= e.type == SimEventType::ApproachTimeout;
  EXPECT_TRUE(timeout_event);
  EXPECT_EQ(span(sim.log(), TaskPhase::Stabilize).count(), 0);
}

TEST(TaskPhases, ResetRestartsTheApproach) {
  const PaperScenario& s = paper();
  SurfaceTaskController controller(s.model, s.scene, s.belt, s.plan, s.params);
  Eigen::VectorXd tau(7);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  const TaskDiagnostics first = controller.step(0.0, s.q0, zero, Eigen::Vector3d::Zero(), tau);
  EXPECT_EQ(first.phase, TaskPhase::Approach);
  // At the target configuration, inside the belt zone: the controller switches to B and stabilizes.
  controller.step(0.0025, s.plan.q_target, zero, Eigen::Vector3d::Zero(), tau);
  const TaskDiagnostics& at_target = controller.step(0.005, s.plan.q_target, zero, Eigen::Vector3d::Zero(), tau);
  EXPECT_EQ(at_target.phase, TaskPhase::Stabilize);
  controller.reset(1.0);
  const TaskDiagnostics& again = controller.step(1.0, s.q0, zero, Eigen::Vector3d::Zero(), tau);
  EXPECT_EQ(again.phase, TaskPhase::Approach);
  EXPECT_EQ(again.mode, NavigationMode::A);
}

// Whole-run figures, with the paper's bound and a regression bound near what is measured
// today (docs/scenario.md), so a change that makes the run worse but still inside the
// paper's bound is caught.
struct RunFigures {
  double max_ratio = 0.0, stabilize_error = NAN, stabilize_force = NAN, track_error_late = 0.0, track_force = NAN;
  double track_error_initial = NAN;
  int collisions = 0;
};

RunFigures figures(const Simulation& sim) {
  const SimulationLog& log = sim.log();
  RunFigures f;
  const PhaseSpan st = span(log, TaskPhase::Stabilize), tr = span(log, TaskPhase::Track);
  for (int k = 0; k < log.size; ++k) f.max_ratio = std::max(f.max_ratio, log.max_velocity_ratio[k]);
  if (st.count() > 0) {
    f.stabilize_error = (log.tool.col(st.last) - log.target.col(st.last)).norm();
    const int window = static_cast<int>(std::lround(1.0 / sim.options().ode.period));
    double sum = 0.0;
    int n = 0;
    for (int k = std::max(st.first, st.last - window + 1); k <= st.last; ++k, ++n) sum += log.normal_force[k];
    f.stabilize_force = sum / n;
  }
  if (tr.count() > 0) {
    double sum = 0.0;
    const int half = tr.first + tr.count() / 2;
    f.track_error_initial = (log.tool.col(tr.first) - log.target.col(tr.first)).norm();
    for (int k = tr.first; k <= tr.last; ++k) {
      sum += log.normal_force[k];
      if (k >= half) f.track_error_late = std::max(f.track_error_late, (log.tool.col(k) - log.target.col(k)).norm());
    }
    f.track_force = sum / tr.count();
  }
  for (const SimEvent& e : sim.events()) {
    if (e.type == SimEventType::Collision && e.index != static_cast<int>(PlantEventType::LinkLinkCollision)) {
      ++f.collisions;
    }
  }
  return f;
}

TEST(PaperRegression, DefaultRunStaysNearItsMeasuredFigures) {
  const PaperScenario& s = paper();
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  sim.run();
  ASSERT_TRUE(sim.finished()) << sim.stopReason();
  const RunFigures f = figures(sim);
  const double F_d = s.desired_force;
  std::printf("[ default ] max ratio %.4f, stabilize %.3g m / %.5f N, track from %.4f m, late %.3g m / %.5f N\n",
              f.max_ratio, f.stabilize_error, f.stabilize_force, f.track_error_initial, f.track_error_late,
              f.track_force);
  // The paper's bounds.
  EXPECT_LE(f.max_ratio, 1.0);
  EXPECT_EQ(f.collisions, 0);
  EXPECT_LE(f.stabilize_error, 2e-3);
  EXPECT_NEAR(f.stabilize_force, F_d, 0.05 * F_d);
  EXPECT_LE(f.track_error_late, 1e-2);
  EXPECT_NEAR(f.track_force, F_d, 0.10 * F_d);
  // The paper's Fig. 6: the path starts 0.19 m from the stabilization target.
  EXPECT_NEAR(f.track_error_initial, 0.19, 5e-3);
  // Regression bounds near the measured values (0.9803, 8.0e-14 m, 2.0000 N, 0.1899 m, 4.26e-5 m, 2.00010 N;
  // the paper's one ODE sub-step per period, docs/plant.md §9).
  EXPECT_NEAR(f.track_error_initial, 0.18992, 1e-4);
  EXPECT_LE(f.max_ratio, 0.99);
  EXPECT_LE(f.stabilize_error, 1e-9);
  EXPECT_NEAR(f.stabilize_force, F_d, 1e-3 * F_d);
  EXPECT_LE(f.track_error_late, 6e-5);
  EXPECT_NEAR(f.track_force, F_d, 2e-3 * F_d);
}

TEST(PaperRegression, PapersCrossTermMeetsEveryClaimInClosedLoop) {
  const PaperScenario& s = paper();
  DynamicControllerParams params = s.params;
  params.cross_term = CrossTerm::Paper;
  Simulation sim(s.model, s.scene, s.belt, s.plan, params, s.options, s.q0);
  sim.run();
  ASSERT_TRUE(sim.finished()) << sim.stopReason();
  const RunFigures f = figures(sim);
  const double F_d = s.desired_force;
  std::printf("[ paper cross term ] max ratio %.4f, stabilize %.3g m / %.5f N, track late %.3g m / %.5f N\n",
              f.max_ratio, f.stabilize_error, f.stabilize_force, f.track_error_late, f.track_force);
  EXPECT_LE(f.max_ratio, 1.0);
  EXPECT_EQ(f.collisions, 0);
  EXPECT_GE(sim.contactStep(), 0);
  EXPECT_LE(f.stabilize_error, 2e-3);
  EXPECT_NEAR(f.stabilize_force, F_d, 0.05 * F_d);
  EXPECT_LE(f.track_error_late, 1e-2);
  EXPECT_NEAR(f.track_force, F_d, 0.10 * F_d);
}

}  // namespace
}  // namespace surfctl
