#pragma once
// pathBorderProblem: the set-up check that a surface path keeps the border margin of a
// bounded surface (BeltZone::borderMargin, docs/geometry.md, "Open surfaces") at every one of `samples`
// evenly spaced path parameters u ∈ [0, 1]. "" when it does; else which u, how far
// inside the border and the margin. The C++ builder and the Python set-up share it.

#include <string>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/reference/surface_path.hpp"

namespace surfctl {

/// Throws std::invalid_argument if samples < 2.
std::string pathBorderProblem(const BeltZone& belt, const SurfacePath& path, int samples = 200);

}  // namespace surfctl
