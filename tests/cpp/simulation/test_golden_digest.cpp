// The paper run, bit for bit: its log digest (logDigest) against the value stored in
// tests/data/paper_log_digest.txt. A change that alters the run updates that file in the same
// commit, with the reason in the message (scripts/paper-log-digest.sh prints the new value).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/simulation/log_digest.hpp"

namespace surfctl {
namespace {

std::string storedDigest() {
  std::ifstream in(std::string(SURFCTL_TEST_DATA_DIR) + "/paper_log_digest.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') return line;
  }
  return "";
}

TEST(GoldenDigest, ThePaperRunLogsTheStoredBits) {
#ifdef SURFCTL_SANITIZE
  GTEST_SKIP() << "the stored digest is of the Release build's floating-point results";
#endif
  PaperScenario s = makePaperScenario();
  Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  sim.run();
  const std::string stored = storedDigest();
  ASSERT_FALSE(stored.empty()) << "no digest in tests/data/paper_log_digest.txt";
  EXPECT_EQ(logDigest(sim).toString(), stored);
}

TEST(GoldenDigest, AnyChangeOfTheLogChangesIt) {
  PaperScenario s = makePaperScenario();
  s.options.max_steps = 400;
  Simulation a(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  a.run();
  s.params.pi2 *= 1.0 + 1e-12;  // one gain in its last digits
  Simulation b(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  b.run();
  EXPECT_NE(logDigest(a).toString(), logDigest(b).toString());
  Simulation c(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  c.run();
  EXPECT_EQ(logDigest(b).toString(), logDigest(c).toString()) << "the run is deterministic";
  s.options.max_steps = 399;
  Simulation d(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  d.run();
  EXPECT_NE(logDigest(c).hash, logDigest(d).hash) << "a shorter run";
}

}  // namespace
}  // namespace surfctl
