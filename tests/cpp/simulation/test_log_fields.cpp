// The log's field table (log_fields.hpp) is what SimulationLog holds and allocates.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "surfctl/simulation/simulation.hpp"

namespace surfctl {
namespace {

TEST(LogFields, EachFieldOnceWithUnitAndMeaning) {
  std::set<std::string> names;
  for (const LogFieldInfo& f : kSimulationLogFields) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name << " declared twice";
    EXPECT_NE(f.unit, nullptr);
    EXPECT_GT(std::string(f.doc).size(), 5u) << f.name;
  }
  EXPECT_EQ(names.size(), 35u);  // + max_substep_velocity_ratio (the plant's sub-steps), eps_d, stiffness_estimate and stiffness_std_error (the force loop), move
  EXPECT_EQ(std::string(kSimulationLogFields[0].name), "time");
}

TEST(LogFields, AllocateGivesEveryFieldItsWidthAndCapacity) {
  SimulationLog log;
  log.allocate(7, 11);
  EXPECT_EQ(log.capacity, 11);
  EXPECT_EQ(log.size, 0);
  int checked = 0;
#define CHECK_FIELD(name, type, width, unit, doc)                                     \
  EXPECT_EQ(log.name.rows() * log.name.cols(), logFieldRows(LogWidth::width, 7) * 11) \
      << #name;                                                                       \
  EXPECT_EQ(log.name.size() > 0 ? log.name.data()[0] : type{}, type{}) << #name;      \
  ++checked;
  SURFCTL_SIMULATION_LOG_FIELDS(CHECK_FIELD)
#undef CHECK_FIELD
  EXPECT_EQ(checked, static_cast<int>(std::size(kSimulationLogFields)));
  EXPECT_EQ(log.q.rows(), 7);
  EXPECT_EQ(log.tool.rows(), 3);
  EXPECT_EQ(log.time.rows(), 11);
  EXPECT_EQ(log.phase.rows(), 11);
}

}  // namespace
}  // namespace surfctl
