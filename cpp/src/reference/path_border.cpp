#include "surfctl/reference/path_border.hpp"
#include "surfctl/model/format.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace surfctl {

std::string pathBorderProblem(const BeltZone& belt, const SurfacePath& path, int samples) {
  if (samples < 2) {
    throw std::invalid_argument("pathBorderProblem: samples = " + std::to_string(samples) + ", expected >= 2");
  }
  const Surface& surface = belt.surface();
  double worst = std::numeric_limits<double>::infinity(), worst_u = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double u = static_cast<double>(k) / (samples - 1);
    const Eigen::Vector2d s = path.params(u);
    const double inset = surface.borderInsets(surface.point(s.x(), s.y())).smallest();
    if (inset < worst) {
      worst = inset;
      worst_u = u;
    }
  }
  if (worst >= belt.borderMargin()) return "";
  // To 0.1 mm, as BeltZone::borderProblem.
  return path.describe() + " comes within " + formatNumber(std::round(worst * 1e4) / 1e4) + " m of the " + surface.typeName() +
         "'s border at u = " + formatNumber(worst_u) + " (negative: beyond it); expected at least the border margin "
         "2*delta + eps_d = " + formatNumber(belt.borderMargin()) + " m everywhere (docs/geometry.md, Open surfaces)";
}

}  // namespace surfctl
