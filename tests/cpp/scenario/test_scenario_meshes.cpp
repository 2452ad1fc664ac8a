// Mesh robots in a scenario (docs/body-model.md): robot.package_paths (read, resolved against
// the scenario's folder, searched first for package:// meshes); a mesh link is covered and
// completes the body model; a bad mesh is refused naming the link, the URDF and the reason.
// The robot is the shipped PA10 with link4's elbow cylinder replaced by a box mesh.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/scenario/scenario_reader.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

namespace fs = std::filesystem;
using test::buildError;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeBoxStl(const fs::path& path, double h) {
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  fs::create_directories(path.parent_path());
  std::ofstream out(path);
  out << "solid b\n";
  for (const auto& f : faces) {
    for (const auto& tri : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      out << "facet normal 0 0 0\nouter loop\n";
      for (int i : tri) out << "vertex " << ((i & 1) ? h : -h) << " " << ((i & 2) ? h : -h) << " " << ((i & 4) ? h : -h) << "\n";
      out << "endloop\nendfacet\n";
    }
  }
  out << "endsolid b\n";
}

// The PA10 URDF at dir/robot/pa10.urdf with link4's elbow geometry replaced by <mesh attrs/>.
std::string meshPa10(const fs::path& dir, const std::string& attrs) {
  std::string text = readText(test::dataPath("pa10.urdf"));
  const std::size_t at = text.find("<collision name=\"link4_elbow\">");
  const std::size_t g = text.find("<geometry>", at);
  const std::size_t e = text.find("</geometry>", g) + std::string("</geometry>").size();
  text.replace(g, e - g, "<geometry><mesh " + attrs + "/></geometry>");
  fs::create_directories(dir / "robot");
  const fs::path path = dir / "robot" / "pa10.urdf";
  std::ofstream(path) << text;
  return path.string();
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("surfctl_scenario_mesh_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(ScenarioMeshes, PackagePathsAreReadAndResolvedAgainstTheScenario) {
  std::string text = readText(test::dataPath("paper.toml"));
  text.replace(text.find("[robot]\n"), 8, "[robot]\npackage_paths = [\"pkgs\", \"/abs/pkgs\"]\n");
  const ScenarioSpec s = parseScenario(text, "variant.toml", "/some/folder");
  ASSERT_EQ(s.robot.package_paths.size(), 2u);
  EXPECT_EQ(s.robot.package_paths[0], "/some/folder/pkgs");
  EXPECT_EQ(s.robot.package_paths[1], "/abs/pkgs");
  const auto error = [&](const std::string& line, std::string* field) {
    std::string t = readText(test::dataPath("paper.toml"));
    t.replace(t.find("[robot]\n"), 8, "[robot]\n" + line + "\n");
    try {
      parseScenario(t, "variant.toml");
    } catch (const ScenarioError& e) {
      *field = e.field();
      return std::string(e.what());
    }
    return std::string();
  };
  std::string field;
  EXPECT_EQ(error("package_paths = \"pkgs\"", &field),
            "variant.toml: robot.package_paths: got 'pkgs' (a string), expected an array of folder paths");
  EXPECT_EQ(field, "robot.package_paths");
  error("package_paths = [\"a\", 3]", &field);
  EXPECT_EQ(field, "robot.package_paths[1]");
}

TEST(ScenarioMeshes, AMeshLinkIsCoveredThroughThePackagePaths) {
  const fs::path dir = scratch("package");
  writeBoxStl(dir / "pkgs" / "my_meshes" / "box.stl", 0.05);
  ScenarioSpec s = paperScenarioSpec();
  s.robot.urdf = meshPa10(dir, "filename=\"package://my_meshes/box.stl\"");
  EXPECT_NE(buildError(s).find("link 'link4' (" + s.robot.urdf + "): only part of its collision geometry can be used; "
                               "cannot use mesh 'package://my_meshes/box.stl': unknown package 'my_meshes'"),
            std::string::npos)
      << buildError(s);
  s.robot.package_paths = {(dir / "pkgs").string()};
  const BuiltScenario b = buildScenario(s);
  EXPECT_TRUE(b.body.complete());
  const LinkBodyModel& link4 = b.body.links[static_cast<std::size_t>(b.model.linkIndex("link4"))];
  EXPECT_EQ(link4.source, "collision");
  EXPECT_GT(link4.overshoot, 0.0);
}

TEST(ScenarioMeshes, BadMeshesAreRefusedNamingLinkUrdfAndReason) {
  const fs::path dir = scratch("bad");
  writeBoxStl(dir / "robot" / "box.stl", 0.05);
  ScenarioSpec s = paperScenarioSpec();
  const std::string head = "link 'link4' (";
  for (const auto& [attrs, words] : std::vector<std::pair<std::string, std::string>>{
           {"filename=\"box.stl\" scale=\"0 1 1\"", "cannot use mesh 'box.stl': scale = (0.0, 1.0, 1.0), expected finite values > 0"},
           {"filename=\"none.stl\"", "cannot use mesh 'none.stl': mesh file '" + (dir / "robot" / "none.stl").string() +
                                         "' (from 'none.stl') does not exist"}}) {
    s.robot.urdf = meshPa10(dir, attrs);
    const std::string err = buildError(s);
    EXPECT_NE(err.find(head + s.robot.urdf + "): only part of its collision geometry can be used; " + words),
              std::string::npos)
        << err;
  }
}

}  // namespace
}  // namespace surfctl
