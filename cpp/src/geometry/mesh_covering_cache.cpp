// The per-process cache of mesh coverings (mesh_sphere_covering.hpp): a robot's meshes are
// covered once, however many models, scenarios or sweeps of the process use them.
#include "surfctl/geometry/mesh_sphere_covering.hpp"

#include <filesystem>
#include <mutex>
#include <sstream>
#include <unordered_map>

namespace surfctl {

MeshCovering cachedMeshCovering(const std::string& path, const Eigen::Vector3d& scale, double spacing_ratio) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto mtime = fs::last_write_time(path, ec).time_since_epoch().count();
  const auto size = fs::file_size(path, ec);
  std::ostringstream key;
  key.precision(17);
  key << fs::absolute(path, ec).lexically_normal().string() << '|' << mtime << '|' << size << '|' << scale.x()
      << ',' << scale.y() << ',' << scale.z() << '|' << spacing_ratio;
  static std::mutex mutex;
  static std::unordered_map<std::string, MeshCovering> cache;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(key.str()); it != cache.end()) return it->second;
  }
  // Computed outside the lock (a failure is not cached: the file may be fixed meanwhile).
  MeshCovering covering = coverMesh(loadTriangleMesh(path, scale), spacing_ratio);
  const std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key.str(), std::move(covering)).first->second;
}

}  // namespace surfctl
