#pragma once
// Covering spheres for a robot's collision geometry (docs/design.md §2.3).
//
// The navigation function and the plant see the robot's volume as spheres fixed in
// the link frames. This generates them from the URDF <collision> primitives so that
// every primitive lies inside the union of its spheres:
//   sphere            → itself;
//   cylinder (r, L)   → n = ceil(L / (ratio·r)) spheres on the axis, spacing s = L/n,
//                       radius sqrt(r² + (s/2)²) (each covers its slice of the cylinder);
//   box (a ≤ b ≤ c)   → the same along the longest edge c, with the cross-section's
//                       half-diagonal sqrt(a² + b²)/2 in place of r;
//   mesh              → the file found by resolveMeshPath (mesh_path.hpp: package://, relative
//                       to the URDF, absolute), read with the URDF scale and covered by
//                       cachedMeshCovering (mesh_sphere_covering.hpp), placed by the origin;
//                       a mesh that cannot be found or read is reported in `skipped` and, by
//                       bodyModel, as an unusable shape of its link, with the reason;
//   a primitive of zero size → not covered, reported the same way.
// The overshoot of a covering — how far its spheres reach beyond the primitive — is
// R − min(section half-sizes, s/2) for the spheres of radius R at spacing s (the
// farthest sphere point lies along the primitive's thinnest direction; docs/geometry.md).
// `spacing_ratio` (default 1: spacing ≤ the section radius, spheres at most ~12 % fatter
// than the primitive) trades tightness for sphere count.
#include <string>
#include <vector>

#include "surfctl/geometry/body_sphere.hpp"
#include "surfctl/model/robot_model.hpp"

namespace surfctl {

/// Where mesh files are found (geometry/mesh_path.hpp).
struct MeshSearch {
  std::string urdf_path;                   ///< the URDF file: relative names and the folders above it
  std::vector<std::string> package_paths;  ///< searched first for package:// names (robot.package_paths)
};

struct BodySphereSet {
  std::vector<BodySphere> spheres;
  std::vector<std::string> skipped;  ///< "link/shape-index: reason" for shapes not covered
};

/// Spheres covering every collision shape of every link of the chain (base included); mesh
/// files found through `meshes`. Throws std::invalid_argument when spacing_ratio is not
/// finite or ≤ 0.
BodySphereSet bodySpheresFromCollisionGeometry(const RobotModel& model, double spacing_ratio = 1.0,
                                               const MeshSearch& meshes = {});

/// What the spheres of one link of the chain come from, for the reports of `surfctl check`,
/// `surfctl model` and summary.json (docs/geometry.md, "The body model").
struct LinkBodyModel {
  std::string link;
  int link_index = -1;
  bool moving = false;    ///< an actuated joint lies between the base and this link
  bool has_mass = false;  ///< a URDF <inertial> with mass > 0: a physical body, not a frame
  std::string source = "none";  ///< "collision" (the covering), "explicit" (robot.body_spheres), "none"
  int spheres = 0;
  /// Farthest reach of the covering beyond its shapes (for a mesh, the bound of
  /// mesh_sphere_covering.hpp), m; 0 for URDF spheres, NaN for
  /// explicit spheres (the user's spheres have no primitive to compare with) and none.
  double overshoot = 0.0;
  std::vector<std::string> unusable;  ///< collision shapes that could not be covered, with why
  /// A hole: the link has unusable shapes (a partial model is a hole too), or it has mass and
  /// no collision geometry, and no explicit spheres replace them.
  bool missing = false;
};

struct BodyModel {
  std::vector<BodySphere> spheres;   ///< explicit spheres first for the links they name, then the covering
  std::vector<LinkBodyModel> links;  ///< every link of the chain, base first
  bool complete() const;
  /// The holes, one line per link: "link 'x' (file): ..."; empty when complete.
  std::string missingDescription(const std::string& urdf) const;
};

/// The body model of a chain: the covering of every link's collision shapes (mesh files found
/// through `meshes`), except the links named by `explicit_spheres` (validated as by
/// validateBodySpheres), whose spheres replace the covering. Throws std::invalid_argument on
/// a bad spacing_ratio or sphere.
BodyModel bodyModel(const RobotModel& model, double spacing_ratio = 1.0,
                    const std::vector<BodySphere>& explicit_spheres = {}, const MeshSearch& meshes = {});

/// Check user-given spheres against a model: link index on the chain, finite centre,
/// finite radius > 0. Throws std::invalid_argument naming the sphere and field.
void validateBodySpheres(const RobotModel& model, const std::vector<BodySphere>& spheres);

}  // namespace surfctl
