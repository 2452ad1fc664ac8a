#pragma once
// TranslatedSurface: any Surface moved rigidly by a translation o — g'(s) = g(s) + o, the
// same parameters, tangents, normals and curvature. It exists so a simulation can place
// the plant's surface somewhere other than where the controller believes it is (the
// "surface moved by 1 cm" fault of docs/robustness.md) for every surface type alike.

#include "surfctl/geometry/surface.hpp"

namespace surfctl {

class TranslatedSurface final : public Surface {
 public:
  /// Throws std::invalid_argument: offset finite.
  TranslatedSurface(const Surface& inner, const Eigen::Vector3d& offset);
  TranslatedSurface(const TranslatedSurface& other);
  TranslatedSurface& operator=(const TranslatedSurface&) = delete;

  const Surface& inner() const { return *inner_; }
  const Eigen::Vector3d& offset() const { return offset_; }

  double minRadiusOfCurvature() const override { return inner_->minRadiusOfCurvature(); }
  double signedDistanceLowerBound(const Eigen::Vector3d& p) const override {
    return inner_->signedDistanceLowerBound(p - offset_);
  }
  double solidHalfThickness() const override { return inner_->solidHalfThickness(); }
  ParamBounds paramBounds() const override { return inner_->paramBounds(); }
  std::unique_ptr<Surface> clone() const override;
  std::string typeName() const override { return "Translated" + inner_->typeName(); }

 protected:
  Eigen::Vector3d pointAt(double s1, double s2) const override { return inner_->point(s1, s2) + offset_; }
  SurfaceTangents tangentsAt(double s1, double s2) const override { return inner_->tangents(s1, s2); }
  Eigen::Vector3d normalAt(double s1, double s2) const override { return inner_->normal(s1, s2); }
  bool poleAt(double s1, double s2) const override { return inner_->isPole(s1, s2); }
  Projection projectPoint(const Eigen::Vector3d& p) const override;
  SurfaceDistance distanceAt(const Eigen::Vector3d& p) const override { return inner_->distance(p - offset_); }
  BorderInsets borderInsetsAt(const Eigen::Vector3d& p) const override;
  double distanceToBorderAt(const Eigen::Vector3d& p) const override;

 private:
  std::unique_ptr<Surface> inner_;
  Eigen::Vector3d offset_;
};

}  // namespace surfctl
