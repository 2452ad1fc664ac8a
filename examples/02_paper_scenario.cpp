// The paper's scenario end to end in C++, without Python: the 400 Hz backstepping
// controller driving the ODE model of the PA10 onto the ellipsoid, pressing with 2 N,
// holding the target and tracking a path. The same run as `surfctl run paper`: both read
// paper.toml (or the scenario file given as the argument).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/simulation/run_summary.hpp"

namespace {

int run(int argc, char** argv) {
  const surfctl::BuiltScenario s = surfctl::loadScenario(argc > 1 ? argv[1] : "paper");
  surfctl::Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);

  const auto start = std::chrono::steady_clock::now();
  sim.run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const surfctl::SimulationLog& log = sim.log();
  const int last = log.size - 1;
  double max_ratio = 0.0, min_clearance = 1e9;
  for (int k = 0; k < log.size; ++k) {
    max_ratio = std::max(max_ratio, log.max_velocity_ratio[k]);
    min_clearance = std::min(min_clearance, log.min_clearance[k]);
  }
  std::printf("%s after %d steps (%.2f s simulated, %.2f s wall, %.0fx real time)\n",
              sim.stopped() ? ("stopped: " + sim.stopReason()).c_str() : "finished", log.size, sim.time(), wall,
              sim.time() / wall);
  std::printf("mode A -> B at step %d, first contact at step %d\n", sim.modeSwitchStep(), sim.contactStep());
  std::printf("max |qd_i|/u_max_i = %.4f, min clearance = %.4f m\n", max_ratio, min_clearance);
  std::printf("final tool error %.2e m, normal force %.4f N (F_d = %.1f N)\n",
              (log.tool.col(last) - log.target.col(last)).norm(), log.normal_force[last], s.desired_force);

  // The paper's claims (the same table as `surfctl run`; docs/scenario-format.md).
  const surfctl::RunSummary summary = surfctl::summarizeRun(sim, s.summaryOptions());
  for (const surfctl::Claim& c : summary.claims) {
    char value[32] = "-";
    if (!std::isnan(c.value)) std::snprintf(value, sizeof value, "%.6g", c.value);
    std::printf("  %-31s %-12s %-12s %s\n", c.name.c_str(), c.threshold.c_str(), value,
                c.note.empty() ? surfctl::toString(c.status) : c.note.c_str());
  }
  std::printf("%s\n", summary.passed ? "every applicable claim met" : "NOT PASSED");
  return sim.stopped() || !summary.passed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a bad scenario file: its message names the field
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
