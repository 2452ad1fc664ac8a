// The control step on the paper's scenario (makePaperScenario): the navigation
// function (mode A far from the goal; mode B on the surface with a moving destination),
// the kinematic controller, the dynamic controller (everything one period does: the
// nominal and π1's shifted field evaluation, the contact-speed bound, the dynamics, J_vᵀF),
// and one whole Simulation step with the ODE plant in contact. Each loop alternates between
// two configurations 1e-9 rad apart: at one repeated q the navigation function would reuse its
// kinematics (RobotData::hasKinematicsAt) and the timing would leave them out. Use
// --benchmark_repetitions for medians; bench/README.md has numbers.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "surfctl/scenario/paper_scenario.hpp"

namespace {

using namespace surfctl;

const PaperScenario& paper() {
  static const PaperScenario s = makePaperScenario(std::string(SURFCTL_DATA_DIR) + "/pa10.urdf");
  return s;
}

// Two configurations 1e-9 rad apart, taken in turn, so that every evaluation computes its
// kinematics as a control loop's does.
struct Alternating {
  Eigen::VectorXd a, b;
  bool odd = false;
  explicit Alternating(const Eigen::VectorXd& q) : a(q), b(q) { b[0] += 1e-9; }
  const Eigen::VectorXd& next() {
    odd = !odd;
    return odd ? b : a;
  }
};

// A point in the middle of the tracked path: q on the reference, moving.
struct TrackingState {
  Eigen::VectorXd q_d, qd_d, qdd_d, q, qd;
  explicit TrackingState(const PaperScenario& s) : q_d(7), qd_d(7), qdd_d(7) {
    const JointTrajectory& path = *s.plan.path;
    path.sample(path.startTime() + 0.5 * path.duration(), q_d, qd_d, qdd_d);
    q = q_d + Eigen::VectorXd::Constant(7, 1e-3);
    qd = qd_d;
  }
};

void BM_NavigationModeA(benchmark::State& state) {
  const PaperScenario& s = paper();
  NavigationFunction nav(s.model, s.scene, s.belt, s.params.kinematic.navigation);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  Alternating q(s.q0);
  for (auto _ : state) benchmark::DoNotOptimize(nav.evaluate(NavigationMode::A, q.next(), s.plan.q_target, zero).V);
}
BENCHMARK(BM_NavigationModeA);

void BM_NavigationModeBMovingTarget(benchmark::State& state) {
  const PaperScenario& s = paper();
  NavigationFunction nav(s.model, s.scene, s.belt, s.params.kinematic.navigation);
  const TrackingState x(s);
  Alternating q(x.q);
  for (auto _ : state) benchmark::DoNotOptimize(nav.evaluate(NavigationMode::B, q.next(), x.q_d, x.qd_d).V);
}
BENCHMARK(BM_NavigationModeBMovingTarget);

void BM_KinematicControllerStep(benchmark::State& state) {
  const PaperScenario& s = paper();
  KinematicController ctrl(s.model, s.scene, s.belt, s.params.kinematic);
  const TrackingState x(s);
  Alternating q(x.q);
  for (auto _ : state) benchmark::DoNotOptimize(ctrl.compute(NavigationMode::B, q.next(), x.q_d, x.qd_d).qd_cmd.data());
}
BENCHMARK(BM_KinematicControllerStep);

void BM_DynamicControllerStep(benchmark::State& state) {
  const PaperScenario& s = paper();
  DynamicController ctrl(s.model, s.scene, s.belt, s.params);
  const TrackingState x(s);
  Eigen::VectorXd tau(7);
  const Eigen::Vector3d force(0.0, 2.0, 0.0);
  Alternating q(x.q);
  for (auto _ : state) {
    ctrl.step(NavigationMode::B, q.next(), x.qd, x.q_d, x.qd_d, x.qdd_d, force, tau);
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_DynamicControllerStep);

// The same step timed one call at a time (steady_clock around each call), for the
// distribution: counters p50_us, p99_us and max_us over the 20000 calls.
void BM_DynamicControllerStepDistribution(benchmark::State& state) {
  const PaperScenario& s = paper();
  DynamicController ctrl(s.model, s.scene, s.belt, s.params);
  const TrackingState x(s);
  Eigen::VectorXd tau(7);
  const Eigen::Vector3d force(0.0, 2.0, 0.0);
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(state.max_iterations));
  Alternating q(x.q);
  for (auto _ : state) {
    const Eigen::VectorXd& qk = q.next();
    const auto t0 = std::chrono::steady_clock::now();
    ctrl.step(NavigationMode::B, qk, x.qd, x.q_d, x.qd_d, x.qdd_d, force, tau);
    benchmark::DoNotOptimize(tau.data());
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(us.begin(), us.end());
  auto pct = [&](double p) { return us[static_cast<std::size_t>(p * static_cast<double>(us.size() - 1))]; };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = us.back();
}
BENCHMARK(BM_DynamicControllerStepDistribution)->Iterations(20000);

void BM_SimulationStepOdeInContact(benchmark::State& state) {
  const PaperScenario& s = paper();
  TaskPlan plan = s.plan;
  plan.path.reset();
  plan.stabilize_duration = 1e6;  // stay in stabilization, pressing, for as long as we time
  SimulationOptions options = s.options;
  options.max_steps = 2000000;
  Simulation sim(s.model, s.scene, s.belt, plan, s.params, options, s.q0);
  while (sim.contactStep() < 0 && sim.step()) {
  }
  for (auto _ : state) benchmark::DoNotOptimize(sim.step());
}
BENCHMARK(BM_SimulationStepOdeInContact);

}  // namespace

BENCHMARK_MAIN();
