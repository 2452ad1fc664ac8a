#include "surfctl/geometry/translated_surface.hpp"

namespace surfctl {

TranslatedSurface::TranslatedSurface(const Surface& inner, const Eigen::Vector3d& offset)
    : inner_(inner.clone()), offset_(offset) {
  detail::requireFinite("TranslatedSurface", "offset", offset);
}

TranslatedSurface::TranslatedSurface(const TranslatedSurface& other)
    : Surface(other), inner_(other.inner_->clone()), offset_(other.offset_) {}

std::unique_ptr<Surface> TranslatedSurface::clone() const { return std::make_unique<TranslatedSurface>(*this); }

Projection TranslatedSurface::projectPoint(const Eigen::Vector3d& p) const {
  // σ, ∇σ, N and the parameters are invariant under the translation; only the closest
  // point moves with it.
  Projection pr = inner_->project(p - offset_);
  pr.point += offset_;
  return pr;
}

BorderInsets TranslatedSurface::borderInsetsAt(const Eigen::Vector3d& p) const {
  return inner_->borderInsets(p - offset_);  // affine insets: same gradients
}

double TranslatedSurface::distanceToBorderAt(const Eigen::Vector3d& p) const {
  return inner_->distanceToBorder(p - offset_);
}

}  // namespace surfctl
