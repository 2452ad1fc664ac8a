// The paper's scenario on whole runs: the kinematic controller on the kinematic plant
// (Proposition 1), random starts, and the backstepping controller on the ODE plant
// (Proposition 2) against the paper's claims; determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/scenario/paper_scenario.hpp"
#include "alloc_counter.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

struct RunMetrics {
  int steps = 0;
  bool finished = false, stopped = false;
  std::string reason;
  int switches_to_b = 0, switches_to_a = 0;
  double max_velocity_ratio = 0.0, min_joint_margin = 1e9, min_clearance = 1e9;
  double stabilize_error = NAN, stabilize_force_mean = NAN;
  double track_error_late = 0.0, track_force_mean = NAN;
  int fatal_events = 0, collisions = 0;
};

RunMetrics measure(const Simulation& sim) {
  const SimulationLog& log = sim.log();
  RunMetrics m;
  m.steps = log.size;
  m.finished = sim.finished();
  m.stopped = sim.stopped();
  m.reason = sim.stopReason();
  m.switches_to_b = sim.controller().switchesToB();
  m.switches_to_a = sim.controller().switchesToA();
  for (const SimEvent& e : sim.events()) {
    if (e.fatal) ++m.fatal_events;
    if (e.type == SimEventType::Collision && e.index != static_cast<int>(PlantEventType::LinkLinkCollision)) ++m.collisions;
  }
  int last_stab = -1, track_begin = -1, track_end = -1;
  double force_sum = 0.0;
  int force_n = 0;
  const double period = sim.options().ode.period;
  for (int k = 0; k < log.size; ++k) {
    m.max_velocity_ratio = std::max(m.max_velocity_ratio, log.max_substep_velocity_ratio[k]);  // every sub-step
    m.min_joint_margin = std::min(m.min_joint_margin, log.min_joint_limit_margin[k]);
    m.min_clearance = std::min(m.min_clearance, log.min_clearance[k]);
    if (log.phase[k] == static_cast<int>(TaskPhase::Stabilize)) last_stab = k;
    if (log.phase[k] == static_cast<int>(TaskPhase::Track)) {
      if (track_begin < 0) track_begin = k;
      track_end = k;
    }
  }
  if (last_stab >= 0) {
    m.stabilize_error = (log.tool.col(last_stab) - log.target.col(last_stab)).norm();
    const int window = static_cast<int>(1.0 / period);
    double sum = 0.0;
    int n = 0;
    for (int k = std::max(0, last_stab - window + 1); k <= last_stab; ++k, ++n) sum += log.normal_force[k];
    m.stabilize_force_mean = sum / n;
  }
  if (track_begin >= 0) {
    // The second half, as the paper's claim: the first part is the lead-in onto a path that
    // starts 0.19 m from the stabilization target (docs/navigation.md §4.1).
    const int from = track_begin + static_cast<int>(0.5 * (track_end - track_begin));
    for (int k = from; k <= track_end; ++k) {
      m.track_error_late = std::max(m.track_error_late, (log.tool.col(k) - log.target.col(k)).norm());
      force_sum += log.normal_force[k];
      ++force_n;
    }
    m.track_force_mean = force_sum / force_n;
  }
  return m;
}

const PaperScenario& paper() {
  static const PaperScenario s = makePaperScenario(test::dataPath("pa10.urdf"));
  return s;
}

TEST(PaperScenario, KinematicControllerOnTheKinematicPlant) {
  const PaperScenario& s = paper();
  SimulationOptions options = s.options;
  options.plant = PlantKind::Kinematic;
  options.controller = ControllerKind::Kinematic;
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, options, s.q0);
  sim.run();
  const RunMetrics m = measure(sim);
  std::printf("[ kinematic ] %d steps, switch at %d, stabilize error %.2e m, late tracking error %.2e m, "
              "max rate ratio %.4f, min clearance %.4f m, min joint margin %.3f rad\n",
              m.steps, sim.modeSwitchStep(), m.stabilize_error, m.track_error_late, m.max_velocity_ratio,
              m.min_clearance, m.min_joint_margin);
  EXPECT_TRUE(m.finished) << m.reason;
  EXPECT_EQ(m.switches_to_b, 1);
  EXPECT_EQ(m.switches_to_a, 0);
  EXPECT_LE(m.stabilize_error, 1e-3);
  EXPECT_LE(m.track_error_late, 5e-3);
  EXPECT_LE(m.max_velocity_ratio, 1.0 + 1e-12);
  EXPECT_GT(m.min_joint_margin, 0.0);
  EXPECT_GT(m.min_clearance, 0.0);
  EXPECT_EQ(m.fatal_events, 0);
}

TEST(PaperScenario, RandomStartsConvergeWithoutViolations) {
  const PaperScenario& s = paper();
  const RobotModel& model = s.model;
  RobotData data(model);
  ClearanceQuery clearances(model, s.scene);
  std::mt19937 rng(2024);
  int runs = 0, converged = 0, attempts = 0;
  while (runs < 20 && attempts < 2000) {
    ++attempts;
    const Eigen::VectorXd q0 = test::randomConfiguration(model, rng, 0.1);
    model.forwardKinematics(data, q0);
    clearances.evaluate(model, data);
    if (clearances.minValue() < 0.05) continue;                       // collision-free with margin
    if (s.belt.h(model.toolPoint(data)) < 2.0 * s.belt.delta() + 0.05) continue;  // start away from the surface
    TaskPlan plan = s.plan;
    plan.path.reset();
    plan.stabilize_duration = 2.0;
    plan.approach_timeout = 25.0;
    SimulationOptions options = s.options;
    options.plant = PlantKind::Kinematic;
    options.controller = ControllerKind::Kinematic;
    Simulation sim(model, s.scene, s.belt, plan, s.params, options, q0);
    sim.run();
    const RunMetrics m = measure(sim);
    ++runs;
    const bool ok = m.finished && m.stabilize_error <= 1e-3;
    if (ok) ++converged;
    // Whatever happens, no run may cross a limit or a clearance.
    EXPECT_LE(m.max_velocity_ratio, 1.0 + 1e-12);
    EXPECT_GT(m.min_joint_margin, 0.0);
    EXPECT_GT(m.min_clearance, 0.0);
    for (const SimEvent& e : sim.events()) {
      EXPECT_NE(e.type, SimEventType::ClearanceViolation);
      EXPECT_NE(e.type, SimEventType::JointLimit);
    }
    if (!ok) std::printf("[ random ] run %d did not converge: %s, error %.3g m\n", runs, m.reason.c_str(), m.stabilize_error);
  }
  ASSERT_EQ(runs, 20);
  const double fraction = static_cast<double>(converged) / runs;
  std::printf("[ random ] %d of %d random collision-free starts converged (%.0f %%)\n", converged, runs, 100 * fraction);
  EXPECT_GE(fraction, 0.9);
}

TEST(PaperScenario, DynamicControllerOnTheOdePlantMeetsThePaperClaims) {
  const PaperScenario& s = paper();
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  sim.run();
  const RunMetrics m = measure(sim);
  std::printf("[ ode ] %d steps, contact at %d, stabilize error %.2e m, force %.4f N, late tracking error %.2e m, "
              "tracking force %.4f N, max rate ratio %.4f, min clearance %.4f m\n",
              m.steps, sim.contactStep(), m.stabilize_error, m.stabilize_force_mean, m.track_error_late,
              m.track_force_mean, m.max_velocity_ratio, m.min_clearance);
  EXPECT_TRUE(m.finished) << m.reason;
  EXPECT_LE(m.max_velocity_ratio, 1.0);
  EXPECT_GT(m.min_joint_margin, 0.0);
  EXPECT_GT(m.min_clearance, 0.0);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GE(sim.contactStep(), 0);
  EXPECT_LE(m.stabilize_error, 2e-3);
  EXPECT_NEAR(m.stabilize_force_mean, s.desired_force, 0.05 * s.desired_force);
  EXPECT_LE(m.track_error_late, 1e-2);
  EXPECT_NEAR(m.track_force_mean, s.desired_force, 0.10 * s.desired_force);
}

TEST(PaperScenario, ControlAndPlantStepsAllocateNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP();
  const PaperScenario& s = paper();
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  // The approach's hover stage (the hover barrier in every evaluation), after one warm-up step.
  ASSERT_GT(s.plan.q_above.size(), 0) << "paper.toml touches down from a hover point";
  ASSERT_TRUE(sim.step());
  test::AllocationCounter hover_counter;
  for (int k = 0; k < 600; ++k) ASSERT_TRUE(sim.step());
  EXPECT_EQ(hover_counter.count(), 0u);
  EXPECT_TRUE(sim.controller().diagnostics().above) << "still heading for the hover point";
  // Then on through the descent into contact, and count over stabilization.
  for (int k = 0; k < 1200 && sim.step(); ++k) {
  }
  ASSERT_GE(sim.contactStep(), 0) << "the tip should be in contact by now";
  test::AllocationCounter counter;
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(sim.step());
  EXPECT_EQ(counter.count(), 0u);
  // And over tracking, where the target is the surface path's point at u(t) (path_progress too).
  while (sim.controller().diagnostics().phase != TaskPhase::Track && sim.step()) {
  }
  ASSERT_EQ(sim.controller().diagnostics().phase, TaskPhase::Track);
  test::AllocationCounter track_counter;
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(sim.step());
  EXPECT_EQ(track_counter.count(), 0u);
  EXPECT_GT(sim.controller().diagnostics().path_progress, 0.0);
}

TEST(PaperScenario, TheLogsToolPointAndClearancesAreThoseOfTheTrueState) {
  // The log's tool point comes from the controller's kinematics and its clearance minima
  // are completed after the timed control step (NavigationFunction::MinimaPolicy::OnDemand).
  // Oracle: forward kinematics and a full ClearanceQuery::evaluate at every logged q, with
  // the navigation function's influence distance as its cutoff, through the approach, the
  // landing and the first of the stabilization.
  const PaperScenario& s = paper();
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  for (int k = 0; k < 1400 && sim.step(); ++k) {
  }
  const SimulationLog& log = sim.log();
  ASSERT_GE(sim.contactStep(), 0);
  ClearanceQuery full(s.model, s.scene);
  RobotData data(s.model);
  const double cutoff = s.params.kinematic.navigation.obstacle_influence;
  int surface_beyond_cutoff = 0;
  for (int k = 0; k < log.size; ++k) {
    s.model.forwardKinematics(data, log.q.col(k));
    EXPECT_TRUE(log.tool.col(k) == s.model.toolPoint(data)) << "row " << k;
    full.evaluate(s.model, data, cutoff);
    const ClearanceMinima m = full.minima();
    EXPECT_EQ(log.min_clearance[k], full.minValue()) << "row " << k;
    EXPECT_EQ(log.min_clearance_pair[k], full.argmin()) << "row " << k;
    EXPECT_EQ(log.min_obstacle_clearance[k], std::min(m.body_obstacle, m.tip_obstacle)) << "row " << k;
    EXPECT_EQ(log.min_surface_clearance[k], m.body_surface) << "row " << k;
    EXPECT_EQ(log.min_region_clearance[k], m.tip_region) << "row " << k;
    if (m.body_surface > cutoff) ++surface_beyond_cutoff;
  }
  EXPECT_GT(surface_beyond_cutoff, 100);  // minima the control step's own pass would not find
}

TEST(PaperScenario, RunsAreDeterministic) {
  const PaperScenario& s = paper();
  TaskPlan plan = s.plan;
  plan.path.reset();
  plan.stabilize_duration = 1.0;
  Simulation a(s.model, s.scene, s.belt, plan, s.params, s.options, s.q0);
  Simulation b(s.model, s.scene, s.belt, plan, s.params, s.options, s.q0);
  a.run();
  b.run();
  ASSERT_EQ(a.log().size, b.log().size);
  const int n = a.log().size;
  EXPECT_EQ(0, std::memcmp(a.log().q.data(), b.log().q.data(), sizeof(double) * 7 * n));
  EXPECT_EQ(0, std::memcmp(a.log().tau.data(), b.log().tau.data(), sizeof(double) * 7 * n));
  EXPECT_EQ(0, std::memcmp(a.log().force.data(), b.log().force.data(), sizeof(double) * 3 * n));
}

}  // namespace
}  // namespace surfctl

namespace surfctl {
namespace {

TEST(PaperScenario, CoveringSpheresThatOverlapByConstructionMakeNoContacts) {
  // The PA10's covering spheres of bodies two apart overlap at the compact wrist in every
  // pose; the plant leaves such pairs out (docs/plant.md §4), so the approach and the
  // landing see no link–link contact at all — before, three per sub-step.
  const PaperScenario& s = paper();
  OdePlant plant(s.model, *s.scene.surface, s.options.ode, s.scene.body_spheres, s.scene.obstacles);
  EXPECT_GT(plant.builtInSelfPairCount(), 0);
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  for (int k = 0; k < 1600 && sim.step(); ++k) {
  }
  ASSERT_GE(sim.contactStep(), 0);
  for (const SimEvent& e : sim.events()) {
    EXPECT_FALSE(e.type == SimEventType::Collision) << "collision event at step " << e.step << " index " << e.index;
  }
}

}  // namespace
}  // namespace surfctl
