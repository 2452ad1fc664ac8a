// π1's difference along the motion on the states of the paper run: the forward difference
// (the default) and the central one at ε = fd_step against a fine central difference
// (ε = 1e-6 s, truncation O(ε²) ≈ 1e-12, round-off ≈ 1e-16/ε of f), on every fifth logged
// state of the run (docs/navigation.md §3, "π1"). The table of the error against ε that
// the docs quote is printed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "surfctl/scenario/paper_scenario.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

struct LoggedState {
  NavigationMode mode;
  Eigen::VectorXd q, qd, q_d, qd_d, qdd_d;
  Eigen::Vector3d force;
};

// The run's states, and q̈_d from the logged reference rates (central difference over the
// period; π1's inputs only need to be the run's, both methods get the same ones).
const std::vector<LoggedState>& paperStates() {
  static const std::vector<LoggedState> states = [] {
    PaperScenario s = makePaperScenario();
    Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
    sim.run();
    const SimulationLog& log = sim.log();
    const double T = s.params.period;
    std::vector<LoggedState> out;
    for (int k = 1; k + 1 < log.size; k += 5) {
      if (log.status[k] != static_cast<int>(ControlStatus::Ok)) continue;
      out.push_back({log.mode[k] == 1 ? NavigationMode::B : NavigationMode::A, log.q.col(k), log.qd.col(k),
                     log.q_d.col(k), log.qd_d.col(k), (log.qd_d.col(k + 1) - log.qd_d.col(k - 1)) / (2.0 * T),
                     log.sensed_force.col(k)});
    }
    return out;
  }();
  return states;
}

struct RateError {
  double median = 0.0, p99 = 0.0, max = 0.0;  // of ‖π1 − π1_ref‖∞ / (1 + ‖π1_ref‖∞), over the rows
  double median_abs = 0.0;                    // of ‖π1 − π1_ref‖∞, rad/s²
  int kink_rows = 0;                          // rows where the two report different kink counts (left out)
  int rows = 0;
};

RateError measure(FieldRate rate, double eps) {
  PaperScenario s = makePaperScenario();
  DynamicControllerParams fine = s.params, tried = s.params;
  fine.field_rate = FieldRate::Central;
  fine.fd_step = 1e-6;
  tried.field_rate = rate;
  tried.fd_step = eps;
  DynamicController reference(s.model, s.scene, s.belt, fine), controller(s.model, s.scene, s.belt, tried);
  std::vector<double> rel, abs;
  RateError e;
  Eigen::VectorXd tau(s.model.dof());
  for (const LoggedState& x : paperStates()) {
    const DynamicDiagnostics& r = reference.step(x.mode, x.q, x.qd, x.q_d, x.qd_d, x.qdd_d, x.force, tau);
    const DynamicDiagnostics& d = controller.step(x.mode, x.q, x.qd, x.q_d, x.qd_d, x.qdd_d, x.force, tau);
    if (r.status != ControlStatus::Ok || d.status != ControlStatus::Ok) continue;
    if (r.kinks != d.kinks) {
      ++e.kink_rows;
      continue;
    }
    const double diff = (d.pi1 - r.pi1).lpNorm<Eigen::Infinity>();
    abs.push_back(diff);
    rel.push_back(diff / (1.0 + r.pi1.lpNorm<Eigen::Infinity>()));
  }
  e.rows = static_cast<int>(rel.size());
  auto quantile = [](std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
  };
  e.median = quantile(rel, 0.5);
  e.p99 = quantile(rel, 0.99);
  e.max = quantile(rel, 1.0);
  e.median_abs = quantile(abs, 0.5);
  return e;
}

TEST(FieldRateOnThePaperRun, ForwardAndCentralAgainstAFineCentralDifference) {
  ASSERT_GT(paperStates().size(), 1000u);
  std::printf("difference  eps (s)   rel. error median     p99         max   |abs| median (rad/s^2)  kink rows\n");
  RateError forward, central;
  for (const auto& [rate, eps] : std::vector<std::pair<FieldRate, double>>{
           {FieldRate::Forward, 1e-3}, {FieldRate::Forward, 1e-4}, {FieldRate::Forward, 1e-5},
           {FieldRate::Forward, 3e-6}, {FieldRate::Forward, 1e-6}, {FieldRate::Forward, 3e-7},
           {FieldRate::Forward, 1e-7}, {FieldRate::Central, 1e-4}, {FieldRate::Central, 1e-5}}) {
    const RateError e = measure(rate, eps);
    std::printf("%-10s  %7.0e  %12.2e  %10.2e  %10.2e  %12.2e  %10d / %d\n",
                rate == FieldRate::Forward ? "forward" : "central", eps, e.median, e.p99, e.max, e.median_abs,
                e.kink_rows, e.rows + e.kink_rows);
    if (rate == FieldRate::Forward && eps == DynamicControllerParams().fd_step) forward = e;
    if (rate == FieldRate::Central && eps == 1e-4) central = e;
  }
  // Regression bounds near the measured values (docs/navigation.md §3): the default, and the
  // central difference at the step it had before (1e-4 s). The max is the soft touch-down's
  // change of destination at the hover point (measured 3.94e-4 and 1.13e-4).
  EXPECT_LT(forward.p99, 5e-5);
  EXPECT_LT(forward.max, 4.5e-4);
  EXPECT_LE(forward.kink_rows, 2);
  EXPECT_LT(central.p99, 3e-6);
  EXPECT_LT(central.max, 1.3e-4);
  EXPECT_LE(central.kink_rows, 2);
}

// The whole run with the old default (central, ε = 1e-4 s) against the default: the joint
// trajectory and the normal force, row by row.
TEST(FieldRateOnThePaperRun, TheRunAgainstTheCentralDifference) {
  PaperScenario s = makePaperScenario();
  DynamicControllerParams central = s.params;
  central.field_rate = FieldRate::Central;
  central.fd_step = 1e-4;
  Simulation a(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  Simulation b(s.model, s.scene, s.belt, s.plan, central, s.options, s.q0);
  central.fd_step = 1e-6;
  Simulation c(s.model, s.scene, s.belt, s.plan, central, s.options, s.q0);
  for (Simulation* sim : {&a, &b, &c}) sim->run();
  auto difference = [](const Simulation& x, const Simulation& y, double& dq, double& df) {
    ASSERT_EQ(x.log().size, y.log().size);
    const int n = x.log().size;
    dq = (x.log().q.leftCols(n) - y.log().q.leftCols(n)).cwiseAbs().maxCoeff();
    df = (x.log().normal_force.head(n) - y.log().normal_force.head(n)).cwiseAbs().maxCoeff();
  };
  double dq = 0.0, df = 0.0, dq_c = 0.0, df_c = 0.0;
  difference(a, b, dq, df);
  difference(c, b, dq_c, df_c);
  std::printf("against central 1e-4 over the run: forward (default) max |dq| %.2e rad, max |dF_n| %.2e N; "
              "central 1e-6 max |dq| %.2e rad, max |dF_n| %.2e N\n", dq, df, dq_c, df_c);
  // Measured at the paper's one ODE sub-step per period: 1.40e-3 rad and 1.22e-4 N; the central
  // difference at 1e-6 differs from the one at 1e-4 by as much in q (1.40e-3 rad), so the
  // bound is the run's sensitivity to any O(1e-8) change of π1, not the forward difference's error.
  EXPECT_LT(dq, 2e-3);
  EXPECT_LT(df, 2e-4);
}

// The bound above can fail: a forward difference over a step of a whole period does.
TEST(FieldRateOnThePaperRun, TooLongAStepFailsTheBound) {
  const RateError e = measure(FieldRate::Forward, 2.5e-3);
  EXPECT_GT(e.p99, 5e-5);
  EXPECT_GT(e.max, 3e-4);
}

}  // namespace
}  // namespace surfctl
