#pragma once
// BeltZone: the paper's belt zones (§III.A, Fig. 2; docs/design.md §2.2) around a surface,
// for a tool whose tip is a sphere of radius r_tip centred at p.
//
//   gap          d(p) = σ(p) − r_tip          (tip-sphere-to-surface distance; < 0 pressing)
//   penetration  ε⊥   = −d
//   level        h(p) = d(p) + δ + ε_d,  ∇h = ∇σ (= N at the closest point)
//
// h = 0 on g1, h = δ on g' (the tip presses by ε_d, so the spring answers K_e ε_d = F_d),
// h = 2δ on g2. The offset surfaces are the loci of the tip sphere's deepest point
// p − r_tip N (for r_tip = 0, of the tool point itself):
//   g'(s) = g − ε_d N,   g1(s) = g − (δ + ε_d) N,   g2(s) = g + (δ − ε_d) N,
// and tipCenterAt(s, h) gives the tip centre g + (h − δ − ε_d + r_tip) N on level h.
//
// Regions (the paper's sets: I = {λ ∈ [0, 1]} between g' and g1, boundaries included;
// E = {λ ∈ (0, 1]} between g' and g2, g' itself excluded):
//   Outside       h > 2δ
//   ExternalBelt  δ < h ≤ 2δ     (E)
//   InternalBelt  0 ≤ h ≤ δ      (I)
//   Inside        h < 0
//
// β_B(h) = (δ² − (h − δ)²)/δ²: 0 on g1 and g2, 1 on g', negative outside the belt.
//
// Bounded surfaces (Plane, Cylinder; docs/geometry.md, "Open surfaces"): the belt exists only where the
// foot of the tip centre lies inside the border by the lateral margin m = δ + ε_d, i.e.
// every border clearance c_i = e_i − m (e_i the surface's border insets) is ≥ 0; elsewhere
// a point that would be in a belt is Outside. Within that margin the closest point of the
// closed solid is on the surface itself at every belt depth (≤ δ + ε_d − r_tip < m), so h
// is as smooth there as on a closed surface. The navigation function bounds mode B by the
// c_i (its border factor, docs/navigation.md §1), and set-up refuses a target, path or
// start within borderMargin() = m + δ of the border (the border factor is 1 there).
//
// Validity (checked at construction): 2δ < ρ_m (the paper's condition) and
// ε_d + δ < ρ_m, so the innermost offset g1 is still a regular surface and every point
// of the belt has a unique closest point on g (the (s1, s2) of the paper's bijection);
// and δ + ε_d − r_tip < the surface's solidHalfThickness(), so the deepest tip centre of
// the belt is nearer the surface than the solid's far side.
// The zone keeps its own clone of the surface. Queries are allocation-free.

#include <memory>
#include <string>

#include "surfctl/geometry/surface.hpp"

namespace surfctl {

enum class BeltRegion { Outside, ExternalBelt, InternalBelt, Inside };

struct BeltState {
  double h = 0.0;
  Eigen::Vector3d grad_h = Eigen::Vector3d::Zero();
  double gap = 0.0;          ///< d = σ(p) − r_tip
  double penetration = 0.0;  ///< ε⊥ = −gap
  Projection projection;     ///< closest point of the tip centre on g
  /// min_i c_i, how far inside the belt's lateral margin the foot lies (+inf without a border).
  double border_clearance = 0.0;
  BeltRegion region = BeltRegion::Outside;
};

/// The level part of BeltState (state()'s h, ∇h and gap, bit for bit), without the closest
/// point's parameters, the border and the region: what the control step needs each period.
struct BeltLevel {
  double h = 0.0;
  Eigen::Vector3d grad_h = Eigen::Vector3d::Zero();
  double gap = 0.0;  ///< σ(p) − r_tip
};

class BeltZone {
 public:
  /// Throws std::invalid_argument naming the field: delta finite > 0, eps_d finite ≥ 0,
  /// tip_radius finite ≥ 0, 2·delta < ρ_m and eps_d + delta < ρ_m (the message gives
  /// the offending value and ρ_m).
  BeltZone(const Surface& surface, double delta, double eps_d, double tip_radius);
  BeltZone(const BeltZone& other);
  BeltZone& operator=(const BeltZone& other);
  /// A moved-from BeltZone may only be assigned to or destroyed.
  BeltZone(BeltZone&&) noexcept = default;
  BeltZone& operator=(BeltZone&&) noexcept = default;
  ~BeltZone() = default;

  const Surface& surface() const { return *surface_; }
  double delta() const { return delta_; }
  double epsD() const { return eps_d_; }
  double tipRadius() const { return tip_radius_; }
  /// ρ_m of the surface (the bound of the validity checks).
  double minRadiusOfCurvature() const { return rho_m_; }
  /// Move the zone to a new desired depth (the outer force loop, control/force_adaptation.hpp).
  /// Returns false and changes nothing unless eps_d is finite, ≥ 0 and eps_d + δ < depthBound().
  /// Allocation-free, no throw.
  bool setEpsD(double eps_d) noexcept;
  /// The bound eps_d + δ must stay below when the depth moves: ρ_m (the whole surface's), or
  /// the reach of the work region (geometry/normal_reach.hpp) where the tool can be while
  /// the depth adapts (docs/force.md §1). Throws std::invalid_argument unless bound is > 0 and
  /// above the present eps_d + δ.
  void setDepthBound(double bound);
  double depthBound() const { return depth_bound_; }

  /// h(p) and ∇h(p) for the tip centre p. Throw std::invalid_argument naming "p" if p is
  /// not finite.
  double h(const Eigen::Vector3d& p) const;
  Eigen::Vector3d hGradient(const Eigen::Vector3d& p) const;
  BeltState state(const Eigen::Vector3d& p) const;
  /// state(p)'s h, ∇h and gap from Surface::distance (cheaper). Throws like h().
  BeltLevel level(const Eigen::Vector3d& p) const;
  BeltRegion region(const Eigen::Vector3d& p) const { return state(p).region; }
  /// The classification of a level value (boundary conventions above), ignoring the border.
  BeltRegion regionOf(double h) const;

  /// The lateral margin m = δ + ε_d and the set-up margin m + δ (header comment).
  double lateralMargin() const { return delta_ + eps_d_; }
  double borderMargin() const { return lateralMargin() + delta_; }
  /// The border clearances c_i = e_i − m with their (constant) gradients; count = 0 for
  /// a closed surface. Throws std::invalid_argument naming "p" if p is not finite.
  BorderInsets borderClearances(const Eigen::Vector3d& p) const;
  /// Set-up checks (the C++ builder and the Python set-up share these messages): "" when
  /// the foot of the surface point p lies at least borderMargin() inside the border,
  /// else why not. The start's check is on the distance of the tip centre to the
  /// border curve instead, since a start is away from the surface.
  std::string borderProblem(const Eigen::Vector3d& p) const;
  std::string startBorderProblem(const Eigen::Vector3d& tip) const;

  /// Offset surfaces (loci of the tip's deepest point), see the header comment.
  Eigen::Vector3d gPrime(double s1, double s2) const;
  Eigen::Vector3d g1(double s1, double s2) const;
  Eigen::Vector3d g2(double s1, double s2) const;
  /// The tip centre above g(s1, s2) whose level is h: g + (h − δ − ε_d + r_tip) N.
  Eigen::Vector3d tipCenterAt(double s1, double s2, double h) const;

  /// β_B(h) = (δ² − (h − δ)²)/δ² and dβ_B/dh = −2(h − δ)/δ².
  double betaB(double h) const;
  double betaBDerivative(double h) const;

 private:
  std::unique_ptr<Surface> surface_;
  double delta_, eps_d_, tip_radius_, rho_m_ = 0.0, depth_bound_ = 0.0;
};

}  // namespace surfctl
