#include "surfctl/reference/path_border.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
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
    // A path off the parameter box has left the surface: say so, not "s1 out of range".
    const ParamBounds b = surface.paramBounds();
    const bool off1 = !b.s1_periodic && (s.x() < b.s1_min || s.x() > b.s1_max);
    const bool off2 = !b.s2_periodic && (s.y() < b.s2_min || s.y() > b.s2_max);
    if (off1 || off2) {
      const std::string at = formatNumber(std::round(u * 1e4) / 1e4);
      const char* which = off1 ? "s1" : "s2";
      const double value = off1 ? s.x() : s.y(), lo = off1 ? b.s1_min : b.s2_min, hi = off1 ? b.s1_max : b.s2_max;
      auto r4 = [](double v) { return formatNumber(std::round(v * 1e4) / 1e4); };
      const std::string range = std::string(which) + " = " + r4(value) + " outside [" + r4(lo) + ", " + r4(hi) + "]";
      if (surface.borderInsets(surface.point(std::min(std::max(s.x(), b.s1_min), b.s1_max),
                                             std::min(std::max(s.y(), b.s2_min), b.s2_max))).count == 0) {
        // A closed surface has no border: its parameters end where the parametrization does (a pole).
        return path.describe() + " leaves the " + surface.typeName() + "'s parameter range at u = " + at + " (" + range +
               ", where the parametrization ends at a pole); expected a path inside it";
      }
      return path.describe() + " leaves the " + surface.typeName() + " at u = " + at + " (" + range +
             "); expected at least the border margin 2*delta + eps_d = " + formatNumber(belt.borderMargin()) +
             " m inside the border everywhere (docs/geometry.md, Open surfaces)";
    }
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
