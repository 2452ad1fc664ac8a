// The B-spline panel scenario (python/surfctl/data/panel.toml) through the C++ reader and
// builder: the keys of [surface] type = "bspline" and their errors (the Python reader gives
// the same messages, tests/python/test_bspline_scenario.py), the grid from .csv and .npy
// files, and the whole run — reach, stabilize, raster — with every claim met.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "surfctl/geometry/bspline_surface.hpp"
#include "surfctl/model/format.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/scenario/scenario_reader.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "surfctl/simulation/simulation.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

namespace fs = std::filesystem;

std::string panelText() {
  std::ifstream in(test::dataPath("panel.toml"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// panel.toml with the inline grid (from "control_points = [" to its closing "]") replaced.
std::string panelWithGrid(const std::string& replacement) {
  std::string text = panelText();
  const std::size_t a = text.find("control_points = [");
  const std::size_t b = text.find("\n]\n", a) + 3;
  return text.replace(a, b - a, replacement + "\n");
}

std::string panelWith(const std::string& from, const std::string& to) {
  std::string text = panelText();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string errorOf(const std::string& text, const std::string& dir = "") {
  try {
    buildScenario(parseScenario(text, "panel.toml", dir));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(BSplineScenario, ReadsThePanel) {
  const ScenarioSpec s = readScenarioFile(test::dataPath("panel.toml"));
  EXPECT_EQ(s.surface.type, "bspline");
  EXPECT_EQ(s.surface.degree, 3);
  ASSERT_EQ(s.surface.control_points.size(), 5u);
  EXPECT_EQ(s.surface.control_points[0].size(), 6u);
  EXPECT_EQ(s.surface.control_points[4][5], Eigen::Vector3d(0.35, -0.16, 0.3));
  const BuiltScenario b = buildScenario(s);
  const auto* panel = dynamic_cast<const BSplineSurface*>(b.scene.surface.get());
  ASSERT_NE(panel, nullptr);
  std::printf("[measured] panel rho_m = %.4f m\n", panel->minRadiusOfCurvature());
  EXPECT_GT(panel->minRadiusOfCurvature(), 0.5);
  EXPECT_LT(panel->normal(0.5, 0.5).dot(Eigen::Vector3d(0, -1, 0)), 1.0 + 1e-12);
  EXPECT_GT(panel->normal(0.5, 0.5).dot(Eigen::Vector3d(0, -1, 0)), 0.99);  // it faces the robot
}

// The messages the Python reader gives too (tests/python/test_bspline_scenario.py).
TEST(BSplineScenario, ErrorsNameTheField) {
  const auto expect = [](const std::string& text, const std::string& fragment) {
    const std::string msg = errorOf(text, fs::path(test::dataPath("panel.toml")).parent_path().string());
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg << "\n  expected: " << fragment;
  };
  expect(panelWith("degree = 3", "degree = 2"), "surface.degree: got 2, expected 3, 4 or 5");
  expect(panelWith("degree = 3", "degree = 3\ncontrol_points_file = \"grid.csv\""),
         "surface.control_points: given with control_points_file, expected one of the two");
  expect(panelWithGrid(""), "surface.control_points: missing required field (or control_points_file)");
  expect(panelWithGrid("control_points = 5"),
         "surface.control_points: got 5 (an integer), expected an array of rows of [x, y, z] points");
  expect(panelWithGrid("control_points = [5]"),
         "surface.control_points[0]: got 5 (an integer), expected an array of [x, y, z] points");
  expect(panelWithGrid("control_points = [[[0.5, 1.5]]]"),
         "surface.control_points[0][0]: got [0.5, 1.5] (2 entries), expected an array of 3 numbers");
  expect(panelWithGrid("control_points = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]]]"),
         "surface: BSplineSurface: control_points has 1 rows, expected at least degree + 1 = 4");
  expect(panelWith("thickness = 0.2", "thickness = 0.2\nradius = 1.0"),
         "surface.radius: unknown key; allowed keys in [surface]: type, degree, control_points, control_points_file, "
         "flip_normal, thickness, stiffness, damping, friction");
  expect(panelWith("thickness = 0.2 ", "thickness = -0.2 "), "surface.thickness: got -0.2, expected a number > 0");
  expect(panelWithGrid("control_points_file = \"missing.csv\""),
         "surface.control_points_file: got \"missing.csv\": no such file");
  expect(panelWithGrid("control_points_file = \"panel.toml\""),
         "surface.control_points_file: got \"panel.toml\": expected a .npy or .csv file");
}

void writeNpy(const fs::path& file, const std::string& descr, const std::vector<int>& shape, const std::vector<double>& v) {
  std::string dims;
  for (std::size_t i = 0; i < shape.size(); ++i) dims += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) dims += ",";
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(file, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  out.put(static_cast<char>(len & 0xff));
  out.put(static_cast<char>(len >> 8));
  out << header;
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
}

TEST(BSplineScenario, TheGridFromCsvAndNpyFiles) {
  const ScenarioSpec inline_spec = readScenarioFile(test::dataPath("panel.toml"));
  const auto& g = inline_spec.surface.control_points;
  const fs::path dir = fs::temp_directory_path() / ("surfctl_bspline_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream csv(dir / "grid.csv");
  csv << "# one row of the grid per line: x, y, z of each point\n";
  std::vector<double> flat;
  for (const auto& row : g) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      csv << (c ? ", " : "") << formatNumber(row[c].x()) << ", " << formatNumber(row[c].y()) << ", "
          << formatNumber(row[c].z());
      flat.insert(flat.end(), {row[c].x(), row[c].y(), row[c].z()});
    }
    csv << "\n";
  }
  csv.close();
  writeNpy(dir / "grid.npy", "<f8", {static_cast<int>(g.size()), static_cast<int>(g[0].size()), 3}, flat);
  for (const char* file : {"grid.csv", "grid.npy"}) {
    const ScenarioSpec s = parseScenario(panelWithGrid("control_points_file = \"" + std::string(file) + "\""),
                                         "panel.toml", dir.string());
    EXPECT_EQ(s.surface.control_points_file, file);
    ASSERT_EQ(s.surface.control_points.size(), g.size());
    for (std::size_t r = 0; r < g.size(); ++r) EXPECT_EQ(s.surface.control_points[r], g[r]) << file;
  }
  writeNpy(dir / "f4.npy", "<f4", {4, 4, 3}, std::vector<double>(24, 0.0));
  EXPECT_NE(errorOf(panelWithGrid("control_points_file = \"f4.npy\""), dir.string())
                .find("surface.control_points_file: got \"f4.npy\": an array of dtype '<f4' and shape (4, 4, 3), "
                      "expected a C-order float64 ('<f8') array of shape (rows, cols, 3)"),
            std::string::npos);
  std::ofstream(dir / "bad.csv") << "0, 0, 0, 1, 0, 0\n0, 1, abc\n";
  EXPECT_NE(errorOf(panelWithGrid("control_points_file = \"bad.csv\""), dir.string())
                .find("surface.control_points_file: got \"bad.csv\": line 2: 'abc' is not a number"),
            std::string::npos);
  std::ofstream(dir / "short.csv") << "0, 0, 0, 1, 0\n";
  EXPECT_NE(errorOf(panelWithGrid("control_points_file = \"short.csv\""), dir.string())
                .find("line 1 has 5 numbers, expected x, y, z for each point of the row (a multiple of 3)"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(BSplineScenario, PanelRunMeetsEveryClaim) {
  const BuiltScenario b = buildScenario(readScenarioFile(test::dataPath("panel.toml")));
  Simulation sim(b.model, b.scene, b.belt, b.plan, b.params, b.options, b.q0);
  sim.run();
  const RunSummary summary = summarizeRun(sim, b.summaryOptions());
  std::printf("[measured] panel: %d steps, max rate ratio %.4f, stabilization error %.3g m, force %.4f N, "
              "track error %.3g m, track force %.4f N\n",
              sim.log().size, summary.max_joint_velocity_ratio, summary.stabilize_final_position_error,
              summary.stabilize_force_mean, summary.track_error_max_second_half, summary.track_force_mean);
  EXPECT_TRUE(sim.finished() && !sim.stopped()) << sim.stopReason();
  EXPECT_TRUE(summary.passed);
  for (const Claim& c : summary.claims) EXPECT_NE(c.status, ClaimStatus::Fail) << c.name;
  // Regression bounds near the measured values (the spec's bounds are the claims above).
  EXPECT_LE(summary.max_joint_velocity_ratio, 0.995);
  EXPECT_LE(summary.stabilize_final_position_error, 1e-9);
  EXPECT_NEAR(summary.stabilize_force_mean, b.desired_force, 1e-3);
  EXPECT_LE(summary.track_error_max_second_half, 1e-4);
  EXPECT_NEAR(summary.track_force_mean, b.desired_force, 1e-3);
  EXPECT_EQ(summary.collisions, 0);
}

}  // namespace
}  // namespace surfctl
