#include "surfctl/geometry/mesh_path.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace surfctl {
namespace {

namespace fs = std::filesystem;

bool isDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// The root of package `name` at search entry `entry`, or empty.
fs::path packageRoot(const fs::path& entry, const std::string& name) {
  if (entry.empty()) return {};
  fs::path e = entry.lexically_normal();
  if (!e.has_filename()) e = e.parent_path();  // "dir/" names dir
  if (e.filename() == name && isDirectory(e)) return e;
  if (isDirectory(e / name)) return e / name;
  return {};
}

std::vector<std::string> splitPathList(const char* value) {
  std::vector<std::string> out;
  if (value == nullptr) return out;
  std::string item;
  for (const char* c = value;; ++c) {
    if (*c == ':' || *c == '\0') {
      if (!item.empty()) out.push_back(item);
      item.clear();
      if (*c == '\0') break;
    } else {
      item += *c;
    }
  }
  return out;
}

fs::path findPackage(const std::string& name, const std::string& urdf_path,
                     const std::vector<std::string>& package_paths) {
  for (const std::string& p : package_paths) {
    if (fs::path root = packageRoot(p, name); !root.empty()) return root;
  }
  for (const std::string& p : splitPathList(std::getenv("ROS_PACKAGE_PATH"))) {
    if (fs::path root = packageRoot(p, name); !root.empty()) return root;
  }
  if (!urdf_path.empty()) {
    std::error_code ec;
    fs::path dir = fs::absolute(fs::path(urdf_path), ec).lexically_normal().parent_path();
    for (; !dir.empty(); dir = dir.parent_path()) {
      if (fs::path root = packageRoot(dir, name); !root.empty()) return root;
      if (dir == dir.root_path()) break;
    }
  }
  return {};
}

}  // namespace

std::string resolveMeshPath(const std::string& filename, const std::string& urdf_path,
                            const std::vector<std::string>& package_paths) {
  const std::string package_scheme = "package://";
  const std::string file_scheme = "file://";
  fs::path path;
  if (filename.rfind(package_scheme, 0) == 0) {
    const std::string rest = filename.substr(package_scheme.size());
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty() || slash == std::string::npos) {
      throw std::invalid_argument("'" + filename + "' is not of the form package://NAME/path");
    }
    const fs::path root = findPackage(name, urdf_path, package_paths);
    if (root.empty()) {
      throw std::invalid_argument("unknown package '" + name + "' in '" + filename +
                                  "' (searched robot.package_paths, ROS_PACKAGE_PATH and the folders above the URDF)");
    }
    path = root / rest.substr(slash + 1);
  } else if (filename.rfind(file_scheme, 0) == 0) {
    path = filename.substr(file_scheme.size());
  } else if (fs::path(filename).is_absolute()) {
    path = filename;
  } else {
    if (urdf_path.empty()) {
      throw std::invalid_argument("relative mesh path '" + filename +
                                  "' needs the URDF's folder, and the model was not read from a file");
    }
    path = fs::path(urdf_path).parent_path() / filename;
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument("mesh file '" + path.lexically_normal().string() + "' (from '" + filename +
                                "') does not exist");
  }
  return path.lexically_normal().string();
}

}  // namespace surfctl
