// task.approach and [[task.moves]] in the C++ reader: read as written, and refused with the
// messages of the Python reader (tests/python/test_moves.py checks the same strings). The
// values are not whole numbers: the two readers print a whole float differently (-1.0 / -1).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "surfctl/scenario/scenario_reader.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

/// paper.toml with `task_extra` after task.track_settle and `moves` before [task.path].
std::string variant(const std::string& task_extra, const std::string& moves = "") {
  std::ifstream in(test::dataPath("paper.toml"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (!task_extra.empty()) {
    const std::string key = "track_settle = 1.0";
    text.replace(text.find(key), key.size(), key + "\n" + task_extra);
  }
  if (!moves.empty()) text.replace(text.find("[task.path]"), 11, moves + "\n[task.path]");
  return text;
}

std::string parseError(const std::string& text) {
  try {
    parseScenario(text, "variant.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioMoves, ReadAsWritten) {
  const ScenarioSpec s = parseScenario(variant("approach = \"nearest\"",
                                               "[[task.moves]]\nto_s1s2 = [-1.0, 0.3]\nhold = 0.5\nalpha = 0.4\n"
                                               "clearance_margin = 0.03\n[[task.moves]]\nto_s1s2 = [-1.2, 0.2]"),
                                       "variant.toml");
  EXPECT_EQ(s.task.approach, "nearest");
  ASSERT_EQ(s.task.moves.size(), 2u);
  EXPECT_EQ(s.task.moves[0].to_s1s2, Eigen::Vector2d(-1.0, 0.3));
  EXPECT_EQ(s.task.moves[0].hold, 0.5);
  EXPECT_EQ(s.task.moves[0].alpha, 0.4);
  EXPECT_EQ(s.task.moves[0].clearance_margin, 0.03);
  EXPECT_EQ(s.task.moves[1].to_s1s2, Eigen::Vector2d(-1.2, 0.2));
  EXPECT_EQ(s.task.moves[1].hold, 1.0);  // the defaults
  EXPECT_EQ(s.task.moves[1].alpha, 0.5);
  EXPECT_EQ(s.task.moves[1].clearance_margin, 0.02);
  const ScenarioSpec paper = test::paperSpec();
  EXPECT_EQ(paper.task.approach, "direct");
  EXPECT_TRUE(paper.task.moves.empty());
}

TEST(ScenarioMoves, BadValuesAreRefusedWithThePythonMessages) {
  const std::string m = "[[task.moves]]\nto_s1s2 = [-1.0, 0.3]\n";
  EXPECT_EQ(parseError(variant("approach = \"sideways\"")),
            "variant.toml: task.approach: got 'sideways', expected one of \"direct\", \"nearest\"");
  EXPECT_EQ(parseError(variant("approach = 1")),
            "variant.toml: task.approach: got 1, expected one of \"direct\", \"nearest\"");
  EXPECT_EQ(parseError(variant("", "[[task.moves]]\nhold = 1.0")),
            "variant.toml: task.moves[0].to_s1s2: missing required field");
  EXPECT_EQ(parseError(variant("", m + "hold = -1.5")),
            "variant.toml: task.moves[0].hold: got -1.5, expected a number >= 0");
  EXPECT_EQ(parseError(variant("", m + "hold = 4000.5")),
            "variant.toml: task.moves[0].hold: got 4000.5 s, expected at most 3600 s");
  EXPECT_EQ(parseError(variant("", m + "alpha = 1.5")),
            "variant.toml: task.moves[0].alpha: got 1.5, expected a number in (0, 1]");
  EXPECT_EQ(parseError(variant("", m + "[[task.moves]]\nto_s1s2 = [-1.5]")),
            "variant.toml: task.moves[1].to_s1s2: got [-1.5] (1 entries), expected an array of 2 numbers");
  EXPECT_EQ(parseError(variant("", m + "speed = 2.0")),
            "variant.toml: task.moves[0].speed: unknown key; allowed keys in [task.moves[0]]: to_s1s2, hold, alpha, "
            "clearance_margin");
  EXPECT_EQ(parseError(variant("", m + "clearance_margin = -0.1")),
            "variant.toml: task.moves[0].clearance_margin: got -0.1, expected a number >= 0");
  EXPECT_EQ(parseError(variant("moves = 3")),
            "variant.toml: task.moves: got an integer, expected an array of tables ([[task.moves]])");
}

}  // namespace
}  // namespace surfctl
