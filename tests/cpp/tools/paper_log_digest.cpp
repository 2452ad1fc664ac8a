// Prints the digest (logDigest: FNV-1a, 64 bit) of the paper run's log and events, in the form
// of tests/data/paper_log_digest.txt, which test_golden_digest compares it with. After a change
// meant to alter behaviour, this prints the value to store (scripts/paper-log-digest.sh).
#include <cstdio>
#include <string>

#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/simulation/log_digest.hpp"

int main(int argc, char** argv) {
  const std::string urdf = argc > 1 ? argv[1] : std::string(SURFCTL_DATA_DIR) + "/pa10.urdf";
  surfctl::PaperScenario s = surfctl::makePaperScenario(urdf);
  surfctl::Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  sim.run();
  std::printf("%s\n", surfctl::logDigest(sim).toString().c_str());
  return 0;
}
