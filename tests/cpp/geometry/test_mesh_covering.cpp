// Mesh collision geometry (docs/body-model.md): files found from package://, relative and
// absolute names; read with assimp (STL, OBJ) with the URDF scale; covered by spheres that
// hold every vertex and every triangle point, with an overshoot that bounds the union's
// reach beyond the mesh (checked by sampling the spheres against the exact box distance);
// bad input a named error. The meshes are written here, so the expected geometry is exact.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "surfctl/geometry/mesh_path.hpp"
#include "surfctl/geometry/mesh_sphere_covering.hpp"
#include "surfctl/geometry/triangle_mesh.hpp"

namespace surfctl {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("surfctl_mesh_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A box [-h, h] as an ASCII STL (12 triangles, outward winding).
void writeBoxStl(const fs::path& path, const Eigen::Vector3d& h) {
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const auto corner = [&](int i) {
    return Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  };
  std::ofstream out(path);
  out.precision(17);
  out << "solid box\n";
  for (const auto& f : faces) {
    for (const auto& tri : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      out << "facet normal 0 0 0\nouter loop\n";
      for (int i : tri) out << "vertex " << corner(i).x() << " " << corner(i).y() << " " << corner(i).z() << "\n";
      out << "endloop\nendfacet\n";
    }
  }
  out << "endsolid box\n";
}

// A closed prism of `sides` sides, radius r, from z = 0 to z = L, as an OBJ.
void writePrismObj(const fs::path& path, int sides, double r, double L) {
  std::ofstream out(path);
  out.precision(17);
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < sides; ++i) {
      const double a = 2.0 * M_PI * i / sides;
      out << "v " << r * std::cos(a) << " " << r * std::sin(a) << " " << k * L << "\n";
    }
  }
  out << "v 0 0 0\nv 0 0 " << L << "\n";
  const int bottom = 2 * sides + 1, top = 2 * sides + 2;
  for (int i = 0; i < sides; ++i) {
    const int a = i + 1, b = (i + 1) % sides + 1;
    out << "f " << a << " " << b << " " << b + sides << "\n";
    out << "f " << a << " " << b + sides << " " << a + sides << "\n";
    out << "f " << b << " " << a << " " << bottom << "\n";
    out << "f " << a + sides << " " << b + sides << " " << top << "\n";
  }
}

// Every point of every triangle (corners and a grid of barycentric samples) inside the union.
double worstOutside(const TriangleMesh& mesh, const MeshCovering& c) {
  double worst = -1.0;
  const auto outside = [&](const Eigen::Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < c.centers.size(); ++i) best = std::min(best, (p - c.centers[i]).norm() - c.radii[i]);
    worst = std::max(worst, best);
  };
  for (const Eigen::Vector3d& v : mesh.vertices) outside(v);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int i = 0; i <= 8; ++i) {
      for (int j = 0; i + j <= 8; ++j) {
        const double u = i / 8.0, v = j / 8.0;
        outside((1 - u - v) * mesh.vertices[t[0]] + u * mesh.vertices[t[1]] + v * mesh.vertices[t[2]]);
      }
    }
  }
  return worst;
}

double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  return (p.cwiseAbs() - h).cwiseMax(0.0).norm();
}

TEST(MeshCovering, ABoxStlIsCoveredAndItsOvershootBoundsTheReach) {
  const fs::path dir = scratch("box");
  const Eigen::Vector3d h(0.02, 0.03, 0.15);
  writeBoxStl(dir / "box.stl", h);
  for (const Eigen::Vector3d& scale : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 0.5, 1.5)}) {
    const TriangleMesh mesh = loadTriangleMesh((dir / "box.stl").string(), scale);
    EXPECT_EQ(mesh.triangles.size(), 12u);
    const MeshCovering c = coverMesh(mesh, 1.0);
    EXPECT_TRUE(c.closed);
    EXPECT_LE(worstOutside(mesh, c), 0.0);
    // The reach beyond the box, sampled over every sphere's surface, never passes the bound.
    const Eigen::Vector3d hs = h.cwiseProduct(scale);
    std::mt19937 rng(3);
    std::normal_distribution<double> n01;
    double reach = 0.0;
    for (std::size_t i = 0; i < c.centers.size(); ++i) {
      for (int k = 0; k < 2000; ++k) {
        const Eigen::Vector3d d = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
        reach = std::max(reach, boxDistance(c.centers[i] + c.radii[i] * d, hs));
      }
    }
    EXPECT_LE(reach, c.overshoot + 1e-12);
    EXPECT_LE(c.overshoot, 1.6 * reach + 1e-3) << "the bound is far above the sampled reach";
  }
}

TEST(MeshCovering, AnElongatedPrismGetsSlabsAlongItsAxis) {
  const fs::path dir = scratch("prism");
  writePrismObj(dir / "prism.obj", 24, 0.04, 0.4);
  const TriangleMesh mesh = loadTriangleMesh((dir / "prism.obj").string());
  EXPECT_EQ(mesh.triangles.size(), 96u);
  const MeshCovering c = coverMesh(mesh, 1.0);
  EXPECT_TRUE(c.closed);
  EXPECT_LE(worstOutside(mesh, c), 0.0);
  // As for a cylinder primitive: n = ceil(L / (ratio · h)) slabs (h the section's half-diagonal),
  // R = sqrt(r² + (s/2)²), and the end spheres reach R − s/2 past the caps (the centre is s/2
  // from a cap and r cos(π/24) from the mantle): the bound is exact for a prism.
  for (const double ratio : {1.0, 0.5}) {
    const MeshCovering k = coverMesh(mesh, ratio);
    const double h = 0.5 * std::hypot(0.08, 0.08);
    const int n = static_cast<int>(std::ceil(0.4 / (ratio * h)));
    const double s = 0.4 / n, R = std::hypot(0.04, 0.5 * s);
    EXPECT_EQ(k.centers.size(), static_cast<std::size_t>(n));
    EXPECT_NEAR(k.overshoot, R - std::min(0.5 * s, 0.04 * std::cos(M_PI / 24)), 1e-4) << ratio;
  }
}

TEST(MeshCovering, AnOpenMeshIsCoveredWithTheOutsideBound) {
  const fs::path dir = scratch("open");
  std::ofstream(dir / "sheet.obj") << "v 0 0 0\nv 0.3 0 0\nv 0.3 0.1 0\nv 0 0.1 0\nf 1 2 3\nf 1 3 4\n";
  const TriangleMesh mesh = loadTriangleMesh((dir / "sheet.obj").string());
  const MeshCovering c = coverMesh(mesh, 1.0);
  EXPECT_FALSE(c.closed);
  EXPECT_LE(worstOutside(mesh, c), 0.0);
  double worst = 0.0;
  for (double r : c.radii) worst = std::max(worst, r);
  EXPECT_GE(c.overshoot, worst);  // R + d(c, surface) with d = 0 for a centre on the sheet
}

TEST(MeshCovering, TheCacheServesTheSameCoveringAndSeesAChangedFile) {
  const fs::path dir = scratch("cache");
  writeBoxStl(dir / "box.stl", Eigen::Vector3d(0.02, 0.02, 0.1));
  const std::string path = (dir / "box.stl").string();
  const MeshCovering a = cachedMeshCovering(path, Eigen::Vector3d::Ones(), 1.0);
  const MeshCovering b = cachedMeshCovering(path, Eigen::Vector3d::Ones(), 1.0);
  ASSERT_EQ(a.centers.size(), b.centers.size());
  EXPECT_EQ(a.radii, b.radii);
  EXPECT_NE(cachedMeshCovering(path, Eigen::Vector3d(2, 2, 2), 1.0).radii, a.radii);  // the scale is in the key
  writeBoxStl(dir / "box.stl", Eigen::Vector3d(0.02, 0.02, 0.3));  // a new size (and mtime)
  fs::last_write_time(dir / "box.stl", fs::last_write_time(dir / "box.stl") + std::chrono::seconds(5));
  EXPECT_GT(cachedMeshCovering(path, Eigen::Vector3d::Ones(), 1.0).centers.size(), a.centers.size());
}

TEST(MeshPath, PackageRelativeAndAbsoluteNames) {
  const fs::path root = scratch("packages");
  fs::create_directories(root / "ws" / "my_robot" / "meshes");
  fs::create_directories(root / "ws" / "my_robot" / "urdf");
  fs::create_directories(root / "other" / "my_robot" / "meshes");
  writeBoxStl(root / "ws" / "my_robot" / "meshes" / "a.stl", Eigen::Vector3d(0.1, 0.1, 0.1));
  writeBoxStl(root / "other" / "my_robot" / "meshes" / "a.stl", Eigen::Vector3d(0.1, 0.1, 0.1));
  const std::string urdf = (root / "ws" / "my_robot" / "urdf" / "r.urdf").string();
  const std::string in_ws = (root / "ws" / "my_robot" / "meshes" / "a.stl").string();
  const std::string in_other = (root / "other" / "my_robot" / "meshes" / "a.stl").string();
  // The folders above the URDF: .../ws/my_robot is named like the package.
  EXPECT_EQ(resolveMeshPath("package://my_robot/meshes/a.stl", urdf), in_ws);
  // robot.package_paths first: a folder holding the package, or the package folder itself.
  EXPECT_EQ(resolveMeshPath("package://my_robot/meshes/a.stl", urdf, {(root / "other").string()}), in_other);
  EXPECT_EQ(resolveMeshPath("package://my_robot/meshes/a.stl", urdf, {(root / "other" / "my_robot").string()}),
            in_other);
  // ROS_PACKAGE_PATH after robot.package_paths, before the folders above the URDF.
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (root / "other").string()).c_str(), 1);
  EXPECT_EQ(resolveMeshPath("package://my_robot/meshes/a.stl", urdf), in_other);
  ::unsetenv("ROS_PACKAGE_PATH");
  EXPECT_EQ(resolveMeshPath("../meshes/a.stl", urdf), in_ws);
  EXPECT_EQ(resolveMeshPath(in_other, urdf), in_other);
  EXPECT_EQ(resolveMeshPath("file://" + in_other, ""), in_other);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MeshPath, BadNamesAreNamedErrors) {
  const fs::path root = scratch("bad_names");
  const std::string urdf = (root / "r.urdf").string();
  EXPECT_EQ(errorOf([&] { resolveMeshPath("package://nopkg/a.stl", urdf); }),
            "unknown package 'nopkg' in 'package://nopkg/a.stl' (searched robot.package_paths, ROS_PACKAGE_PATH and "
            "the folders above the URDF)");
  EXPECT_EQ(errorOf([&] { resolveMeshPath("package://nopath", urdf); }),
            "'package://nopath' is not of the form package://NAME/path");
  EXPECT_EQ(errorOf([&] { resolveMeshPath("meshes/a.stl", urdf); }),
            "mesh file '" + (root / "meshes" / "a.stl").string() + "' (from 'meshes/a.stl') does not exist");
  EXPECT_EQ(errorOf([&] { resolveMeshPath("meshes/a.stl", ""); }),
            "relative mesh path 'meshes/a.stl' needs the URDF's folder, and the model was not read from a file");
}

TEST(TriangleMesh, BadFilesAndScalesAreNamedErrors) {
  const fs::path dir = scratch("bad_files");
  writeBoxStl(dir / "box.stl", Eigen::Vector3d(0.1, 0.1, 0.1));
  const std::string box = (dir / "box.stl").string();
  EXPECT_EQ(errorOf([&] { loadTriangleMesh(box, Eigen::Vector3d(1, 0, 1)); }),
            "scale = (1.0, 0.0, 1.0), expected finite values > 0");
  EXPECT_EQ(errorOf([&] { loadTriangleMesh(box, Eigen::Vector3d(1, 1, -2)); }),
            "scale = (1.0, 1.0, -2.0), expected finite values > 0");
  std::ofstream(dir / "garbage.stl") << "this is not a mesh \x01\x02\x03";
  EXPECT_EQ(errorOf([&] { loadTriangleMesh((dir / "garbage.stl").string()); })
                .rfind("mesh file '" + (dir / "garbage.stl").string() + "' cannot be read: ", 0),
            0u);
  std::ofstream(dir / "lines.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2\nl 2 3\n";
  EXPECT_EQ(errorOf([&] { loadTriangleMesh((dir / "lines.obj").string()); }),
            "mesh file '" + (dir / "lines.obj").string() + "' has no triangles");
  EXPECT_EQ(errorOf([&] { coverMesh(TriangleMesh{}, 1.0); }), "the mesh has no triangles");
  EXPECT_NE(errorOf([&] { coverMesh(loadTriangleMesh(box), 0.0); }).find("spacing_ratio = 0"), std::string::npos);
}

TEST(PointTriangleDistance, AgreesWithBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p(2 * u(rng), 2 * u(rng), 2 * u(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; i + j <= 200; ++j) {
        const double s = i / 200.0, t = j / 200.0;
        brute = std::min(brute, ((1 - s - t) * a + s * b + t * c - p).norm());
      }
    }
    const double d = pointTriangleDistance(p, a, b, c);
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_GE(d, brute - 0.02);  // the grid's own resolution
  }
}

}  // namespace
}  // namespace surfctl
