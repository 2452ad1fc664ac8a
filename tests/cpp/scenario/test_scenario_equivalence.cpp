// The reader's defaults are the C++ defaults: paper.toml with every omitted field written
// out at its documented default (integers where the file has floats, too) builds the same
// objects and runs a bit-identical log. The run of paper.toml itself is pinned by
// scripts/paper-log-digest.sh, which checks it against the Python package's run.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "surfctl/scenario/paper_scenario.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

std::string insertAfter(std::string text, const std::string& anchor, const std::string& lines) {
  const std::size_t at = text.find(anchor);
  EXPECT_NE(at, std::string::npos) << anchor;
  if (at != std::string::npos) text.insert(text.find('\n', at) + 1, lines);
  return text;
}

std::string paperWithDefaultsSpelledOut() {
  std::ifstream in(test::dataPath("paper.toml"));
  std::ostringstream s;
  s << in.rdbuf();
  std::string t = s.str();
  t = insertAfter(t, "[robot]", "body_sphere_spacing = 1\nallow_missing_collision = false\nbody_spheres = []\npackage_paths = []\n");
  t = insertAfter(t, "[surface]", "rotation_rpy = [0, 0, 0]\n");
  t = insertAfter(t, "[task.path]", "steps = 1000\nlaps = 1\nmin_duration = 0\njoint_margin = 0.1\n"
                                    "clearance_margin = 0.02\nreverse = false\n");
  t = insertAfter(t, "[controller]", "k1 = 20\neps_D = 1e-4\nkappa = 2\nlog_reshape = true\nw_h = 4\n"
                                     "pi2 = 25\ncross_gain = 1\nrate_guard = true\nrate_guard_margin = 0.02\n"
                                     "belt_entry_fraction = 0.9\n");
  t = insertAfter(t, "[plant]", "quick_step = false\nquick_step_iterations = 20\njoint_damping = 0\n");
  t += "\n[simulation]\nstop_on_collision = true\nlog_every = 1\n"
       "\n[faults.sensor]\nseed = 1\nq_noise_std = 0\n[faults.plant]\nmass_scale = 1\n"
       "[faults.push]\nlink = \"tool\"\n"
       "\n[force_monitor]\nenabled = true\ntolerance = 0.25\nrelative_tolerance = 0.1\nduration = 0.05\n";
  return t;
}

template <typename M>
bool sameBits(const M& a, const M& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(typename M::Scalar) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(ScenarioEquivalence, DefaultsWrittenOutGiveTheSameRun) {
  const PaperScenario a = makePaperScenario();
  ScenarioSpec spec = parseScenario(paperWithDefaultsSpelledOut(), "defaults.toml");
  EXPECT_EQ(spec.controller.k1, 20.0);
  const BuiltScenario b = buildScenario(spec);
  EXPECT_TRUE(sameBits(a.q0, b.q0));
  EXPECT_TRUE(sameBits(a.plan.q_target, b.plan.q_target));
  ASSERT_TRUE(a.plan.path && b.plan.path);
  EXPECT_EQ(a.plan.path->duration(), b.plan.path->duration());

  const std::unique_ptr<Simulation> sa = makeSimulation(a), sb = makeSimulation(b);
  sa->run();
  sb->run();
  const SimulationLog &la = sa->log(), &lb = sb->log();
  ASSERT_EQ(la.size, lb.size);
  EXPECT_TRUE(sa->finished());
  EXPECT_TRUE(sameBits(la.q, lb.q));
  EXPECT_TRUE(sameBits(la.tau, lb.tau));
  EXPECT_TRUE(sameBits(la.force, lb.force));
  EXPECT_TRUE(sameBits(la.phase, lb.phase));
  ASSERT_EQ(sa->events().size(), sb->events().size());
}

}  // namespace
}  // namespace surfctl
