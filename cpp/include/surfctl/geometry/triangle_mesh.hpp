#pragma once
// A triangle mesh read from a collision mesh file (STL, OBJ, DAE and the other formats
// assimp reads), in the mesh file's frame with the URDF scale applied; the input of the
// sphere covering (mesh_sphere_covering.hpp).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace surfctl {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< m, scale applied
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices
};

/// Every triangle of every mesh of the file, each sub-mesh placed by its scene node's
/// transform (a DAE's nodes), then multiplied per axis by `scale` (the URDF <mesh scale>).
/// Throws std::invalid_argument with the reason: a scale entry not finite or ≤ 0, a file
/// assimp cannot read (with assimp's words), a file with no triangles.
TriangleMesh loadTriangleMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace surfctl
