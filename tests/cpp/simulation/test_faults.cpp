// Fault injection (docs/robustness.md): the building blocks against independent oracles,
// and the Simulation with faults on — still allocation-free and deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "alloc_counter.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/geometry/translated_surface.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

const PaperScenario& paper() {
  static const PaperScenario s = makePaperScenario(test::dataPath("pa10.urdf"));
  return s;
}

TEST(TranslatedSurface, IsTheInnerSurfaceShifted) {
  const Ellipsoid inner(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.75, 0.25, 0.35));
  const Eigen::Vector3d o(0.01, -0.02, 0.005);
  const TranslatedSurface moved(inner, o);
  // Oracle: the same ellipsoid built at the moved centre.
  const Ellipsoid oracle(Eigen::Vector3d(0.11, -0.22, 0.305), Eigen::Vector3d(0.75, 0.25, 0.35));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Projection a = moved.project(p), b = oracle.project(p);
    EXPECT_NEAR(a.signed_distance, b.signed_distance, 1e-12);
    EXPECT_LE((a.point - b.point).norm(), 1e-12);
    EXPECT_LE((a.normal - b.normal).norm(), 1e-12);
    EXPECT_LE(moved.signedDistanceLowerBound(p), a.signed_distance + 1e-12);
    const double s1 = 3.0 * u(rng), s2 = 1.5 * u(rng);
    EXPECT_LE((moved.point(s1, s2) - inner.point(s1, s2) - o).norm(), 1e-15);
  }
  EXPECT_EQ(moved.minRadiusOfCurvature(), inner.minRadiusOfCurvature());
  EXPECT_THROW(TranslatedSurface(inner, Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
  const std::unique_ptr<Surface> copy = moved.clone();
  EXPECT_NEAR(copy->signedDistance(Eigen::Vector3d(1, 1, 1)), moved.signedDistance(Eigen::Vector3d(1, 1, 1)), 0.0);
}

TEST(RobotModelScaleMasses, DynamicsScaleLinearly) {
  RobotModel a = paper().model;
  RobotModel b = a;
  b.scaleMasses(1.2);
  EXPECT_NEAR(b.movingMass(), 1.2 * a.movingMass(), 1e-12);
  const int n = a.dof();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -0.5, 0.7), qd = Eigen::VectorXd::LinSpaced(n, 0.3, -0.2),
                  qdd = Eigen::VectorXd::LinSpaced(n, 1.0, -1.0);
  Eigen::MatrixXd Ma(n, n), Mb(n, n);
  Eigen::VectorXd ta(n), tb(n);
  RobotData da(a), db(b);
  a.massMatrix(da, q, Ma);
  b.massMatrix(db, q, Mb);
  EXPECT_LE((Mb - 1.2 * Ma).norm(), 1e-12 * Ma.norm());
  // Every term of M q̈ + C q̇ + G is linear in the inertial parameters.
  a.inverseDynamics(da, q, qd, qdd, ta);
  b.inverseDynamics(db, q, qd, qdd, tb);
  EXPECT_LE((tb - 1.2 * ta).norm(), 1e-10 * ta.norm());
  EXPECT_THROW(b.scaleMasses(0.0), std::invalid_argument);
  EXPECT_THROW(b.scaleMasses(NAN), std::invalid_argument);
}

TEST(FaultOptions, RejectBadValuesNamingTheField) {
  FaultOptions f;
  f.sensor.q_noise_std = -1.0;
  try {
    f.validate(9);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("faults.sensor.q_noise_std = -1"), std::string::npos) << e.what();
  }
  f = FaultOptions();
  f.plant.stiffness_scale = 0.0;
  EXPECT_THROW(f.validate(9), std::invalid_argument);
  f = FaultOptions();
  f.push.link = 9;
  EXPECT_THROW(f.validate(9), std::invalid_argument);
  // Plant faults need the ODE plant.
  const PaperScenario& s = paper();
  SimulationOptions o = s.options;
  o.plant = PlantKind::DoubleIntegrator;
  o.faults.plant.mass_scale = 1.2;
  EXPECT_THROW(Simulation(s.model, s.scene, s.belt, s.plan, s.params, o, s.q0), std::invalid_argument);
}

SimulationOptions faultyOptions() {
  SimulationOptions o = paper().options;
  o.faults.sensor.q_noise_std = 1e-5;
  o.faults.sensor.qd_noise_std = 1e-3;
  o.faults.sensor.force_noise_std = 0.05;
  o.faults.sensor.force_spike_interval = 0.5;
  o.faults.sensor.force_spike = Eigen::Vector3d(0, 1, 0);
  o.faults.plant.mass_scale = 1.1;
  o.faults.plant.stiffness_scale = 2.0;
  o.faults.plant.surface_offset = Eigen::Vector3d(0, 0.002, 0);
  o.faults.push.force = Eigen::Vector3d(5, 0, 0);
  o.faults.push.start = 2.8;
  o.faults.push.duration = 0.5;
  return o;
}

TEST(SimulationWithFaults, StepsAllocateNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP();
  const PaperScenario& s = paper();
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, faultyOptions(), s.q0);
  for (int k = 0; k < 1100 && sim.step(); ++k) {
  }
  ASSERT_GE(sim.contactStep(), 0);
  test::AllocationCounter counter;
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(sim.step()) << sim.stopReason();  // the push is on in here
  EXPECT_EQ(counter.count(), 0u);
}

TEST(SimulationWithFaults, SameSeedSameRunOtherSeedOtherRun) {
  const PaperScenario& s = paper();
  TaskPlan plan = s.plan;
  plan.path.reset();
  plan.stabilize_duration = 0.5;
  SimulationOptions o = faultyOptions();
  Simulation a(s.model, s.scene, s.belt, plan, s.params, o, s.q0);
  Simulation b(s.model, s.scene, s.belt, plan, s.params, o, s.q0);
  o.faults.sensor.seed = 7;
  Simulation c(s.model, s.scene, s.belt, plan, s.params, o, s.q0);
  a.run();
  b.run();
  c.run();
  ASSERT_EQ(a.log().size, b.log().size);
  const int n = a.log().size;
  EXPECT_EQ(0, std::memcmp(a.log().q.data(), b.log().q.data(), sizeof(double) * 7 * n));
  EXPECT_EQ(0, std::memcmp(a.log().sensed_force.data(), b.log().sensed_force.data(), sizeof(double) * 3 * n));
  EXPECT_NE(0, std::memcmp(a.log().q.data(), c.log().q.data(), sizeof(double) * 7 * std::min(n, c.log().size)));
}

TEST(SimulationWithFaults, StiffnessMismatchScalesTheForceAndTheMonitorSeesIt) {
  // Physics oracle: the controller holds the tip at ε_d = F_d / K_e below its surface, so a
  // plant surface s times as stiff pushes back with s · F_d; the monitor flags it and, with
  // stop, ends the run keeping the log.
  const PaperScenario& s = paper();
  TaskPlan plan = s.plan;
  plan.path.reset();
  plan.stabilize_duration = 2.0;
  SimulationOptions o = s.options;
  o.faults.plant.stiffness_scale = 3.0;
  Simulation sim(s.model, s.scene, s.belt, plan, s.params, o, s.q0);
  sim.run();
  ASSERT_TRUE(sim.finished()) << sim.stopReason();
  const SimulationLog& log = sim.log();
  EXPECT_NEAR(log.normal_force[log.size - 1], 3.0 * s.desired_force, 0.02 * 3.0 * s.desired_force);
  int last_contact_row = log.size - 1;
  while (last_contact_row > 0 && log.phase[last_contact_row] != static_cast<int>(TaskPhase::Stabilize)) --last_contact_row;
  EXPECT_NEAR(log.force_model_error[last_contact_row], 2.0 * s.desired_force, 0.05 * s.desired_force);
  int mismatches = 0;
  for (const SimEvent& e : sim.events()) mismatches += e.type == SimEventType::ForceMismatch;
  EXPECT_EQ(mismatches, 1);

  o.force_monitor.stop = true;
  Simulation stopping(s.model, s.scene, s.belt, plan, s.params, o, s.q0);
  stopping.run();
  EXPECT_TRUE(stopping.stopped());
  EXPECT_NE(stopping.stopReason().find("force_monitor"), std::string::npos) << stopping.stopReason();
  EXPECT_EQ(stopping.log().size, stopping.stepCount());  // every step until the stop is logged
  EXPECT_GT(stopping.contactStep(), 0);
}

TEST(SimulationWithFaults, MovedSurfaceChangesTheForceByKTimesTheOffset) {
  const PaperScenario& s = paper();
  TaskPlan plan = s.plan;
  plan.path.reset();
  plan.stabilize_duration = 2.0;
  SimulationOptions o = s.options;
  const Eigen::Vector3d offset(0.0, -0.005, 0.0);  // towards the robot: more penetration
  o.faults.plant.surface_offset = offset;
  Simulation sim(s.model, s.scene, s.belt, plan, s.params, o, s.q0);
  sim.run();
  ASSERT_TRUE(sim.finished()) << sim.stopReason();
  const SimulationLog& log = sim.log();
  const int k = log.size - 1;
  // Extra depth = the offset along the inward normal at the contact; oracle from the
  // controller's surface normal at the tip.
  const Eigen::Vector3d tip = log.tool.col(k);
  const Eigen::Vector3d N = s.scene.surface->project(tip).normal;
  const double extra = offset.dot(N);  // σ_moved(p) = σ(p − o) ≈ σ(p) − N·o: N·o deeper
  EXPECT_NEAR(log.normal_force[k], s.desired_force + o.ode.stiffness * extra, 0.01);
}

TEST(SimulationWithFaults, DropoutZeroesTheSensedForceOnlyInItsWindow) {
  const PaperScenario& s = paper();
  TaskPlan plan = s.plan;
  plan.path.reset();
  plan.stabilize_duration = 2.0;
  SimulationOptions o = s.options;
  o.faults.sensor.force_dropout_start = 3.5;
  o.faults.sensor.force_dropout_duration = 0.05;
  Simulation sim(s.model, s.scene, s.belt, plan, s.params, o, s.q0);
  sim.run();
  const SimulationLog& log = sim.log();
  int zeroed = 0;
  for (int k = 0; k < log.size; ++k) {
    const bool in = log.time[k] >= 3.5 && log.time[k] < 3.55;
    if (in) {
      EXPECT_EQ(log.sensed_force.col(k).norm(), 0.0);
      EXPECT_GT(log.normal_force[k], 1.0);  // the truth is still pressing
      ++zeroed;
    } else {
      EXPECT_EQ((log.sensed_force.col(k) - log.force.col(k)).norm(), 0.0);
    }
  }
  EXPECT_EQ(zeroed, 20);  // 50 ms at 400 Hz
}

/// A loop that starts at the target (test::paperSpecWithALoopAtTheTarget): laps repeat a path
/// only without a lead-in (the paper's own path starts 0.19 m away, docs/navigation.md §4.1).
const BuiltScenario& paperLoopFromTheTarget() {
  static const BuiltScenario s = [] {
    ScenarioSpec spec = test::paperSpecWithALoopAtTheTarget();
    spec.robot.urdf = test::dataPath("pa10.urdf");
    return buildScenario(spec);
  }();
  return s;
}

TEST(SimulationLogEvery, KeepsEveryNthStepAndLapsRepeatThePath) {
  const BuiltScenario& s = paperLoopFromTheTarget();
  TaskPlan plan = s.plan;
  plan.path_laps = 2;
  SimulationOptions full = s.options;
  SimulationOptions sparse = s.options;
  sparse.log_every = 10;
  Simulation a(s.model, s.scene, s.belt, plan, s.params, full, s.q0);
  Simulation b(s.model, s.scene, s.belt, plan, s.params, sparse, s.q0);
  a.run();
  b.run();
  ASSERT_TRUE(a.finished()) << a.stopReason();
  ASSERT_TRUE(b.finished()) << b.stopReason();
  EXPECT_EQ(a.stepCount(), b.stepCount());
  EXPECT_EQ(b.log().size, (a.log().size + 9) / 10);
  for (int r = 0; r < b.log().size; ++r) {
    ASSERT_EQ(b.log().time[r], a.log().time[10 * r]);
    ASSERT_EQ(0, std::memcmp(b.log().q.col(r).data(), a.log().q.col(10 * r).data(), 7 * sizeof(double)));
  }
  // Two laps of a path that is not closed in joint space (the lifted ellipse ends 0.15 rad
  // away in the null space): the second lap is the first reversed in time, q_d(D + s) =
  // q_d(D − s), and the run ends back at the start configuration.
  const double D = s.plan.path->duration();
  int track0 = -1;
  for (int k = 0; k < a.log().size && track0 < 0; ++k)
    if (a.log().phase[k] == static_cast<int>(TaskPhase::Track)) track0 = k;
  ASSERT_GE(track0, 0);
  const int lap = static_cast<int>(std::lround(D / s.options.ode.period));
  for (int k = 1; k < lap; k += 97) {
    EXPECT_LE((a.log().q_d.col(track0 + lap + k) - a.log().q_d.col(track0 + lap - k)).norm(), 1e-9) << k;
    EXPECT_LE((a.log().qd_d.col(track0 + lap + k) + a.log().qd_d.col(track0 + lap - k)).norm(), 1e-9) << k;
  }
  EXPECT_LE((a.log().q_d.col(a.log().size - 1) - s.plan.q_target).norm(), 1e-9);
  // The paper's ellipse is closed, so any number of laps validates; zero laps does not.
  TaskPlan laps = s.plan;
  laps.path_laps = 3;
  EXPECT_NO_THROW(laps.validate(7));
  laps.path_laps = 0;
  EXPECT_THROW(laps.validate(7), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
