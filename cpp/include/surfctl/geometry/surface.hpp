#pragma once
// Surface: a C² parametric surface g(s1, s2) in the world frame, with the closest-point
// query that the belt zones (BeltZone), the surface contact and the "surface as an
// obstacle" terms are built on. docs/design.md §2.2; the math is in docs/geometry.md.
//
// Conventions shared by every surface:
//  * The normal N is unit and points out of the surface (out of the solid for closed
//    surfaces, along the pose's z axis for a plane patch). It is computed from the
//    geometry itself (for an ellipsoid: the implicit gradient), never as
//    ∂g/∂s1 × ∂g/∂s2, so it is well defined at the poles where that product vanishes.
//  * The signed distance σ(p) is the Euclidean distance from p to the closest point of
//    the surface, positive outside and negative inside. Where the closest point is an
//    interior point of the surface, ∇σ(p) = N at that point.
//  * Open surfaces (Plane, Cylinder, BSplineSurface) are closed into a solid so that σ is
//    continuous everywhere and has no back side: a plane patch is the top face of a slab, a
//    cylinder wall the side of a solid capped cylinder, a B-spline patch the top face of a
//    slab along its normal (docs/geometry.md, "Open surfaces"). σ is then
//    the signed distance to that solid: beyond the patch's border it is the positive
//    distance to the solid (to the border itself above the patch's plane), and
//    Projection::gradient is ∇σ in every case. borderInsets() describes the border
//    (how far inside it the foot of p lies), so the belt zone can end before it.
//  * Where the closest point is not unique (the centre of a sphere, the medial axis of
//    an ellipsoid, the axis of a cylinder) project() returns one of the valid closest
//    points, always the same one for the same p; each surface documents which.
//  * Parameters: a periodic parameter accepts any finite value; a non-periodic one must
//    lie inside its bounds (paramBounds()). Anything else throws std::invalid_argument.
//  * Poles: isPole(s1, s2) is true where the parametrization is singular (the tangents
//    are linearly dependent, e.g. ∂g/∂s1 = 0 at the poles of an ellipsoid). The point
//    and the normal are still correct there; only the tangents degenerate.
//
// Real-time contract: point, tangents, normal, project, signedDistance and
// signedDistanceGradient allocate nothing (fixed-size Eigen only); they throw only on
// invalid input. Surfaces are immutable after construction, so one instance may be
// queried from several threads at once.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>

namespace surfctl {

/// ∂g/∂s1 and ∂g/∂s2 at a parameter point (world frame, not normalized).
struct SurfaceTangents {
  Eigen::Vector3d d_s1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_s2 = Eigen::Vector3d::Zero();
};

/// Result of Surface::project(p).
struct Projection {
  Eigen::Vector2d params = Eigen::Vector2d::Zero();  ///< (s1, s2) of the closest point
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< the closest point g(s1, s2)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< unit outward normal N at the closest point
  double signed_distance = 0.0;                      ///< σ(p): > 0 outside, < 0 inside
  /// ∇σ(p). Equal to `normal` whenever the closest point is an interior point of the
  /// surface (always, for closed surfaces); for a patch point on the border it is
  /// sign(σ)·(p − point)/|σ|, the true gradient of σ there.
  Eigen::Vector3d gradient = Eigen::Vector3d::UnitZ();
};

/// Result of Surface::distance(p): project(p)'s signed distance and gradient only.
struct SurfaceDistance {
  double signed_distance = 0.0;                          ///< σ(p)
  Eigen::Vector3d gradient = Eigen::Vector3d::UnitZ();  ///< ∇σ(p)
};

/// The border of a bounded surface as up to four insets e_i(p): how far the foot of p
/// lies inside border edge i (< 0 beyond it). Plane: u ∓ x, v ∓ y in the patch frame;
/// Cylinder: L ∓ z along the axis (both affine in p, ∇e_i a constant unit vector);
/// BSplineSurface: the foot's parameters scaled by the patch's smallest speed (smooth
/// in p over the belt, bspline_surface.hpp); closed surfaces: none (count = 0).
struct BorderInsets {
  static constexpr int kMax = 4;
  int count = 0;
  std::array<double, kMax> value{};
  std::array<Eigen::Vector3d, kMax> gradient{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  /// min_i e_i, +inf when there is no border.
  double smallest() const;
};

/// Domain of the parameters. A periodic parameter repeats with period max − min and
/// accepts any finite value; a non-periodic one must lie in [min, max].
struct ParamBounds {
  double s1_min = 0.0, s1_max = 0.0, s2_min = 0.0, s2_max = 0.0;
  bool s1_periodic = false, s2_periodic = false;
};

class Surface {
 public:
  virtual ~Surface() = default;

  /// g(s1, s2). Throws std::invalid_argument for a NaN/inf or out-of-bounds parameter.
  Eigen::Vector3d point(double s1, double s2) const;
  /// ∂g/∂s1 and ∂g/∂s2 (zero-length ∂g/∂s1 at a pole).
  SurfaceTangents tangents(double s1, double s2) const;
  /// Unit outward normal at g(s1, s2), correct at the poles too.
  Eigen::Vector3d normal(double s1, double s2) const;
  /// True where the parametrization is singular (see the header comment).
  bool isPole(double s1, double s2) const;

  /// Closest point, signed distance and ∇σ. Throws std::invalid_argument naming "p"
  /// when p has a NaN or infinite coordinate.
  Projection project(const Eigen::Vector3d& p) const;
  /// project(p)'s σ and ∇σ, bit for bit, without the closest point's parameters (what a
  /// clearance needs; a surface whose parameters cost extra work skips it). Throws like project().
  SurfaceDistance distance(const Eigen::Vector3d& p) const;
  double signedDistance(const Eigen::Vector3d& p) const { return distance(p).signed_distance; }
  Eigen::Vector3d signedDistanceGradient(const Eigen::Vector3d& p) const { return distance(p).gradient; }

  /// The paper's ρ_m: the smallest principal radius of curvature over the surface
  /// (+inf for a plane). Offsets along N by less than ρ_m stay regular (docs/design.md §2.2).
  /// A cheap lower bound L ≤ σ(p), for culling far pairs before an exact project():
  /// −inf when the surface has none (the default). Allocation-free, no validation (the
  /// callers are hot loops that check p themselves).
  virtual double signedDistanceLowerBound(const Eigen::Vector3d& p) const;

  /// The border insets at p (see BorderInsets); throws like project() for a non-finite p.
  BorderInsets borderInsets(const Eigen::Vector3d& p) const;
  /// Euclidean distance from p to the border curve (the rim of a patch), +inf for a
  /// closed surface; throws like project() for a non-finite p.
  double distanceToBorder(const Eigen::Vector3d& p) const;
  /// How deep below the surface the solid keeps the surface itself the closest part of
  /// its boundary, away from the border: half the slab of a Plane, the radius of a
  /// Cylinder, +inf for a closed surface (whose depth limit is ρ_m).
  virtual double solidHalfThickness() const;

  virtual double minRadiusOfCurvature() const = 0;
  virtual ParamBounds paramBounds() const = 0;
  virtual std::unique_ptr<Surface> clone() const = 0;
  virtual std::string typeName() const = 0;

 protected:
  Surface() = default;
  Surface(const Surface&) = default;
  Surface& operator=(const Surface&) = default;

  // Implementations receive parameters and points already validated by the public
  // wrappers above, so every surface checks its input the same way.
  virtual Eigen::Vector3d pointAt(double s1, double s2) const = 0;
  virtual SurfaceTangents tangentsAt(double s1, double s2) const = 0;
  virtual Eigen::Vector3d normalAt(double s1, double s2) const = 0;
  virtual bool poleAt(double s1, double s2) const;
  virtual Projection projectPoint(const Eigen::Vector3d& p) const = 0;
  virtual SurfaceDistance distanceAt(const Eigen::Vector3d& p) const;  // default: projectPoint's
  virtual BorderInsets borderInsetsAt(const Eigen::Vector3d& p) const;  // default: no border
  virtual double distanceToBorderAt(const Eigen::Vector3d& p) const;    // default: +inf

 private:
  void checkParams(double s1, double s2) const;
  void checkPoint(const Eigen::Vector3d& p) const;
};

namespace detail {
// Input validation shared by the geometry classes. Each throws std::invalid_argument
// with "<owner>: <field> = <value>, expected <what>"; none allocates unless it throws.
void requireFinite(const char* owner, const char* field, double value);
void requirePositive(const char* owner, const char* field, double value);     // finite, > 0
void requireNonNegative(const char* owner, const char* field, double value);  // finite, >= 0
void requireFinite(const char* owner, const char* field, const Eigen::Vector3d& v);
void requirePositive(const char* owner, const char* field, const Eigen::Vector3d& v);
/// Finite, orthonormal (max |RᵀR − I| ≤ 1e-9) and det R = +1 (± 1e-9).
void requireRotation(const char* owner, const char* field, const Eigen::Matrix3d& R);
/// Rotation part as requireRotation, translation finite, and (for a general
/// Isometry3d built from a matrix) the last row (0, 0, 0, 1).
void requirePose(const char* owner, const char* field, const Eigen::Isometry3d& pose);
/// Wraps an angle into [−π, π) — the range every periodic angle parameter reports.
double wrapAngle(double angle);
/// s1 = longitude ∈ [−π, π) periodic, s2 = latitude ∈ [−π/2, π/2]: the ellipsoid's and the sphere's box.
ParamBounds longitudeLatitudeBounds();
}  // namespace detail

}  // namespace surfctl
