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
#include <limits>
#include <string>
#include <utility>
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

/// What the spheres of one link come from, for the reports of `surfctl check`, `surfctl model`
/// and summary.json (docs/geometry.md, "The body model"; docs/body-model.md for the links off
/// the chain).
struct LinkBodyModel {
  std::string link;
  int link_index = -1;  ///< the chain link whose frame its spheres are in (the carrier for an attached link)
  /// For a link off the chain (RobotModel::attachedLinks): the chain link that carries it, and
  /// the passive joints on the way with the positions it is placed at; empty for a chain link.
  std::string attached_to;
  std::vector<std::pair<std::string, double>> passive_joints;
  bool moving = false;    ///< an actuated joint lies between the base and this link
  bool has_mass = false;  ///< a URDF <inertial> with mass > 0: a physical body, not a frame
  std::string source = "none";  ///< "collision" (the covering), "explicit" (robot.body_spheres), "none"
  int spheres = 0;
  /// Farthest reach of the covering beyond its shapes (for a mesh, the bound of
  /// mesh_sphere_covering.hpp), m; 0 for URDF spheres, NaN for
  /// explicit spheres (the user's spheres have no primitive to compare with) and none.
  double overshoot = 0.0;
  std::vector<std::string> unusable;  ///< collision shapes that could not be covered, with why
  /// For a chain link with explicit spheres: how far the collision geometry in its frame (its
  /// own and its attached links') reaches outside their union — the largest distance outside of
  /// the mesh vertices and triangle centroids or primitive surface samples, m; 0 when inside,
  /// NaN when not checked (no explicit spheres, or geometry that could not be read).
  double uncovered = std::numeric_limits<double>::quiet_NaN();
  /// A hole: the link has unusable shapes (a partial model is a hole too), or it has mass and
  /// no collision geometry, and no explicit spheres replace them; or its explicit spheres leave
  /// some of its collision geometry outside (uncovered > kUncoveredTolerance).
  bool missing = false;
};

/// Geometry farther than this outside the explicit spheres is a hole (rounding of the samples'
/// transforms stays far below it), m.
inline constexpr double kUncoveredTolerance = 1e-6;

struct BodyModel {
  std::vector<BodySphere> spheres;   ///< explicit spheres first for the links they name, then the covering
  std::vector<LinkBodyModel> links;  ///< every chain link, base first, each followed by the links it carries
  bool complete() const;
  /// The holes, one line per link: "link 'x' (file): ..."; empty when complete.
  std::string missingDescription(const std::string& urdf) const;
};

/// The body model of a chain: the covering of every link's collision shapes (mesh files found
/// through `meshes`) and of every attached link's (placed at the model's passive joint
/// positions, in its carrier's frame), except the chain links named by `explicit_spheres`
/// (validated as by validateBodySpheres), whose spheres replace the covering of that link and
/// of the links it carries. Throws std::invalid_argument on a bad spacing_ratio or sphere.
BodyModel bodyModel(const RobotModel& model, double spacing_ratio = 1.0,
                    const std::vector<BodySphere>& explicit_spheres = {}, const MeshSearch& meshes = {});

/// Check user-given spheres against a model: link index on the chain, finite centre,
/// finite radius > 0. Throws std::invalid_argument naming the sphere and field.
void validateBodySpheres(const RobotModel& model, const std::vector<BodySphere>& spheres);

}  // namespace surfctl
