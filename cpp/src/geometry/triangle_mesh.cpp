#include "surfctl/geometry/triangle_mesh.hpp"
#include "surfctl/model/format.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <stdexcept>

namespace surfctl {
namespace {

// Appends the triangles of `node` and its children, each placed by the accumulated node
// transform (DAE files place sub-meshes by nodes; STL and OBJ have one identity node).
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const Eigen::Vector3d& scale,
             TriangleMesh& out) {
  // The root's transform is assimp's own up-axis conversion (a Z_UP Collada file turned Y-up):
  // ROS tools and coal ignore it, and so do we — the mesh stays in the frame its file uses.
  const aiMatrix4x4 T = &node == scene.mRootNode ? parent : parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by SortByPType carry no volume
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], T, scale, out);
}

}  // namespace

TriangleMesh loadTriangleMesh(const std::string& path, const Eigen::Vector3d& scale) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(scale[a]) || scale[a] <= 0.0) {
      throw std::invalid_argument("scale = (" + formatNumber(scale.x()) + ", " + formatNumber(scale.y()) + ", " +
                                  formatNumber(scale.z()) + "), expected finite values > 0");
    }
  }
  Assimp::Importer importer;
  // Normals dropped so that JoinIdenticalVertices merges by position (an STL repeats each
  // vertex per face).
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_DropNormals | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw std::invalid_argument("mesh file '" + path + "' cannot be read: " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  if (mesh.triangles.empty()) throw std::invalid_argument("mesh file '" + path + "' has no triangles");
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument("mesh file '" + path + "' has a non-finite vertex");
  }
  return mesh;
}

}  // namespace surfctl
