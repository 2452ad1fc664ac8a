#pragma once
// The control grid of a [surface] type = "bspline": inline (control_points, an array of
// rows of [x, y, z]) or from a file (control_points_file, .npy or .csv). The messages are
// python/surfctl/scenario/read_control_points.py's, so both readers refuse the same files alike.
#include <string>
#include <vector>

#include "toml_fields.hpp"

namespace surfctl::scenario_detail {

using ControlGrid = std::vector<std::vector<Eigen::Vector3d>>;

/// surface.control_points: rows (any number, any lengths: the surface checks the shape).
ControlGrid controlPointsFromToml(const Context& c, const toml::node& node);

/// surface.control_points_file: a little-endian float64 C-order .npy of shape (rows,
/// cols, 3), or a .csv with one grid row per line (x0, y0, z0, x1, y1, z1, ...; blank
/// lines and lines starting with '#' skipped). `shown` is the path as the file gave it.
ControlGrid controlPointsFromFile(const Context& c, const std::string& path, const std::string& shown);

}  // namespace surfctl::scenario_detail
