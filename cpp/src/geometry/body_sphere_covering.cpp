#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/mesh_path.hpp"
#include "surfctl/geometry/mesh_sphere_covering.hpp"
#include "surfctl/geometry/triangle_mesh.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace surfctl {
namespace {

// Spheres of radius R = sqrt(r² + (s/2)²) at spacing s along a segment of length L cover the
// solid of revolution of radius r around it (and so any section inscribed in radius r).
// Returns R.
double coverSegment(int link, const std::string& name, const Eigen::Isometry3d& link_T_shape,
                    const Eigen::Vector3d& axis_shape, double length, double section_radius, double ratio,
                    std::vector<BodySphere>& out, double& spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil(length / (ratio * section_radius) - 1e-12)));
  const double s = length / n;
  const double radius = std::sqrt(section_radius * section_radius + 0.25 * s * s);
  for (int i = 0; i < n; ++i) {
    const double along = -0.5 * length + s * (i + 0.5);
    BodySphere sphere;
    sphere.link = link;
    sphere.center = link_T_shape * (axis_shape * along);
    sphere.radius = radius;
    sphere.name = name + "/" + std::to_string(i);
    out.push_back(sphere);
  }
  spacing = s;
  return radius;
}

// The cached covering of a mesh shape (mesh_sphere_covering.hpp), placed in the link frame.
bool coverMeshShape(int link, const std::string& name, const CollisionShape& shape, double ratio,
                    const MeshSearch& search, std::vector<BodySphere>& out, double& overshoot, std::string& why) {
  try {
    const std::string path = resolveMeshPath(shape.mesh_filename, search.urdf_path, search.package_paths);
    const MeshCovering m = cachedMeshCovering(path, shape.size, ratio);
    for (std::size_t i = 0; i < m.centers.size(); ++i) {
      out.push_back(BodySphere{link, shape.link_T_shape * m.centers[i], m.radii[i], name + "/" + std::to_string(i)});
    }
    overshoot = m.overshoot;
    return true;
  } catch (const std::invalid_argument& e) {
    why = "mesh '" + shape.mesh_filename + "': " + e.what();
    return false;
  }
}

// Covers one collision shape into `out` and sets its overshoot (m); false, with `why`, when
// the shape cannot be covered.
bool coverShape(int link, const std::string& name, const CollisionShape& shape, double ratio,
                const MeshSearch& search, std::vector<BodySphere>& out, double& overshoot, std::string& why) {
  double s = 0.0;
  switch (shape.type) {
    case CollisionShape::Type::Sphere: {
      if (!(shape.size.x() > 0.0)) break;
      BodySphere b;
      b.link = link;
      b.center = shape.link_T_shape.translation();
      b.radius = shape.size.x();
      b.name = name + "/0";
      out.push_back(b);
      overshoot = 0.0;
      return true;
    }
    case CollisionShape::Type::Cylinder: {
      const double r = shape.size.x();
      if (!(r > 0.0 && shape.size.y() > 0.0)) break;
      const double R = coverSegment(link, name, shape.link_T_shape, Eigen::Vector3d::UnitZ(), shape.size.y(), r,
                                    ratio, out, s);
      // The end spheres reach R − s/2 past the caps and every sphere R − r past the mantle.
      overshoot = R - std::min(r, 0.5 * s);
      return true;
    }
    case CollisionShape::Type::Box: {
      Eigen::Index longest = 0;
      shape.size.maxCoeff(&longest);
      const double length = shape.size[longest];
      double sq = 0.0;
      double thinnest = std::numeric_limits<double>::infinity();
      for (Eigen::Index a = 0; a < 3; ++a) {
        if (a == longest) continue;
        sq += 0.25 * shape.size[a] * shape.size[a];
        thinnest = std::min(thinnest, 0.5 * shape.size[a]);
      }
      if (!(length > 0.0 && thinnest > 0.0)) break;
      const double R = coverSegment(link, name, shape.link_T_shape, Eigen::Vector3d::Unit(longest), length,
                                    std::sqrt(sq), ratio, out, s);
      // Each sphere's farthest point from the box lies along the box's thinnest half-size
      // (or past the end faces for the end spheres): a ball of that radius is inscribed.
      overshoot = R - std::min(thinnest, 0.5 * s);
      return true;
    }
    case CollisionShape::Type::Mesh:
      return coverMeshShape(link, name, shape, ratio, search, out, overshoot, why);
  }
  why = "primitive of zero size";
  return false;
}

// Points of a shape in its own frame for the explicit-sphere check: a mesh's vertices, edge
// midpoints and triangle centroids; a primitive's surface on a grid of at most kSample spacing.
// Throws std::invalid_argument when a mesh cannot be read.
constexpr double kSample = 0.005;

int samplesAlong(double length) { return std::clamp(static_cast<int>(std::ceil(length / kSample)) + 1, 2, 64); }

std::vector<Eigen::Vector3d> shapePoints(const CollisionShape& shape, const MeshSearch& search) {
  std::vector<Eigen::Vector3d> p;
  switch (shape.type) {
    case CollisionShape::Type::Mesh: {
      const TriangleMesh m =
          loadTriangleMesh(resolveMeshPath(shape.mesh_filename, search.urdf_path, search.package_paths), shape.size);
      p = m.vertices;
      for (const Eigen::Vector3i& t : m.triangles) {
        const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        p.push_back((a + b + c) / 3.0);
        p.push_back(0.5 * (a + b));
        p.push_back(0.5 * (b + c));
        p.push_back(0.5 * (c + a));
      }
      break;
    }
    case CollisionShape::Type::Sphere: {
      // A Fibonacci lattice: near-uniform points at about kSample spacing.
      const double r = shape.size.x();
      const int n = std::clamp(static_cast<int>(4.0 * M_PI * r * r / (kSample * kSample)), 12, 4000);
      for (int i = 0; i < n; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / n, rho = std::sqrt(1.0 - z * z), a = i * M_PI * (3.0 - std::sqrt(5.0));
        p.emplace_back(r * rho * std::cos(a), r * rho * std::sin(a), r * z);
      }
      break;
    }
    case CollisionShape::Type::Box: {
      const Eigen::Vector3d h = 0.5 * shape.size;
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3, nu = samplesAlong(shape.size[u]), nv = samplesAlong(shape.size[v]);
        for (int side = -1; side <= 1; side += 2) {
          for (int i = 0; i < nu; ++i) {
            for (int j = 0; j < nv; ++j) {
              Eigen::Vector3d q;
              q[axis] = side * h[axis];
              q[u] = -h[u] + shape.size[u] * i / (nu - 1);
              q[v] = -h[v] + shape.size[v] * j / (nv - 1);
              p.push_back(q);
            }
          }
        }
      }
      break;
    }
    case CollisionShape::Type::Cylinder: {
      const double r = shape.size.x(), length = shape.size.y();
      const int around = std::clamp(static_cast<int>(std::ceil(2.0 * M_PI * r / kSample)), 8, 256);
      const int along = samplesAlong(length), radial = samplesAlong(r);
      for (int k = 0; k < around; ++k) {
        const double a = 2.0 * M_PI * k / around;
        for (int i = 0; i < along; ++i) p.emplace_back(r * std::cos(a), r * std::sin(a), -0.5 * length + length * i / (along - 1));
        for (int i = 0; i < radial; ++i) {
          const double rho = r * i / (radial - 1);
          p.emplace_back(rho * std::cos(a), rho * std::sin(a), 0.5 * length);
          p.emplace_back(rho * std::cos(a), rho * std::sin(a), -0.5 * length);
        }
      }
      break;
    }
  }
  return p;
}

// The largest distance outside the spheres of `link` of the shapes in its frame; NaN when a
// shape cannot be read (then nothing can be said).
double uncoveredDistance(int link, const std::vector<std::pair<const CollisionShape*, Eigen::Isometry3d>>& shapes,
                         const std::vector<BodySphere>& spheres, const MeshSearch& search) {
  double worst = 0.0;
  for (const auto& [shape, link_T_owner] : shapes) {
    std::vector<Eigen::Vector3d> points;
    try {
      points = shapePoints(*shape, search);
    } catch (const std::invalid_argument&) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    const Eigen::Isometry3d T = link_T_owner * shape->link_T_shape;
    for (const Eigen::Vector3d& q : points) {
      const Eigen::Vector3d x = T * q;
      double outside = std::numeric_limits<double>::infinity();
      for (const BodySphere& b : spheres) {
        if (b.link == link) outside = std::min(outside, std::max(0.0, (x - b.center).norm() - b.radius));
      }
      worst = std::max(worst, outside);
    }
  }
  return worst;
}

LinkBodyModel describeAttached(const RobotModel& model, const AttachedLink& a, const LinkBodyModel& carrier) {
  LinkBodyModel e;
  e.link = a.name;
  e.link_index = a.chain_link;
  e.attached_to = carrier.link;
  e.moving = carrier.moving;
  e.has_mass = a.has_mass;
  for (int j : a.passive_joints) {
    const PassiveJoint& p = model.passiveJoints()[static_cast<std::size_t>(j)];
    e.passive_joints.emplace_back(p.name, p.position);
  }
  return e;
}

// Covers `shapes` (each placed in the link frame by its isometry) into body.spheres for `l`.
void coverLinkShapes(const std::vector<CollisionShape>& shapes, const Eigen::Isometry3d& link_T_owner,
                     double ratio, const MeshSearch& search, BodyModel& body, LinkBodyModel& l) {
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    CollisionShape placed = shapes[k];
    placed.link_T_shape = link_T_owner * placed.link_T_shape;
    const std::size_t before = body.spheres.size();
    double overshoot = 0.0;
    std::string why;
    if (coverShape(l.link_index, l.link + "/" + std::to_string(k), placed, ratio, search, body.spheres, overshoot,
                   why)) {
      l.spheres += static_cast<int>(body.spheres.size() - before);
      l.overshoot = std::max(l.overshoot, overshoot);
    } else {
      l.unusable.push_back(why);
    }
  }
  if (l.spheres > 0) {
    l.source = "collision";
  } else {
    l.overshoot = std::numeric_limits<double>::quiet_NaN();
  }
  l.missing = !l.unusable.empty() || (l.spheres == 0 && l.has_mass);
}

}  // namespace

BodySphereSet bodySpheresFromCollisionGeometry(const RobotModel& model, double spacing_ratio,
                                               const MeshSearch& search) {
  if (!std::isfinite(spacing_ratio) || spacing_ratio <= 0.0) {
    throw std::invalid_argument("bodySpheresFromCollisionGeometry: spacing_ratio = " + formatNumber(spacing_ratio) +
                                ", expected a finite value > 0");
  }
  BodySphereSet set;
  const auto& links = model.links();
  for (std::size_t li = 0; li < links.size(); ++li) {
    for (std::size_t k = 0; k < links[li].collisions.size(); ++k) {
      const std::string name = links[li].name + "/" + std::to_string(k);
      double overshoot = 0.0;
      std::string why;
      if (!coverShape(static_cast<int>(li), name, links[li].collisions[k], spacing_ratio, search, set.spheres,
                      overshoot, why)) {
        set.skipped.push_back(name + ": " + why);
      }
    }
  }
  for (const AttachedLink& a : model.attachedLinks()) {
    for (std::size_t k = 0; k < a.collisions.size(); ++k) {
      const std::string name = a.name + "/" + std::to_string(k);
      CollisionShape placed = a.collisions[k];
      placed.link_T_shape = a.chain_T_link * placed.link_T_shape;
      double overshoot = 0.0;
      std::string why = a.unplaceable;
      if (!why.empty() ||
          !coverShape(a.chain_link, name, placed, spacing_ratio, search, set.spheres, overshoot, why)) {
        set.skipped.push_back(name + ": " + why);
      }
    }
  }
  return set;
}

bool BodyModel::complete() const {
  return std::none_of(links.begin(), links.end(), [](const LinkBodyModel& l) { return l.missing; });
}

std::string BodyModel::missingDescription(const std::string& urdf) const {
  // One entry per link; repeated shapes (a link of seven meshes of one file) counted, not
  // repeated, so the message stays readable for a whole mesh robot.
  std::string out;
  for (const LinkBodyModel& l : links) {
    if (!l.missing) continue;
    if (!out.empty()) out += "; ";
    out += "link '" + l.link + "' (" + urdf + (l.attached_to.empty() ? "" : ", carried by '" + l.attached_to + "'") +
           "): ";
    if (l.source == "explicit") {
      char mm[32];
      std::snprintf(mm, sizeof mm, "%.1f", 1000.0 * l.uncovered);
      out += std::string("its robot.body_spheres leave its collision geometry up to ") + mm + " mm outside them";
      continue;
    }
    if (l.unusable.empty()) {
      out += "has mass but no collision geometry";
      continue;
    }
    out += l.spheres > 0 ? "only part of its collision geometry can be used; cannot use " : "cannot use ";
    std::vector<std::string> seen;
    for (const std::string& u : l.unusable) {
      if (std::find(seen.begin(), seen.end(), u) != seen.end()) continue;
      const auto n = std::count(l.unusable.begin(), l.unusable.end(), u);
      out += (seen.empty() ? "" : ", ") + (n > 1 ? std::to_string(n) + " x " : std::string()) + u;
      seen.push_back(u);
    }
  }
  return out;
}

BodyModel bodyModel(const RobotModel& model, double spacing_ratio, const std::vector<BodySphere>& explicit_spheres,
                    const MeshSearch& search) {
  if (!std::isfinite(spacing_ratio) || spacing_ratio <= 0.0) {
    throw std::invalid_argument("bodyModel: spacing_ratio = " + formatNumber(spacing_ratio) +
                                ", expected a finite value > 0");
  }
  validateBodySpheres(model, explicit_spheres);
  BodyModel body;
  const auto& links = model.links();
  for (std::size_t li = 0; li < links.size(); ++li) {
    const LinkInfo& info = links[li];
    const int link = static_cast<int>(li);
    LinkBodyModel l;
    l.link = info.name;
    l.link_index = link;
    l.moving = info.joints_before > 0;
    l.has_mass = info.has_inertial && info.inertial.mass > 0.0;
    // Everything that moves with this link's frame: its own shapes, then its attached links'.
    std::vector<LinkBodyModel> carried;
    std::vector<std::pair<const CollisionShape*, Eigen::Isometry3d>> in_frame;
    for (const CollisionShape& c : info.collisions) in_frame.emplace_back(&c, Eigen::Isometry3d::Identity());
    for (const AttachedLink& a : model.attachedLinks()) {
      if (a.chain_link != link) continue;
      carried.push_back(describeAttached(model, a, l));
      for (const CollisionShape& c : a.collisions) in_frame.emplace_back(&c, a.chain_T_link);
    }
    for (const BodySphere& b : explicit_spheres) {
      if (b.link == link) {
        body.spheres.push_back(b);
        ++l.spheres;
      }
    }
    if (l.spheres > 0) {
      // Explicit spheres replace the covering of this link and of the links it carries, usable
      // or not; geometry they leave outside is a hole.
      l.source = "explicit";
      l.overshoot = std::numeric_limits<double>::quiet_NaN();
      l.uncovered = uncoveredDistance(link, in_frame, body.spheres, search);
      l.missing = l.uncovered > kUncoveredTolerance;
      body.links.push_back(l);
      for (LinkBodyModel& e : carried) {
        e.source = "explicit";
        e.overshoot = std::numeric_limits<double>::quiet_NaN();
        body.links.push_back(e);
      }
      continue;
    }
    coverLinkShapes(info.collisions, Eigen::Isometry3d::Identity(), spacing_ratio, search, body, l);
    body.links.push_back(l);
    std::size_t k = 0;
    for (const AttachedLink& a : model.attachedLinks()) {
      if (a.chain_link != link) continue;
      LinkBodyModel& e = carried[k++];
      if (!a.unplaceable.empty() && (!a.collisions.empty() || a.has_mass)) {
        e.unusable.push_back(a.unplaceable);
        e.overshoot = std::numeric_limits<double>::quiet_NaN();
        e.missing = true;
      } else {
        coverLinkShapes(a.collisions, a.chain_T_link, spacing_ratio, search, body, e);
      }
      body.links.push_back(e);
    }
  }
  return body;
}

void validateBodySpheres(const RobotModel& model, const std::vector<BodySphere>& spheres) {
  const int links = static_cast<int>(model.links().size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const BodySphere& s = spheres[i];
    const std::string who = "body sphere " + std::to_string(i) + (s.name.empty() ? "" : " ('" + s.name + "')");
    if (s.link < 0 || s.link >= links) {
      throw std::invalid_argument(who + ": link = " + std::to_string(s.link) + ", expected an index in [0, " +
                                  std::to_string(links - 1) + "]");
    }
    if (!s.center.allFinite()) throw std::invalid_argument(who + ": center must be finite");
    if (!std::isfinite(s.radius) || s.radius <= 0.0) {
      throw std::invalid_argument(who + ": radius = " + formatNumber(s.radius) + ", expected a finite value > 0");
    }
  }
}

}  // namespace surfctl
