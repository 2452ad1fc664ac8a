#include <limits>
#include "surfctl/geometry/surface.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace surfctl {

namespace {

// %.10g keeps messages short ("-0.2", not "-0.20000000000000001") while still showing
// values that differ only slightly from an accepted one.
std::string fmt(double v) { return formatNumber(v); }

std::string fmtVec(const Eigen::Vector3d& v) {
  return "(" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + ")";
}

[[noreturn]] void fail(const char* owner, const std::string& what) {
  throw std::invalid_argument(std::string(owner) + ": " + what);
}

constexpr double kRotationTolerance = 1e-9;

}  // namespace

// ---------------------------------------------------------------- validation

namespace detail {

void requireFinite(const char* owner, const char* field, double value) {
  if (!std::isfinite(value)) fail(owner, std::string(field) + " = " + fmt(value) + ", expected a finite value");
}

void requirePositive(const char* owner, const char* field, double value) {
  if (!std::isfinite(value) || !(value > 0.0))
    fail(owner, std::string(field) + " = " + fmt(value) + ", expected a finite value > 0");
}

void requireNonNegative(const char* owner, const char* field, double value) {
  if (!std::isfinite(value) || !(value >= 0.0))
    fail(owner, std::string(field) + " = " + fmt(value) + ", expected a finite value >= 0");
}

void requireFinite(const char* owner, const char* field, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i]))
      fail(owner, std::string(field) + "[" + std::to_string(i) + "] = " + fmt(v[i]) +
                      ", expected a finite value (" + field + " = " + fmtVec(v) + ")");
  }
}

void requirePositive(const char* owner, const char* field, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i]) || !(v[i] > 0.0))
      fail(owner, std::string(field) + "[" + std::to_string(i) + "] = " + fmt(v[i]) +
                      ", expected a finite value > 0");
  }
}

void requireRotation(const char* owner, const char* field, const Eigen::Matrix3d& R) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(R(r, c)))
        fail(owner, std::string(field) + "(" + std::to_string(r) + ", " + std::to_string(c) + ") = " +
                        fmt(R(r, c)) + ", expected a finite value");
  const double orth_err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth_err > kRotationTolerance)
    fail(owner, std::string(field) + " is not orthonormal: max |R^T R - I| = " + fmt(orth_err) +
                    ", expected a rotation matrix (tolerance " + fmt(kRotationTolerance) + ")");
  const double det = R.determinant();
  if (std::abs(det - 1.0) > kRotationTolerance)
    fail(owner, std::string(field) + " has det = " + fmt(det) +
                    ", expected a proper rotation with det = +1 (tolerance " + fmt(kRotationTolerance) + ")");
}

void requirePose(const char* owner, const char* field, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix4d& m = pose.matrix();
  const bool last_row_ok = m(3, 0) == 0.0 && m(3, 1) == 0.0 && m(3, 2) == 0.0 && m(3, 3) == 1.0;
  if (!last_row_ok)
    fail(owner, std::string(field) + " has last row (" + fmt(m(3, 0)) + ", " + fmt(m(3, 1)) + ", " +
                    fmt(m(3, 2)) + ", " + fmt(m(3, 3)) + "), expected (0, 0, 0, 1)");
  const std::string rotation_field = std::string(field) + ".rotation";
  const std::string translation_field = std::string(field) + ".translation";
  requireRotation(owner, rotation_field.c_str(), pose.linear());
  requireFinite(owner, translation_field.c_str(), Eigen::Vector3d(pose.translation()));
}

double wrapAngle(double angle) {
  // remainder() is exact; it gives [−π, π], and +π is folded onto −π so the seam has
  // one representative.
  double a = std::remainder(angle, 2.0 * M_PI);
  if (a >= M_PI) a -= 2.0 * M_PI;
  if (a < -M_PI) a = -M_PI;
  return a;
}

}  // namespace detail

// ---------------------------------------------------------------- Surface

void Surface::checkParams(double s1, double s2) const {
  const ParamBounds b = paramBounds();
  const auto check = [&](const char* name, double s, double lo, double hi, bool periodic) {
    if (!std::isfinite(s)) {
      throw std::invalid_argument(typeName() + ": " + name + " = " + fmt(s) + ", expected a finite value");
    }
    if (!periodic && !(s >= lo && s <= hi)) {
      throw std::invalid_argument(typeName() + ": " + name + " = " + fmt(s) + ", expected a value in [" +
                                  fmt(lo) + ", " + fmt(hi) + "]");
    }
  };
  check("s1", s1, b.s1_min, b.s1_max, b.s1_periodic);
  check("s2", s2, b.s2_min, b.s2_max, b.s2_periodic);
}

Eigen::Vector3d Surface::point(double s1, double s2) const {
  checkParams(s1, s2);
  return pointAt(s1, s2);
}

SurfaceTangents Surface::tangents(double s1, double s2) const {
  checkParams(s1, s2);
  return tangentsAt(s1, s2);
}

Eigen::Vector3d Surface::normal(double s1, double s2) const {
  checkParams(s1, s2);
  return normalAt(s1, s2);
}

bool Surface::isPole(double s1, double s2) const {
  checkParams(s1, s2);
  return poleAt(s1, s2);
}

bool Surface::poleAt(double, double) const { return false; }

void Surface::checkPoint(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) {
    throw std::invalid_argument(typeName() + ": p = " + fmtVec(p) +
                                ", expected a point with finite coordinates");
  }
}

Projection Surface::project(const Eigen::Vector3d& p) const {
  checkPoint(p);
  return projectPoint(p);
}

SurfaceDistance Surface::distance(const Eigen::Vector3d& p) const {
  checkPoint(p);
  return distanceAt(p);
}

SurfaceDistance Surface::distanceAt(const Eigen::Vector3d& p) const {
  const Projection pr = projectPoint(p);
  return {pr.signed_distance, pr.gradient};
}

BorderInsets Surface::borderInsets(const Eigen::Vector3d& p) const {
  checkPoint(p);
  return borderInsetsAt(p);
}

double Surface::distanceToBorder(const Eigen::Vector3d& p) const {
  checkPoint(p);
  return distanceToBorderAt(p);
}

BorderInsets Surface::borderInsetsAt(const Eigen::Vector3d&) const { return BorderInsets{}; }

double Surface::distanceToBorderAt(const Eigen::Vector3d&) const { return std::numeric_limits<double>::infinity(); }

double Surface::solidHalfThickness() const { return std::numeric_limits<double>::infinity(); }

double BorderInsets::smallest() const {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) m = std::min(m, value[static_cast<std::size_t>(i)]);
  return m;
}

double Surface::signedDistanceLowerBound(const Eigen::Vector3d&) const {
  return -std::numeric_limits<double>::infinity();
}

namespace detail {
ParamBounds longitudeLatitudeBounds() {
  ParamBounds b;
  b.s1_min = -M_PI;
  b.s1_max = M_PI;
  b.s1_periodic = true;
  b.s2_min = -M_PI / 2.0;
  b.s2_max = M_PI / 2.0;
  b.s2_periodic = false;
  return b;
}
}  // namespace detail

}  // namespace surfctl
