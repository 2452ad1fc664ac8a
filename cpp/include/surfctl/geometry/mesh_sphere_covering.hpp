#pragma once
// Spheres covering a triangle mesh (docs/body-model.md, "Covering a mesh").
//
// Slabs along the mesh's principal axis: n = ceil(L / (spacing_ratio · r)) slabs of equal
// width, L the mesh's extent along the axis and r the half-diagonal of its cross-section's
// extents (the box rule of body_sphere_covering.hpp), n ≤ 64. Every triangle is clipped to
// every slab it crosses; each slab's sphere bounds the clipped polygons' corners (the slab's
// mesh vertices and the points where edges cross its planes). Why that covers: a ball is
// convex, the part of a triangle in a slab is the convex hull of its clipped corners, and the
// part of a closed mesh's solid in a slab is in the convex hull of its boundary there — so
// every vertex, every point of every triangle and (for a closed mesh) the whole solid lie in
// the union. Each radius gets 1 nm on top against rounding.
//
// The overshoot is an upper bound of how far a point of the union can be from the mesh: for a
// sphere (c, R), R − d(c, surface) when the mesh is closed and c inside it (the ball of radius
// d(c, surface) around c is solid), else R + d(c, surface). A clearance computed from the
// spheres is therefore never larger than the mesh's true clearance, and at most the overshoot
// smaller. Cost: O(n·T) for the clipping plus O(S·T) point–triangle distances and winding
// numbers for S spheres and T triangles; the Panda's collision meshes take well under 1 ms each.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "surfctl/geometry/triangle_mesh.hpp"

namespace surfctl {

struct MeshCovering {
  std::vector<Eigen::Vector3d> centers;  ///< in the mesh's frame (scale applied), m
  std::vector<double> radii;             ///< m, > 0
  double overshoot = 0.0;                ///< bound on the union's reach beyond the mesh, m
  bool closed = false;                   ///< every edge shared by exactly two triangles
  int triangles = 0;
  int vertices = 0;
};

/// Covers `mesh`. Throws std::invalid_argument when spacing_ratio is not finite or ≤ 0 or the
/// mesh has no triangles.
MeshCovering coverMesh(const TriangleMesh& mesh, double spacing_ratio = 1.0);

/// The covering of the mesh file at `path` (loadTriangleMesh with `scale`, then coverMesh),
/// computed once per process for each (path, modification time, size, scale, spacing_ratio)
/// and then served from memory (thread-safe). Throws as loadTriangleMesh and coverMesh.
MeshCovering cachedMeshCovering(const std::string& path, const Eigen::Vector3d& scale, double spacing_ratio);

/// Distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5).
double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

}  // namespace surfctl
