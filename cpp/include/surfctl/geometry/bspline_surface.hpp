#pragma once
// BSplineSurface: a tensor-product B-spline patch, the freeform surface of CAD
// (docs/geometry.md, "B-spline patch"):
//
//   g(s1, s2) = Σ_r Σ_c N_c(s1) N_r(s2) P[r][c],   (s1, s2) ∈ [0, 1]²
//
// with clamped uniform knots (ClampedUniformBasis) of the same degree in both directions;
// the rows of the control grid run along s2, its columns along s1. The free side (where
// the tool comes from) is where ∂g/∂s1 × ∂g/∂s2 points; flip_normal reverses it.
//
// Like the plane patch it is closed into a solid, a slab of thickness T along −N (the
// points g(s) − t N(s), t ∈ [0, T]), so σ is continuous everywhere, positive past the
// border and behind the slab, and the belt's border mechanism (borderInsets, the lateral
// margin, β_E) applies unchanged:
//  * foot of p (the closest patch point, found by a grid seed and projected Newton) inside
//    the patch, p = x + t N: σ = t above it (t ≥ 0), max(t, −T − t, −e) within the slab
//    (e = the smallest border inset), −T − t behind it;
//  * foot on the border: σ = the distance from p to the border point's normal segment
//    {x − t N, t ∈ [0, T]}, which is 0 where the interior formula's −e reaches 0.
// `point` = p − σ∇σ (the closest point of the solid's boundary; g(params) where the
// patch itself is closest).
// Border insets: e = ℓ1·s1, ℓ1·(1 − s1), ℓ2·s2, ℓ2·(1 − s2) at the foot, ℓ_i the smallest
// speed |∂g/∂s_i| over the patch (so e never exceeds the distance along the isoparametric
// line to the edge); beyond an edge the (negative) tangential distance past it.
// ρ_m: the largest |principal curvature| sampled on a dense grid and refined by a
// compass search.

#include <vector>

#include "surfctl/geometry/bspline_basis.hpp"
#include "surfctl/geometry/surface.hpp"

namespace surfctl {

/// g and its first and second partial derivatives at one parameter point.
struct BSplineDerivatives {
  Eigen::Vector3d point, d1, d2, d11, d12, d22;  // d1 = ∂g/∂s1, d12 = ∂²g/∂s1∂s2, ...
};

class BSplineSurface final : public Surface {
 public:
  static constexpr double kDefaultThickness = 0.2;
  static constexpr int kMinDegree = 3;  // C² across the knots needs degree >= 3
  static constexpr int kMaxDegree = ClampedUniformBasis::kMaxDegree;

  /// control_points[r][c]: row r along s2, column c along s1; at least (degree + 1) ×
  /// (degree + 1), every row as long as the first, every coordinate finite. Throws
  /// std::invalid_argument naming the field: a degree outside [3, 5], a too small or
  /// ragged grid, a non-finite point, a normal that vanishes somewhere on the patch
  /// (coincident control points), thickness not finite > 0 or not below ρ_m.
  BSplineSurface(const std::vector<std::vector<Eigen::Vector3d>>& control_points, int degree = 3,
                 bool flip_normal = false, double thickness = kDefaultThickness);

  int degree() const { return basis1_.degree(); }
  int rows() const { return basis2_.count(); }
  int cols() const { return basis1_.count(); }
  const Eigen::Vector3d& controlPoint(int row, int col) const { return cp_[index(row, col)]; }
  bool flipNormal() const { return flip_; }
  double thickness() const { return thickness_; }

  /// g, ∂g and ∂²g at (s1, s2); throws like point() for bad parameters.
  BSplineDerivatives derivatives(double s1, double s2) const;
  /// The principal curvatures (κ1 <= κ2, positive where the patch bends away from N).
  Eigen::Vector2d principalCurvatures(double s1, double s2) const;

  double minRadiusOfCurvature() const override { return rho_m_; }
  double solidHalfThickness() const override { return 0.5 * thickness_; }
  double signedDistanceLowerBound(const Eigen::Vector3d& p) const override;
  ParamBounds paramBounds() const override;
  std::unique_ptr<Surface> clone() const override;
  std::string typeName() const override { return "BSplineSurface"; }

 protected:
  Eigen::Vector3d pointAt(double s1, double s2) const override;
  SurfaceTangents tangentsAt(double s1, double s2) const override;
  Eigen::Vector3d normalAt(double s1, double s2) const override;
  Projection projectPoint(const Eigen::Vector3d& p) const override;
  BorderInsets borderInsetsAt(const Eigen::Vector3d& p) const override;
  double distanceToBorderAt(const Eigen::Vector3d& p) const override;

 private:
  /// The closest patch point: params, whether each parameter sits on a bound, and ½|g − p|².
  struct Foot {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    bool on_bound[2] = {false, false};
    double half_sq = 0.0;
  };

  std::size_t index(int row, int col) const { return static_cast<std::size_t>(row * cols() + col); }
  BSplineDerivatives evaluate(double s1, double s2, int order) const;
  Eigen::Vector3d unitNormal(const BSplineDerivatives& d) const;
  /// Projected Newton on ½|g(s) − p|² over the box [0, 1]², from `seed`; a coordinate
  /// with fixed[i] stays at its seed value (the border curves).
  Foot descend(const Eigen::Vector3d& p, Eigen::Vector2d seed, const bool fixed[2]) const;
  Foot foot(const Eigen::Vector3d& p) const;
  BorderInsets insetsAt(const Eigen::Vector3d& p, const Foot& f, const BSplineDerivatives& d) const;
  double largestCurvature(double s1, double s2) const;
  void sampleAndValidate();

  ClampedUniformBasis basis1_, basis2_;  // along s1 (columns), along s2 (rows)
  std::vector<Eigen::Vector3d> cp_;      // row-major, rows along s2
  bool flip_;
  double thickness_;
  double rho_m_ = 0.0;
  double speed1_ = 0.0, speed2_ = 0.0;  // ℓ1, ℓ2: the smallest |∂g/∂s1|, |∂g/∂s2| sampled
  // The seed grid: per_span samples per knot interval and direction, so each sample lies
  // in one span; each span's patch lies in the box of its (degree + 1)² control points
  // (the convex-hull property), which lets the seed search skip the spans that are far.
  int per_span1_ = 0, per_span2_ = 0, grid_n1_ = 0, grid_n2_ = 0;
  std::vector<Eigen::Vector3d> grid_points_;
  std::vector<Eigen::Vector3d> span_lo_, span_hi_;  // span (a, b) at a + b * spans along s1
  double spanBoxDistanceSq(std::size_t span, const Eigen::Vector3d& p, double grow) const;
  void scanSpan(int a, int b, const Eigen::Vector3d& p, double* best_d, int* best_i, int seeds) const;
};

}  // namespace surfctl
