// The outer force loop (docs/force.md) inside a whole run on the ODE plant: the paper
// scenario with the surface 5x stiffer than the controller was told.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "alloc_counter.hpp"
#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/simulation/simulation.hpp"

namespace surfctl {
namespace {

// The whole loop on the ODE plant: the paper scenario with the surface 5× stiffer than told.
struct AdaptiveRun {
  PaperScenario s;
  AdaptiveRun() : s(makePaperScenario(std::string(SURFCTL_DATA_DIR) + "/pa10.urdf")) {
    ForceAdaptationParams& fa = s.params.force_adaptation;
    fa.enabled = true;
    fa.desired_force = 2.0;
    fa.stiffness = 100.0;
    s.plan.path.reset();
    s.plan.stabilize_duration = 3.0;
    s.options.faults.plant.stiffness_scale = 5.0;
  }
};

TEST(ForceAdaptationRun, PressesWithFdOnAStifferSurfaceAllocationFreeAndDeterministic) {
  AdaptiveRun r;
  const PaperScenario& s = r.s;
  Simulation a(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  Simulation b(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  for (int k = 0; k < 1200 && a.step(); ++k) b.step();
  ASSERT_GE(a.contactStep(), 0);
  if (test::AllocationCounter::available()) {
    test::AllocationCounter counter;
    for (int k = 0; k < 400; ++k) ASSERT_TRUE(a.step());
    EXPECT_EQ(counter.count(), 0u);
  }
  while (a.step()) {
  }
  b.run();
  const SimulationLog& log = a.log();
  const int n = log.size;
  ASSERT_EQ(n, b.log().size);
  EXPECT_EQ(0, std::memcmp(log.tau.data(), b.log().tau.data(), sizeof(double) * 7 * n));
  EXPECT_EQ(0, std::memcmp(log.eps_d.data(), b.log().eps_d.data(), sizeof(double) * n));
  // The last step of stabilization: the force is F_d (the fixed law gives 10 N here), the
  // depth and the estimate have moved to the surface's (2 / 500 = 4 mm; 500 N/m).
  int last = n - 1;
  while (last > 0 && log.phase[last] != static_cast<int>(TaskPhase::Stabilize)) --last;
  EXPECT_NEAR(log.normal_force[last], 2.0, 0.1);
  EXPECT_NEAR(log.eps_d[last], 0.004, 0.001);
  EXPECT_NEAR(log.stiffness_estimate[last], 500.0, 50.0);
  // The monitor predicted with the estimate: silent at the end of the run.
  EXPECT_LT(std::abs(log.force_model_error[last]), 0.25);
}

}  // namespace
}  // namespace surfctl
