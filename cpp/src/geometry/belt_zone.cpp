#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/model/format.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace surfctl {

namespace {

std::string fmt(double v) { return formatNumber(v); }

}  // namespace

BeltZone::BeltZone(const Surface& surface, double delta, double eps_d, double tip_radius)
    : delta_(delta), eps_d_(eps_d), tip_radius_(tip_radius) {
  detail::requirePositive("BeltZone", "delta", delta);
  detail::requireNonNegative("BeltZone", "eps_d", eps_d);
  detail::requireNonNegative("BeltZone", "tip_radius", tip_radius);
  const double rho_m = surface.minRadiusOfCurvature();
  const std::string rho_text = "rho_m = " + fmt(rho_m) + " (the smallest radius of curvature of the " +
                               surface.typeName() + ")";
  if (!(2.0 * delta < rho_m)) {
    throw std::invalid_argument("BeltZone: delta = " + fmt(delta) + " gives 2*delta = " + fmt(2.0 * delta) +
                                ", expected 2*delta < " + rho_text);
  }
  if (!(eps_d + delta < rho_m)) {
    throw std::invalid_argument("BeltZone: eps_d + delta = " + fmt(eps_d) + " + " + fmt(delta) + " = " +
                                fmt(eps_d + delta) + ", expected eps_d + delta < " + rho_text +
                                ", so that the inner offset g1 stays regular");
  }
  const double depth = delta + eps_d - tip_radius;
  if (!(depth < surface.solidHalfThickness())) {
    throw std::invalid_argument("BeltZone: delta + eps_d - tip_radius = " + fmt(depth) +
                                " (the deepest tip centre of the belt), expected < " +
                                fmt(surface.solidHalfThickness()) + ", half the thickness of the " +
                                surface.typeName() + "'s solid, so the belt never reaches the solid's far side");
  }
  surface_ = surface.clone();
  rho_m_ = rho_m;
  depth_bound_ = rho_m;
}

bool BeltZone::setEpsD(double eps_d) noexcept {
  if (!(std::isfinite(eps_d) && eps_d >= 0.0 && eps_d + delta_ < depth_bound_)) return false;
  eps_d_ = eps_d;
  return true;
}

void BeltZone::setDepthBound(double bound) {
  if (!(bound > eps_d_ + delta_)) {
    throw std::invalid_argument("BeltZone: depth bound = " + fmt(bound) + ", expected a value above eps_d + delta = " +
                                fmt(eps_d_ + delta_));
  }
  depth_bound_ = bound;
}

BeltZone::BeltZone(const BeltZone& other)
    : surface_(other.surface_->clone()),
      delta_(other.delta_),
      eps_d_(other.eps_d_),
      tip_radius_(other.tip_radius_),
      rho_m_(other.rho_m_),
      depth_bound_(other.depth_bound_) {}

BeltZone& BeltZone::operator=(const BeltZone& other) {
  if (this != &other) {
    surface_ = other.surface_->clone();
    delta_ = other.delta_;
    eps_d_ = other.eps_d_;
    tip_radius_ = other.tip_radius_;
    rho_m_ = other.rho_m_;
    depth_bound_ = other.depth_bound_;
  }
  return *this;
}

BeltState BeltZone::state(const Eigen::Vector3d& p) const {
  BeltState s;
  s.projection = surface_->project(p);
  s.gap = s.projection.signed_distance - tip_radius_;
  s.penetration = -s.gap;
  s.h = s.gap + delta_ + eps_d_;
  s.grad_h = s.projection.gradient;
  s.border_clearance = borderClearances(p).smallest();
  s.region = regionOf(s.h);
  // The belt ends at the lateral margin; what is deeper than g1 stays Inside.
  if (s.border_clearance < 0.0 && s.region != BeltRegion::Inside) s.region = BeltRegion::Outside;
  return s;
}

BorderInsets BeltZone::borderClearances(const Eigen::Vector3d& p) const {
  BorderInsets c = surface_->borderInsets(p);
  for (int i = 0; i < c.count; ++i) c.value[static_cast<std::size_t>(i)] -= lateralMargin();
  return c;
}

namespace {

// Distances in these messages to 0.1 mm: "0.05", not the last bits of a subtraction.
std::string roundedMetres(double metres) { return fmt(std::round(metres * 1e4) / 1e4); }

std::string marginText(const BeltZone& z) {
  return "the border margin 2*delta + eps_d = " + fmt(z.borderMargin()) + " m (the belt zone ends delta + eps_d = " +
         fmt(z.lateralMargin()) + " m inside the border, docs/geometry.md, Open surfaces)";
}

}  // namespace

std::string BeltZone::borderProblem(const Eigen::Vector3d& p) const {
  const double inset = surface_->borderInsets(p).smallest();
  if (inset >= borderMargin()) return "";
  return "its closest surface point lies " + roundedMetres(inset) + " m inside the " + surface_->typeName() +
         "'s border (negative: beyond it); expected at least " + marginText(*this);
}

std::string BeltZone::startBorderProblem(const Eigen::Vector3d& tip) const {
  const double d = surface_->distanceToBorder(tip);
  if (d >= borderMargin()) return "";
  return "the tip centre is " + roundedMetres(d) + " m from the " + surface_->typeName() +
         "'s border; expected at least " + marginText(*this);
}

BeltLevel BeltZone::level(const Eigen::Vector3d& p) const {
  const SurfaceDistance sd = surface_->distance(p);
  BeltLevel l;
  l.gap = sd.signed_distance - tip_radius_;
  l.h = l.gap + delta_ + eps_d_;  // as state() rounds it
  l.grad_h = sd.gradient;
  return l;
}

double BeltZone::h(const Eigen::Vector3d& p) const { return level(p).h; }

Eigen::Vector3d BeltZone::hGradient(const Eigen::Vector3d& p) const { return level(p).grad_h; }

BeltRegion BeltZone::regionOf(double h) const {
  if (h < 0.0) return BeltRegion::Inside;
  if (h <= delta_) return BeltRegion::InternalBelt;
  if (h <= 2.0 * delta_) return BeltRegion::ExternalBelt;
  return BeltRegion::Outside;  // also NaN: never inside a belt by accident
}

Eigen::Vector3d BeltZone::gPrime(double s1, double s2) const {
  return surface_->point(s1, s2) - eps_d_ * surface_->normal(s1, s2);
}

Eigen::Vector3d BeltZone::g1(double s1, double s2) const {
  return surface_->point(s1, s2) - (delta_ + eps_d_) * surface_->normal(s1, s2);
}

Eigen::Vector3d BeltZone::g2(double s1, double s2) const {
  return surface_->point(s1, s2) + (delta_ - eps_d_) * surface_->normal(s1, s2);
}

Eigen::Vector3d BeltZone::tipCenterAt(double s1, double s2, double h) const {
  detail::requireFinite("BeltZone", "h", h);
  return surface_->point(s1, s2) + (h - delta_ - eps_d_ + tip_radius_) * surface_->normal(s1, s2);
}

double BeltZone::betaB(double h) const {
  const double e = h - delta_;
  return (delta_ * delta_ - e * e) / (delta_ * delta_);
}

double BeltZone::betaBDerivative(double h) const { return -2.0 * (h - delta_) / (delta_ * delta_); }

}  // namespace surfctl
