#pragma once
// Where a URDF <mesh filename> lives on disk (docs/body-model.md, "Mesh files").
//
//   package://NAME/rest  → ROOT/rest, ROOT the first of: each entry P of `package_paths`
//                          (the scenario's robot.package_paths), then each entry of the
//                          ROS_PACKAGE_PATH environment variable, then each folder above the
//                          URDF file; a folder P gives ROOT = P when P is itself named NAME,
//                          else P/NAME when that is a folder;
//   file:///abs/path     → /abs/path;
//   an absolute path     → itself;
//   a relative path      → relative to the URDF file's folder.
#include <string>
#include <vector>

namespace surfctl {

/// The file a mesh filename names. Throws std::invalid_argument with the reason (an unknown
/// package, with the places searched; a relative path with no URDF file to resolve it
/// against; a missing file) — the caller adds the link and the URDF.
std::string resolveMeshPath(const std::string& filename, const std::string& urdf_path,
                            const std::vector<std::string>& package_paths = {});

}  // namespace surfctl
