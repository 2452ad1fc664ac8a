#include "surfctl/reference/lead_in_path.hpp"
#include "surfctl/model/format.hpp"

#include <cmath>
#include <stdexcept>

namespace surfctl {

namespace {

/// The merge weight b = σ(u/r) and its derivatives in u.
struct Merge {
  double b, db, ddb;
};

Merge mergeAt(double u, double r) {
  if (u >= r) return {1.0, 0.0, 0.0};
  const double x = u / r;
  return {x * x * x * (10.0 + x * (-15.0 + 6.0 * x)), 30.0 * x * x * (1.0 - x) * (1.0 - x) / r,
          60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (r * r)};
}

}  // namespace

LeadInPath::LeadInPath(std::shared_ptr<const SurfacePath> path, const Eigen::Vector2d& from, double merge_fraction)
    : path_(std::move(path)), from_(from), merge_(merge_fraction) {
  if (!path_) throw std::invalid_argument("LeadInPath: path is null");
  if (!from.allFinite()) {
    throw std::invalid_argument("LeadInPath: from = (" + formatNumber(from.x()) + ", " + formatNumber(from.y()) +
                                "), expected finite (s1, s2)");
  }
  if (!std::isfinite(merge_fraction) || merge_fraction <= 0.0 || merge_fraction > 1.0) {
    throw std::invalid_argument("LeadInPath: merge_fraction = " + formatNumber(merge_fraction) +
                                ", expected a value in (0, 1]");
  }
  offset_ = from_ - path_->params(0.0);
}

double LeadInPath::merged(double u) const {
  params(u);  // checks u
  return mergeAt(u, merge_).b;
}

Eigen::Vector2d LeadInPath::paramsAt(double u) const {
  return path_->params(u) + (1.0 - mergeAt(u, merge_).b) * offset_;
}

Eigen::Vector2d LeadInPath::derivativeAt(double u) const {
  return path_->derivative(u) - mergeAt(u, merge_).db * offset_;
}

Eigen::Vector2d LeadInPath::secondDerivativeAt(double u) const {
  return path_->secondDerivative(u) - mergeAt(u, merge_).ddb * offset_;
}

std::string LeadInPath::describe() const {
  return "LeadInPath(from (" + formatNumber(from_.x()) + ", " + formatNumber(from_.y()) + ") onto " +
         path_->describe() + " by u = " + formatNumber(merge_) + ")";
}

std::shared_ptr<const SurfacePath> destinationPath(std::shared_ptr<const SurfacePath> path, const Eigen::Vector2d& from,
                                                   double merge_fraction) {
  if (!path) throw std::invalid_argument("destinationPath: path is null");
  if ((path->params(0.0) - from).norm() <= 1e-12) return path;
  return std::make_shared<LeadInPath>(std::move(path), from, merge_fraction);
}

}  // namespace surfctl
