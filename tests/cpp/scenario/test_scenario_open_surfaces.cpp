// A plane wall in front of the PA10 (the PLANE-WALL case of issue 14: the paper's start lies
// beyond the wall's edge, so the approach carries the tool over it), through the C++
// builder and a whole run: the border-margin refusals name their field (the Python set-up
// gives the same messages, tests/python/test_open_surfaces.py), and the run over the edge
// keeps the joint rates under u_max and reaches the belt without an invalid state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "surfctl/simulation/simulation.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

// The wall of tests/python/surface_matrix.py ("plane-wall"): normal −y, facing the robot.
ScenarioSpec wallSpec() {
  ScenarioSpec s = test::paperSpec();
  s.surface.type = "plane";
  s.surface.position = Eigen::Vector3d(0.0, -0.25, 0.0);
  s.surface.rpy = Eigen::Vector3d(M_PI / 2, 0.0, 0.0);
  s.surface.half_extents = Eigen::Vector2d(0.35, 0.3);
  s.regions.clear();
  s.obstacles.clear();
  s.task.target = Eigen::Vector3d(0.1, -0.25, 0.05);
  s.task.stabilize_duration = 2.5;
  s.task.track_settle = 0.5;
  s.task.path = PathSpec{};
  return s;
}

void expectError(const ScenarioSpec& s, const std::string& field, const std::string& fragment) {
  const std::string msg = test::buildError(s);
  // The message is "<scenario file>: <field>: ..." (the source comes first).
  EXPECT_NE(msg.find(": " + field + ": "), std::string::npos) << msg;
  EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
}

TEST(ScenarioBuilder, BorderMarginIsRefusedNamingTheField) {
  EXPECT_EQ(test::buildError(wallSpec()), "");
  ScenarioSpec near_edge = wallSpec();
  near_edge.task.target = Eigen::Vector3d(0.3, -0.25, 0.05);  // 0.05 m inside the +x edge
  expectError(near_edge, "task.target",
              "its closest surface point lies 0.05 m inside the Plane's border (negative: beyond it); "
              "expected at least the border margin 2*delta + eps_d = 0.08 m");
  ScenarioSpec past = wallSpec();
  past.task.path.type = "ellipse";
  past.task.path.start_at_target = true;
  past.task.path.radii_s1s2 = Eigen::Vector2d(0.3, 0.06);  // reaches x = −0.5, past the −x edge
  expectError(past, "task.path", "leaves the Plane at u = ");
  past.task.path.radii_s1s2 = Eigen::Vector2d(0.2, 0.06);  // to x = −0.3, 0.05 m inside the −x edge
  expectError(past, "task.path", "comes within 0.05 m of the Plane's border at u = 0.");
  ScenarioSpec start = wallSpec();
  start.task.start_tool_position = Eigen::Vector3d(0.36, -0.3, 0.0);  // 5 cm from the +x edge
  expectError(start, "task.start_tool_position", "the tip centre is 0.051 m from the Plane's border");
}

TEST(OpenSurfaceRun, ApproachOverAWallsEdgeKeepsTheRatesAndReachesTheBelt) {
  // Before the walls were closed into slabs this run stopped with "invalid state" at
  // 1.052 u_max as h jumped across the wall's extended plane.
  const BuiltScenario b = buildScenario(wallSpec());
  Simulation sim(b.model, b.scene, b.belt, b.plan, b.params, b.options, b.q0);
  sim.run();
  const RunSummary summary = summarizeRun(sim, b.summaryOptions());
  std::printf("[measured] plane wall: stop '%s', max rate ratio %.4f, stabilization error %.3g m, force %.4f N\n",
              sim.stopReason().c_str(), summary.max_joint_velocity_ratio, summary.stabilize_final_position_error,
              summary.stabilize_force_mean);
  EXPECT_TRUE(sim.finished() && !sim.stopped()) << sim.stopReason();
  EXPECT_GE(sim.contactStep(), 0);
  EXPECT_LE(summary.max_joint_velocity_ratio, 1.0);
  EXPECT_EQ(summary.collisions, 0);
  EXPECT_LE(summary.stabilize_final_position_error, 2e-3);
  EXPECT_NEAR(summary.stabilize_force_mean, b.desired_force, 0.05 * b.desired_force);
}

}  // namespace
}  // namespace surfctl
