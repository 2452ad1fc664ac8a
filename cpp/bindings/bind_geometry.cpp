// Geometry: surfaces (closest point, frames), belt zones, obstacle clearances.
// Points and vectors cross as numpy arrays; wrong lengths are ValueErrors naming the
// argument (array_checks.hpp); std::invalid_argument from the library is a ValueError.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <sstream>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "struct_helpers.hpp"
#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/clearance_value.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/ellipsoid_obstacle.hpp"
#include "surfctl/geometry/mesh_path.hpp"
#include "surfctl/geometry/mesh_sphere_covering.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/geometry/translated_surface.hpp"
#include "surfctl/geometry/triangle_mesh.hpp"
#include "surfctl/geometry/surface.hpp"
#include "surfctl/geometry/surface_region.hpp"

namespace surfctl::python {

namespace {

Eigen::Matrix3d rotationArg(const py::object& obj, const char* name) {
  if (obj.is_none()) return Eigen::Matrix3d::Identity();
  return matrixArg(obj, 3, 3, name);
}

// The library validates the transform itself (orthonormal, last row 0 0 0 1).
Eigen::Isometry3d poseArg(const py::handle& obj, const char* name) {
  Eigen::Isometry3d T;
  T.matrix() = matrixArg(obj, 4, 4, name);
  return T;
}

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// (values (count,), gradients (count, 3)) of a BorderInsets.
py::tuple insetsTuple(const BorderInsets& e) {
  Eigen::VectorXd values(e.count);
  Eigen::MatrixXd gradients(e.count, 3);
  for (int i = 0; i < e.count; ++i) {
    values[i] = e.value[static_cast<std::size_t>(i)];
    gradients.row(i) = e.gradient[static_cast<std::size_t>(i)].transpose();
  }
  return py::make_tuple(values, gradients);
}

const char* regionName(BeltRegion r) {
  switch (r) {
    case BeltRegion::Outside: return "OUTSIDE";
    case BeltRegion::ExternalBelt: return "EXTERNAL_BELT";
    case BeltRegion::InternalBelt: return "INTERNAL_BELT";
    case BeltRegion::Inside: return "INSIDE";
  }
  return "?";
}

}  // namespace

namespace {

void bindSceneAndClearances(py::module_& m) {
  {  // BodySphere
    py::class_<BodySphere>(m, "BodySphere", "A sphere fixed in a link frame (centre in the link frame, metres).")
        .def(py::init([](int link, const py::object& center, double radius, const std::string& name) {
               BodySphere s;
               s.link = link;
               s.center = vector3Arg(center, "center");
               s.radius = radius;
               s.name = name;
               return s;
             }),
             py::arg("link") = 0, py::arg("center") = py::make_tuple(0.0, 0.0, 0.0), py::arg("radius") = 0.0,
             py::arg("name") = std::string())
        .def_readwrite("link", &BodySphere::link, "index in RobotModel.link_names")
        .def_property(
            "center", [](const BodySphere& s) { return Eigen::Vector3d(s.center); },
            [](BodySphere& s, const py::object& c) { s.center = vector3Arg(c, "center"); })
        .def_readwrite("radius", &BodySphere::radius)
        .def_readwrite("name", &BodySphere::name)
        .def("__repr__", [](const BodySphere& s) {
          std::ostringstream o;
          o << "<BodySphere '" << s.name << "' link=" << s.link << " radius=" << s.radius << ">";
          return o.str();
        });
  }

  {  // BodySphereSet
    py::class_<BodySphereSet>(m, "BodySphereSet", "Covering spheres and the primitives that were not covered.")
        .def_readonly("spheres", &BodySphereSet::spheres)
        .def_readonly("skipped", &BodySphereSet::skipped);
  }
  if (!py::hasattr(m, "body_spheres_from_collision_geometry")) {
    m.def(
        "body_spheres_from_collision_geometry",
        [](const RobotModel& model, double spacing_ratio, const std::string& urdf_path,
           const std::vector<std::string>& package_paths) {
          return bodySpheresFromCollisionGeometry(model, spacing_ratio, MeshSearch{urdf_path, package_paths});
        },
        py::arg("model"), py::arg("spacing_ratio") = 1.0, py::arg("urdf_path") = std::string(),
        py::arg("package_paths") = std::vector<std::string>(),
        "Spheres covering every URDF collision shape of the chain (shapes that cannot be used are in .skipped); "
        "meshes resolve against urdf_path and package_paths (docs/body-model.md).");
  }
  {  // LinkBodyModel, BodyModel
    py::class_<LinkBodyModel>(m, "LinkBodyModel", "Where one link's body spheres come from (docs/geometry.md).")
        .def_readonly("link", &LinkBodyModel::link)
        .def_readonly("link_index", &LinkBodyModel::link_index)
        .def_readonly("moving", &LinkBodyModel::moving)
        .def_readonly("has_mass", &LinkBodyModel::has_mass)
        .def_readonly("source", &LinkBodyModel::source, "'collision', 'explicit' or 'none'")
        .def_readonly("spheres", &LinkBodyModel::spheres)
        .def_readonly("overshoot", &LinkBodyModel::overshoot, "m; nan for explicit spheres and none")
        .def_readonly("unusable", &LinkBodyModel::unusable)
        .def_readonly("missing", &LinkBodyModel::missing)
        .def_readonly("attached_to", &LinkBodyModel::attached_to,
                      "the chain link that carries a link off the chain; '' for a chain link")
        .def_readonly("passive_joints", &LinkBodyModel::passive_joints,
                      "(joint, position) of the passive joints on the way to a link off the chain")
        .def_readonly("uncovered", &LinkBodyModel::uncovered,
                      "m: how far the collision geometry reaches outside explicit spheres; nan when not checked");
    py::class_<BodyModel>(m, "BodyModel", "The robot's body spheres and, link by link, where they come from.")
        .def_readonly("spheres", &BodyModel::spheres)
        .def_readonly("links", &BodyModel::links)
        .def_property_readonly("complete", &BodyModel::complete)
        .def("missing_description", &BodyModel::missingDescription, py::arg("urdf"));
  }
  if (!py::hasattr(m, "body_model")) {
    m.def(
        "body_model",
        [](const RobotModel& model, double spacing_ratio, const std::vector<BodySphere>& explicit_spheres,
           const std::string& urdf_path, const std::vector<std::string>& package_paths) {
          return bodyModel(model, spacing_ratio, explicit_spheres, MeshSearch{urdf_path, package_paths});
        },
        py::arg("model"), py::arg("spacing_ratio") = 1.0, py::arg("explicit_spheres") = std::vector<BodySphere>(),
        py::arg("urdf_path") = std::string(), py::arg("package_paths") = std::vector<std::string>(),
        "The covering of every link, explicit spheres replacing the links they name; holes reported per link; "
        "meshes resolve against urdf_path and package_paths (docs/body-model.md).");
  }
  {  // Meshes (docs/body-model.md)
    py::class_<MeshCovering>(m, "MeshCovering", "Spheres covering a mesh, in the mesh's frame (scale applied).")
        .def_property_readonly("centers",
                               [](const MeshCovering& c) {
                                 Eigen::MatrixX3d out(static_cast<Eigen::Index>(c.centers.size()), 3);
                                 for (std::size_t i = 0; i < c.centers.size(); ++i) {
                                   out.row(static_cast<Eigen::Index>(i)) = c.centers[i].transpose();
                                 }
                                 return out;
                               })
        .def_readonly("radii", &MeshCovering::radii)
        .def_readonly("overshoot", &MeshCovering::overshoot, "m: bound on the union's reach beyond the mesh")
        .def_readonly("closed", &MeshCovering::closed)
        .def_readonly("triangles", &MeshCovering::triangles)
        .def_readonly("vertices", &MeshCovering::vertices);
  }
  if (!py::hasattr(m, "resolve_mesh_path")) {
    m.def("resolve_mesh_path", &resolveMeshPath, py::arg("filename"), py::arg("urdf_path"),
          py::arg("package_paths") = std::vector<std::string>(), "The file a URDF <mesh filename> names.");
    m.def(
        "mesh_covering",
        [](const std::string& path, const Eigen::Vector3d& scale, double spacing_ratio) {
          return cachedMeshCovering(path, scale, spacing_ratio);
        },
        py::arg("path"), py::arg("scale") = Eigen::Vector3d::Ones().eval(), py::arg("spacing_ratio") = 1.0,
        "The (cached) sphere covering of a mesh file.");
    m.def(
        "read_triangle_mesh",
        [](const std::string& path, const Eigen::Vector3d& scale) {
          const TriangleMesh mesh = loadTriangleMesh(path, scale);
          Eigen::MatrixX3d vertices(static_cast<Eigen::Index>(mesh.vertices.size()), 3);
          for (std::size_t i = 0; i < mesh.vertices.size(); ++i) vertices.row(static_cast<Eigen::Index>(i)) = mesh.vertices[i];
          Eigen::MatrixX3i triangles(static_cast<Eigen::Index>(mesh.triangles.size()), 3);
          for (std::size_t i = 0; i < mesh.triangles.size(); ++i) triangles.row(static_cast<Eigen::Index>(i)) = mesh.triangles[i];
          return py::make_tuple(vertices, triangles);
        },
        py::arg("path"), py::arg("scale") = Eigen::Vector3d::Ones().eval(),
        "(vertices (n x 3, m, scale applied), triangles (k x 3)) of a mesh file, read by assimp as the covering "
        "reads it; ValueError with the reason otherwise.");
  }
  if (!py::hasattr(m, "validate_body_spheres")) {
    m.def("validate_body_spheres", &validateBodySpheres, py::arg("model"), py::arg("spheres"));
  }

  {  // Scene
    py::class_<Scene>(m, "Scene",
                      "The world of a task: surface (may be None), obstacles, surface regions, the robot's body "
                      "spheres and the tip radius. A plain value; the surface is stored as a copy.")
        .def(py::init([](const py::object& surface, std::vector<EllipsoidObstacle> obstacles,
                         std::vector<SurfaceRegion> regions, std::vector<BodySphere> body_spheres, double tip_radius) {
               Scene s;
               if (!surface.is_none()) s.surface = std::shared_ptr<const Surface>(surface.cast<const Surface&>().clone());
               s.obstacles = std::move(obstacles);
               s.regions = std::move(regions);
               s.body_spheres = std::move(body_spheres);
               s.tip_radius = tip_radius;
               return s;
             }),
             py::arg("surface") = py::none(), py::arg("obstacles") = std::vector<EllipsoidObstacle>(),
             py::arg("regions") = std::vector<SurfaceRegion>(), py::arg("body_spheres") = std::vector<BodySphere>(),
             py::arg("tip_radius") = 0.005)
        .def_property(
            "surface",
            [](const Scene& s) -> py::object {
              if (!s.surface) return py::none();
              // A copy: the scene's surface is immutable and shared; Python gets its own.
              return py::cast(s.surface->clone());
            },
            [](Scene& s, const py::object& surface) {
              if (surface.is_none()) {
                s.surface.reset();
              } else {
                s.surface = std::shared_ptr<const Surface>(surface.cast<const Surface&>().clone());
              }
            },
            "the task surface (a copy is stored and returned), or None")
        .def_readwrite("obstacles", &Scene::obstacles, "list of EllipsoidObstacle (assign a whole list)")
        .def_readwrite("regions", &Scene::regions, "list of SurfaceRegion (assign a whole list)")
        .def_readwrite("body_spheres", &Scene::body_spheres, "list of BodySphere (assign a whole list)")
        .def_readwrite("tip_radius", &Scene::tip_radius, "m")
        .def("validate", &Scene::validate, py::arg("model"))
        .def("copy", [](const Scene& s) { return Scene(s); })
        .def("__repr__", [](const Scene& s) {
          std::ostringstream o;
          o << "<Scene surface=" << (s.surface ? s.surface->typeName() : std::string("None"))
            << " obstacles=" << s.obstacles.size() << " regions=" << s.regions.size()
            << " body_spheres=" << s.body_spheres.size() << " tip_radius=" << s.tip_radius << ">";
          return o.str();
        });
  }

  {  // ClearanceKind
    py::enum_<ClearanceKind>(m, "ClearanceKind")
        .value("BODY_OBSTACLE", ClearanceKind::BodyObstacle)
        .value("BODY_SURFACE", ClearanceKind::BodySurface)
        .value("TIP_REGION", ClearanceKind::TipRegion)
        .value("TIP_OBSTACLE", ClearanceKind::TipObstacle);
  }
  {  // ClearanceQuery
    py::class_<ClearanceQuery>(m, "ClearanceQuery",
                               "Every clearance of a scene (body sphere x obstacle / surface, tip x region / "
                               "obstacle), metres, with gradients w.r.t. q.")
        .def(py::init<const RobotModel&, const Scene&>(), py::arg("model"), py::arg("scene"))
        .def(
            "evaluate",
            [](ClearanceQuery& self, const RobotModel& model, const py::object& q, double cutoff) {
              const Eigen::VectorXd qv = configurationArg(model, q, "q");
              RobotData& data = scratchData(model);
              model.forwardKinematics(data, qv);
              self.evaluate(model, data, cutoff);
            },
            py::arg("model"), py::arg("q"), py::arg("cutoff") = std::numeric_limits<double>::infinity(),
            "evaluate every pair at q")
        .def_property_readonly("size", &ClearanceQuery::size)
        .def("__len__", &ClearanceQuery::size)
        .def_property_readonly("values",
                               [](const ClearanceQuery& self) {
                                 Eigen::VectorXd v(self.size());
                                 for (int i = 0; i < self.size(); ++i) v[i] = self.value(i);
                                 return v;
                               })
        .def("value",
             [](const ClearanceQuery& self, int i) {
               if (i < 0 || i >= self.size()) throw py::index_error("clearance pair index out of range");
               return self.value(i);
             })
        .def("exact", [](const ClearanceQuery& self, int i) {
               if (i < 0 || i >= self.size()) throw py::index_error("clearance pair index out of range");
               return self.exact(i);
             })
        .def("gradient",
             [](const ClearanceQuery& self, int i) {
               if (i < 0 || i >= self.size()) throw py::index_error("clearance pair index out of range");
               return Eigen::VectorXd(self.gradient(i));
             })
        .def("kind",
             [](const ClearanceQuery& self, int i) {
               if (i < 0 || i >= self.size()) throw py::index_error("clearance pair index out of range");
               return self.pair(i).kind;
             })
        .def("describe",
             [](const ClearanceQuery& self, int i) {
               if (i < 0 || i >= self.size()) throw py::index_error("clearance pair index out of range");
               return self.describe(i);
             })
        .def_property_readonly("argmin", &ClearanceQuery::argmin)
        .def("min_value", [](const ClearanceQuery& self) { return self.minValue(); })
        .def(
            "min_value_of", [](const ClearanceQuery& self, ClearanceKind kind) { return self.minValue(kind); },
            py::arg("kind"));
  }
}

}  // namespace

void bind_geometry(py::module_& m) {
  py::class_<Projection>(m, "Projection", "Closest point of a point on a surface (Surface.project).")
      .def_property_readonly("params", [](const Projection& p) { return Eigen::Vector2d(p.params); },
                             "(s1, s2) of the closest point")
      .def_property_readonly("point", [](const Projection& p) { return Eigen::Vector3d(p.point); })
      .def_property_readonly("normal", [](const Projection& p) { return Eigen::Vector3d(p.normal); },
                             "unit outward normal at the closest point")
      .def_property_readonly("signed_distance", [](const Projection& p) { return p.signed_distance; },
                             "sigma(p): > 0 outside, < 0 inside")
      .def_property_readonly("gradient", [](const Projection& p) { return Eigen::Vector3d(p.gradient); },
                             "grad sigma(p); equals normal unless the closest point is on a patch border")
      .def("__repr__", [](const Projection& p) {
        std::ostringstream s;
        s << "<Projection params=(" << p.params[0] << ", " << p.params[1] << ") point=" << vec(p.point)
          << " signed_distance=" << p.signed_distance << ">";
        return s.str();
      });

  py::class_<ParamBounds>(m, "ParamBounds", "Parameter domain; periodic parameters accept any finite value.")
      .def_readonly("s1_min", &ParamBounds::s1_min)
      .def_readonly("s1_max", &ParamBounds::s1_max)
      .def_readonly("s2_min", &ParamBounds::s2_min)
      .def_readonly("s2_max", &ParamBounds::s2_max)
      .def_readonly("s1_periodic", &ParamBounds::s1_periodic)
      .def_readonly("s2_periodic", &ParamBounds::s2_periodic);

  py::class_<Surface>(m, "Surface", "A C2 parametric surface g(s1, s2) with its closest-point query (abstract).")
      .def("point", &Surface::point, py::arg("s1"), py::arg("s2"), "g(s1, s2)")
      .def(
          "tangents",
          [](const Surface& s, double s1, double s2) {
            const SurfaceTangents t = s.tangents(s1, s2);
            return py::make_tuple(Eigen::Vector3d(t.d_s1), Eigen::Vector3d(t.d_s2));
          },
          py::arg("s1"), py::arg("s2"), "(dg/ds1, dg/ds2); dg/ds1 vanishes at a pole")
      .def("normal", &Surface::normal, py::arg("s1"), py::arg("s2"), "unit outward normal, exact at the poles")
      .def("is_pole", &Surface::isPole, py::arg("s1"), py::arg("s2"))
      .def(
          "project", [](const Surface& s, const py::object& p) { return s.project(vector3Arg(p, "p")); },
          py::arg("p"), "closest point, signed distance and its gradient")
      .def(
          "signed_distance", [](const Surface& s, const py::object& p) { return s.signedDistance(vector3Arg(p, "p")); },
          py::arg("p"))
      .def(
          "signed_distance_gradient",
          [](const Surface& s, const py::object& p) { return s.signedDistanceGradient(vector3Arg(p, "p")); },
          py::arg("p"))
      .def(
          "border_insets",
          [](const Surface& s, const py::object& p) { return insetsTuple(s.borderInsets(vector3Arg(p, "p"))); },
          py::arg("p"), "(e, grad_e): how far inside each border edge the foot of p lies; empty for a closed surface")
      .def(
          "distance_to_border",
          [](const Surface& s, const py::object& p) { return s.distanceToBorder(vector3Arg(p, "p")); }, py::arg("p"),
          "distance from p to the border curve (inf for a closed surface)")
      .def("solid_half_thickness", &Surface::solidHalfThickness,
           "depth below the surface within which the surface is the nearest part of its solid")
      .def("min_radius_of_curvature", &Surface::minRadiusOfCurvature,
           "rho_m: smallest principal radius of curvature (inf for a plane)")
      .def("param_bounds", &Surface::paramBounds)
      .def("type_name", &Surface::typeName)
      .def("__repr__", [](const Surface& s) { return "<" + s.typeName() + ">"; });

  py::class_<Ellipsoid, Surface>(m, "Ellipsoid",
                                 "g = c + R (a cos s2 cos s1, b cos s2 sin s1, c3 sin s2); poles at s2 = +-pi/2")
      .def(py::init([](const py::object& center, const py::object& semi_axes, const py::object& rotation) {
             return Ellipsoid(vector3Arg(center, "center"), vector3Arg(semi_axes, "semi_axes"),
                              rotationArg(rotation, "rotation"));
           }),
           py::arg("center"), py::arg("semi_axes"), py::arg("rotation") = py::none())
      .def_property_readonly("center", [](const Ellipsoid& e) { return Eigen::Vector3d(e.center()); })
      .def_property_readonly("semi_axes", [](const Ellipsoid& e) { return Eigen::Vector3d(e.semiAxes()); })
      .def_property_readonly("rotation", [](const Ellipsoid& e) { return Eigen::Matrix3d(e.rotation()); })
      .def(
          "implicit_value", [](const Ellipsoid& e, const py::object& p) { return e.implicitValue(vector3Arg(p, "p")); },
          py::arg("p"), "sum (x_i/a_i)^2 - 1 in the ellipsoid frame (not a distance)");

  py::class_<Sphere, Surface>(m, "Sphere")
      .def(py::init([](const py::object& center, double radius) { return Sphere(vector3Arg(center, "center"), radius); }),
           py::arg("center"), py::arg("radius"))
      .def_property_readonly("center", [](const Sphere& s) { return Eigen::Vector3d(s.center()); })
      .def_property_readonly("radius", &Sphere::radius);

  py::class_<TranslatedSurface, Surface>(m, "TranslatedSurface", "any surface moved by a translation (same normals)")
      .def(py::init([](const Surface& inner, const py::object& offset) {
             return TranslatedSurface(inner, vector3Arg(offset, "offset"));
           }),
           py::arg("inner"), py::arg("offset"))
      .def_property_readonly("offset", [](const TranslatedSurface& s) { return Eigen::Vector3d(s.offset()); });

  py::class_<Plane, Surface>(m, "Plane",
                             "Rectangular patch in the x-y plane of pose (4x4), normal = pose z axis; the top face "
                             "of a slab of the given thickness behind it")
      .def(py::init([](const py::object& pose, double hu, double hv, double thickness) {
             return Plane(poseArg(pose, "pose"), hu, hv, thickness);
           }),
           py::arg("pose"), py::arg("half_extent_u"), py::arg("half_extent_v"),
           py::arg("thickness") = Plane::kDefaultThickness)
      .def_property_readonly("thickness", &Plane::thickness)
      .def_property_readonly("pose", [](const Plane& p) { return Eigen::Matrix4d(p.pose().matrix()); })
      .def_property_readonly("half_extent_u", &Plane::halfExtentU)
      .def_property_readonly("half_extent_v", &Plane::halfExtentV);

  py::class_<Cylinder, Surface>(m, "Cylinder", "Finite cylindrical wall, axis = pose z axis; the side of a solid capped cylinder")
      .def(py::init([](const py::object& pose, double radius, double half_length) {
             return Cylinder(poseArg(pose, "pose"), radius, half_length);
           }),
           py::arg("pose"), py::arg("radius"), py::arg("half_length"))
      .def_property_readonly("pose", [](const Cylinder& c) { return Eigen::Matrix4d(c.pose().matrix()); })
      .def_property_readonly("radius", &Cylinder::radius)
      .def_property_readonly("half_length", &Cylinder::halfLength);

  py::enum_<BeltRegion>(m, "BeltRegion", "OUTSIDE h > 2d, EXTERNAL_BELT d < h <= 2d, INTERNAL_BELT 0 <= h <= d, INSIDE h < 0")
      .value("OUTSIDE", BeltRegion::Outside)
      .value("EXTERNAL_BELT", BeltRegion::ExternalBelt)
      .value("INTERNAL_BELT", BeltRegion::InternalBelt)
      .value("INSIDE", BeltRegion::Inside);

  py::class_<BeltState>(m, "BeltState", "Level, gap and region of the tip centre (BeltZone.state).")
      .def_property_readonly("h", [](const BeltState& s) { return s.h; })
      .def_property_readonly("grad_h", [](const BeltState& s) { return Eigen::Vector3d(s.grad_h); })
      .def_property_readonly("gap", [](const BeltState& s) { return s.gap; })
      .def_property_readonly("penetration", [](const BeltState& s) { return s.penetration; })
      .def_property_readonly("border_clearance", [](const BeltState& s) { return s.border_clearance; })
      .def_property_readonly("projection", [](const BeltState& s) { return s.projection; })
      .def_property_readonly("region", [](const BeltState& s) { return s.region; })
      .def("__repr__", [](const BeltState& s) {
        std::ostringstream o;
        o << "<BeltState h=" << s.h << " gap=" << s.gap << " region=" << regionName(s.region) << ">";
        return o.str();
      });

  const auto p3 = [](const py::object& p) { return vector3Arg(p, "p"); };
  py::class_<BeltZone>(m, "BeltZone",
                       "Belt zones around a surface for a tip sphere: h = sigma(p) - tip_radius + delta + eps_d")
      .def(py::init<const Surface&, double, double, double>(), py::arg("surface"), py::arg("delta"), py::arg("eps_d"),
           py::arg("tip_radius"))
      .def_property_readonly("surface", &BeltZone::surface, py::return_value_policy::reference_internal,
                             "the zone's own copy of the surface")
      .def_property_readonly("delta", &BeltZone::delta)
      .def_property_readonly("eps_d", &BeltZone::epsD)
      .def_property_readonly("tip_radius", &BeltZone::tipRadius)
      .def("h", [p3](const BeltZone& z, const py::object& p) { return z.h(p3(p)); }, py::arg("p"))
      .def("h_gradient", [p3](const BeltZone& z, const py::object& p) { return z.hGradient(p3(p)); }, py::arg("p"))
      .def("state", [p3](const BeltZone& z, const py::object& p) { return z.state(p3(p)); }, py::arg("p"))
      .def("region", [p3](const BeltZone& z, const py::object& p) { return z.region(p3(p)); }, py::arg("p"))
      .def("region_of", &BeltZone::regionOf, py::arg("h"), "the region of a level, ignoring a border")
      .def_property_readonly("lateral_margin", &BeltZone::lateralMargin, "m = delta + eps_d: the belt ends m inside a border")
      .def_property_readonly("border_margin", &BeltZone::borderMargin,
                             "m + delta: targets, paths and starts must stay this far inside a border")
      .def(
          "border_clearances", [p3](const BeltZone& z, const py::object& p) { return insetsTuple(z.borderClearances(p3(p))); },
          py::arg("p"), "(c, grad_c): border insets minus the lateral margin")
      .def(
          "border_problem", [p3](const BeltZone& z, const py::object& p) { return z.borderProblem(p3(p)); },
          py::arg("p"), "'' when the surface point p keeps the border margin, else why not")
      .def(
          "start_border_problem", [](const BeltZone& z, const py::object& p) { return z.startBorderProblem(vector3Arg(p, "tip")); },
          py::arg("tip"), "'' when the tip centre is at least the border margin from the border curve, else why not")
      .def("g_prime", &BeltZone::gPrime, py::arg("s1"), py::arg("s2"), "g - eps_d N (tip's deepest point at h = delta)")
      .def("g1", &BeltZone::g1, py::arg("s1"), py::arg("s2"), "g - (delta + eps_d) N (h = 0)")
      .def("g2", &BeltZone::g2, py::arg("s1"), py::arg("s2"), "g + (delta - eps_d) N (h = 2 delta)")
      .def("tip_center_at", &BeltZone::tipCenterAt, py::arg("s1"), py::arg("s2"), py::arg("h"),
           "tip centre above g(s1, s2) on level h")
      .def("beta_b", &BeltZone::betaB, py::arg("h"))
      .def("beta_b_derivative", &BeltZone::betaBDerivative, py::arg("h"));

  py::class_<Clearance>(m, "Clearance", "Metric clearance of a sphere (metres) and its gradient w.r.t. the centre.")
      .def_property_readonly("value", [](const Clearance& c) { return c.value; })
      .def_property_readonly("gradient", [](const Clearance& c) { return Eigen::Vector3d(c.gradient); })
      .def("__repr__", [](const Clearance& c) {
        std::ostringstream o;
        o << "<Clearance value=" << c.value << " gradient=" << vec(c.gradient) << ">";
        return o.str();
      });

  py::class_<EllipsoidObstacle>(m, "EllipsoidObstacle", "Solid ellipsoid obstacle; clearance = sigma(p) - r")
      .def(py::init([](const py::object& center, const py::object& semi_axes, const py::object& rotation) {
             return EllipsoidObstacle(vector3Arg(center, "center"), vector3Arg(semi_axes, "semi_axes"),
                                      rotationArg(rotation, "rotation"));
           }),
           py::arg("center"), py::arg("semi_axes"), py::arg("rotation") = py::none())
      .def_property_readonly("shape", &EllipsoidObstacle::shape, py::return_value_policy::reference_internal)
      .def(
          "clearance",
          [p3](const EllipsoidObstacle& o, const py::object& p, double r) { return o.clearance(p3(p), r); },
          py::arg("p"), py::arg("r"), "clearance of the sphere (centre p, radius r)");

  py::class_<SurfaceRegion>(m, "SurfaceRegion", "Ball the tool point must avoid; clearance = |p - c| - radius - r")
      .def(py::init([](const py::object& center, double radius) {
             return SurfaceRegion(vector3Arg(center, "center"), radius);
           }),
           py::arg("center"), py::arg("radius"))
      .def_property_readonly("center", [](const SurfaceRegion& s) { return Eigen::Vector3d(s.center()); })
      .def_property_readonly("radius", &SurfaceRegion::radius)
      .def(
          "clearance", [p3](const SurfaceRegion& s, const py::object& p, double r) { return s.clearance(p3(p), r); },
          py::arg("p"), py::arg("r"))
      .def("intersects_surface", &SurfaceRegion::intersectsSurface, py::arg("surface"),
           "True when the ball reaches the surface: |sigma(center)| < radius");
  bindSceneAndClearances(m);
}

}  // namespace surfctl::python
