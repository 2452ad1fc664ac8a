#pragma once
// LeadInPath: the destination curve of a path that starts away from where the tool stands
// (docs/navigation.md §4.1, docs/reference.md §4).
//
// The tool stands at s_from (the stabilization target); the requested path s(u) starts at
// s(0) ≠ s_from. Rather than a far destination (which stalls a navigation function inside
// the thin belt zone), the destination is a curve in (s1, s2) that starts at s_from and
// merges onto the *moving* path point:
//
//   c(u) = s(u) + (1 − b(u)) Δ,   Δ = s_from − s(0),   b(u) = σ(min(u / r, 1)),
//
// σ the quintic smoothstep 10x³ − 15x⁴ + 6x⁵ and r ∈ (0, 1] the merge fraction. c(0) =
// s_from, c(u) = s(u) for u ≥ r, and c is C² (σ' = σ'' = 0 at 0 and 1), so the lifted
// reference (liftPath) is C² and at rest at both ends. Lifted with the path's own time
// scaling u(t), the path's point at u(t) is the tracking target while c(u(t)) is the
// destination: the error against the path starts at |x(s_from) − x(s(0))| and vanishes
// once u(t) ≥ r (up to the controller's tracking error).
//
// Immutable; queries allocate nothing.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "surfctl/reference/surface_path.hpp"

namespace surfctl {

class LeadInPath final : public SurfacePath {
 public:
  /// Throws std::invalid_argument naming the field: path non-null, from finite,
  /// merge_fraction finite in (0, 1].
  LeadInPath(std::shared_ptr<const SurfacePath> path, const Eigen::Vector2d& from, double merge_fraction);

  /// The requested path (the tracking target).
  const SurfacePath& path() const { return *path_; }
  std::shared_ptr<const SurfacePath> pathPtr() const { return path_; }
  const Eigen::Vector2d& from() const { return from_; }
  double mergeFraction() const { return merge_; }
  /// s_from − s(0), in parameter units.
  const Eigen::Vector2d& offset() const { return offset_; }
  /// The merge weight b(u) ∈ [0, 1] (1: the destination is on the path).
  double merged(double u) const;

  bool closed() const override { return false; }
  std::unique_ptr<SurfacePath> clone() const override { return std::make_unique<LeadInPath>(*this); }
  std::string describe() const override;

 protected:
  Eigen::Vector2d paramsAt(double u) const override;
  Eigen::Vector2d derivativeAt(double u) const override;
  Eigen::Vector2d secondDerivativeAt(double u) const override;

 private:
  std::shared_ptr<const SurfacePath> path_;
  Eigen::Vector2d from_, offset_;
  double merge_;
};

/// The curve to lift for `path` when the tool stands at `from`: `path` itself when it starts
/// there (within 1e-12 in parameter units), else a LeadInPath merging onto it over
/// merge_fraction of u.
std::shared_ptr<const SurfacePath> destinationPath(std::shared_ptr<const SurfacePath> path, const Eigen::Vector2d& from,
                                                   double merge_fraction);

}  // namespace surfctl
