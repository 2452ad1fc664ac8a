#include <pybind11/stl.h>

#include <memory>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "surfctl/model/robot_model.hpp"

namespace surfctl::python {

RobotData& scratchData(const RobotModel& model) {
  // Matching the revision (unique across models) rules out a data built for a model that
  // has since been freed and whose address was reused.
  thread_local std::unique_ptr<RobotData> data;
  if (!data || !data->isFor(model)) data = std::make_unique<RobotData>(model);
  return *data;
}

namespace {
Eigen::Isometry3d isometryArg(const py::handle& obj, const char* name) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = matrixArg(obj, 4, 4, name);
  return T;
}

// URDF <collision> shapes as dicts: type, pose (4x4 in the link frame), size, mesh_filename.
py::list shapeDicts(const std::vector<CollisionShape>& shapes) {
  static const char* const kNames[] = {"sphere", "box", "cylinder", "mesh"};
  py::list out;
  for (const CollisionShape& s : shapes) {
    py::dict d;
    d["type"] = kNames[static_cast<int>(s.type)];
    d["pose"] = Eigen::Matrix4d(s.link_T_shape.matrix());
    d["size"] = Eigen::Vector3d(s.size);
    d["mesh_filename"] = s.mesh_filename;
    out.append(d);
  }
  return out;
}
}  // namespace

void bind_model(py::module_& m) {
  py::enum_<JointType>(m, "JointType")
      .value("REVOLUTE", JointType::Revolute)
      .value("CONTINUOUS", JointType::Continuous)
      .value("PRISMATIC", JointType::Prismatic);

  py::class_<JointInfo>(m, "JointInfo", "An actuated joint of the chain.")
      .def_readonly("name", &JointInfo::name)
      .def_readonly("type", &JointInfo::type)
      .def_readonly("link_index", &JointInfo::link_index)
      .def_readonly("axis", &JointInfo::axis)
      .def_readonly("lower", &JointInfo::lower)
      .def_readonly("upper", &JointInfo::upper)
      .def_readonly("velocity", &JointInfo::velocity)
      .def_readonly("effort", &JointInfo::effort)
      .def("__repr__", [](const JointInfo& j) { return "<JointInfo '" + j.name + "'>"; });

  py::class_<PassiveJoint>(m, "PassiveJoint", "A joint off the chain, held at a position (docs/body-model.md).")
      .def_readonly("name", &PassiveJoint::name)
      .def_readonly("type", &PassiveJoint::type)
      .def_readonly("lower", &PassiveJoint::lower)
      .def_readonly("upper", &PassiveJoint::upper)
      .def_readonly("mimics", &PassiveJoint::mimics)
      .def_readonly("position", &PassiveJoint::position)
      .def("__repr__", [](const PassiveJoint& j) { return "<PassiveJoint '" + j.name + "'>"; });
  py::class_<AttachedLink>(m, "AttachedLink", "A link off the chain, carried by a chain link (docs/body-model.md).")
      .def_readonly("name", &AttachedLink::name)
      .def_readonly("chain_link", &AttachedLink::chain_link)
      .def_property_readonly("chain_T_link", [](const AttachedLink& a) { return Eigen::Matrix4d(a.chain_T_link.matrix()); })
      .def_readonly("passive_joints", &AttachedLink::passive_joints)
      .def_readonly("has_mass", &AttachedLink::has_mass)
      .def_property_readonly(
          "collision_shapes", [](const AttachedLink& a) { return shapeDicts(a.collisions); },
          "its URDF <collision> shapes, as RobotModel.collision_shapes gives them (poses in its own frame)")
      .def_readonly("unplaceable", &AttachedLink::unplaceable)
      .def("__repr__", [](const AttachedLink& a) { return "<AttachedLink '" + a.name + "'>"; });

  py::class_<RobotModel>(m, "RobotModel",
                         "A serial arm from URDF: kinematics and dynamics (KDL). Components built from a model keep "
                         "their own copy.")
      .def_static(
          "from_urdf",
          [](const std::string& path, const std::string& base_link, const std::string& tool_link,
             const py::object& tool_offset) {
            return RobotModel::fromUrdfFile(path, base_link, tool_link, vector3Arg(tool_offset, "tool_offset"));
          },
          py::arg("path"), py::arg("base_link"), py::arg("tool_link"),
          py::arg("tool_offset") = py::make_tuple(0.0, 0.0, 0.0),
          "Load a URDF file; the chain runs from base_link to tool_link; tool_offset is the tip in the tool link frame.")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const std::string& base_link, const std::string& tool_link,
             const py::object& tool_offset) {
            return RobotModel::fromUrdfString(xml, base_link, tool_link, vector3Arg(tool_offset, "tool_offset"));
          },
          py::arg("xml"), py::arg("base_link"), py::arg("tool_link"),
          py::arg("tool_offset") = py::make_tuple(0.0, 0.0, 0.0))
      .def("copy", [](const RobotModel& self) { return RobotModel(self); })
      .def_property_readonly("dof", &RobotModel::dof)
      .def_property_readonly("name", &RobotModel::name)
      .def_property_readonly("base_link", &RobotModel::baseLink)
      .def_property_readonly("tool_link", &RobotModel::toolLink)
      .def_property_readonly("link_names",
                             [](const RobotModel& self) {
                               std::vector<std::string> names;
                               for (const auto& l : self.links()) names.push_back(l.name);
                               return names;
                             })
      .def_property_readonly("joints", &RobotModel::joints)
      .def_property_readonly("attached_links", &RobotModel::attachedLinks)
      .def_property_readonly("passive_joints", &RobotModel::passiveJoints)
      .def("set_passive_joint_positions", &RobotModel::setPassiveJointPositions, py::arg("positions"),
           "Hold the named passive joints at these positions ([(name, value)]; the others at 0 clamped into their "
           "limits) and re-place the attached links.")
      .def_property_readonly("has_dynamics", &RobotModel::hasDynamics)
      .def_property_readonly("moving_mass", &RobotModel::movingMass)
      .def("scale_masses", &RobotModel::scaleMasses, py::arg("factor"),
           "multiply every link's mass and inertia by factor (in place)")
      .def("link_index", &RobotModel::linkIndex, py::arg("link_name"))
      .def_property(
          "tool_offset", [](const RobotModel& self) { return Eigen::Vector3d(self.toolOffset()); },
          [](RobotModel& self, const py::object& v) { self.setToolOffset(vector3Arg(v, "tool_offset")); })
      .def_property(
          "base_placement", [](const RobotModel& self) { return Eigen::Matrix4d(self.basePlacement().matrix()); },
          [](RobotModel& self, const py::object& T) { self.setBasePlacement(isometryArg(T, "base_placement")); },
          "4x4 pose of the base link in the world frame")
      .def_property(
          "gravity_vector", [](const RobotModel& self) { return Eigen::Vector3d(self.gravity()); },
          [](RobotModel& self, const py::object& g) { self.setGravity(vector3Arg(g, "gravity_vector")); },
          "gravity in the world frame, m/s^2 (default (0, 0, -9.81))")
      .def_property_readonly("position_limits",
                             [](const RobotModel& self) {
                               return py::make_tuple(Eigen::VectorXd(self.positionLower()),
                                                     Eigen::VectorXd(self.positionUpper()));
                             })
      .def_property_readonly("velocity_limits", [](const RobotModel& self) { return Eigen::VectorXd(self.velocityLimit()); })
      .def_property_readonly("effort_limits", [](const RobotModel& self) { return Eigen::VectorXd(self.effortLimit()); })
      .def(
          "set_position_limits",
          [](RobotModel& self, const py::object& lo, const py::object& hi) {
            self.setPositionLimits(vectorArg(lo, self.dof(), "lower"), vectorArg(hi, self.dof(), "upper"));
          },
          py::arg("lower"), py::arg("upper"))
      .def(
          "set_velocity_limits",
          [](RobotModel& self, const py::object& v) { self.setVelocityLimits(vectorArg(v, self.dof(), "velocity")); },
          py::arg("velocity"))
      .def(
          "forward_kinematics",
          [](const RobotModel& self, const py::object& q) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q");
            self.checkConfiguration(qv);
            RobotData& data = scratchData(self);
            self.forwardKinematics(data, qv);
            return Eigen::Matrix4d(self.toolPose(data).matrix());
          },
          py::arg("q"), "4x4 world pose of the tool frame (tool link frame moved to the tool point)")
      .def(
          "link_pose",
          [](const RobotModel& self, const py::object& q, const std::string& link) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q");
            self.checkConfiguration(qv);
            const int index = self.linkIndex(link);
            RobotData& data = scratchData(self);
            self.forwardKinematics(data, qv);
            return Eigen::Matrix4d(self.linkPose(data, index).matrix());
          },
          py::arg("q"), py::arg("link"))
      .def(
          "link_poses",
          [](const RobotModel& self, const py::object& q) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q");
            self.checkConfiguration(qv);
            RobotData& data = scratchData(self);
            self.forwardKinematics(data, qv);
            const int n = static_cast<int>(self.links().size());
            py::array_t<double> out({n, 4, 4});
            auto view = out.mutable_unchecked<3>();
            for (int i = 0; i < n; ++i) {
              const Eigen::Matrix4d T = self.linkPose(data, i).matrix();
              for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) view(i, r, c) = T(r, c);
            }
            return out;
          },
          py::arg("q"), "(links x 4 x 4) world poses of every link of the chain, in link_names order (one FK)")
      .def(
          "collision_shapes",
          [](const RobotModel& self, const std::string& link) {
            return shapeDicts(self.links()[static_cast<std::size_t>(self.linkIndex(link))].collisions);
          },
          py::arg("link"),
          "the link's URDF <collision> shapes as dicts: type ('sphere', 'box', 'cylinder', 'mesh'), pose (4x4 in "
          "the link frame), size (sphere: radius; box: edges; cylinder: radius, length along z), mesh_filename")
      .def(
          "jacobian",
          [](const RobotModel& self, const py::object& q) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q");
            self.checkConfiguration(qv);
            Eigen::MatrixXd J(6, self.dof());
            RobotData& data = scratchData(self);
            self.forwardKinematics(data, qv);
            self.toolJacobian(data, J);
            return J;
          },
          py::arg("q"), "6 x dof geometric Jacobian of the tool point (linear rows first), world frame")
      .def(
          "point_jacobian",
          [](const RobotModel& self, const py::object& q, const std::string& link, const py::object& p) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q");
            self.checkConfiguration(qv);
            const int index = self.linkIndex(link);
            Eigen::MatrixXd J(3, self.dof());
            RobotData& data = scratchData(self);
            self.forwardKinematics(data, qv);
            self.pointJacobian(data, index, vector3Arg(p, "point"), J);
            return J;
          },
          py::arg("q"), py::arg("link"), py::arg("point"), "3 x dof Jacobian of a point fixed in a link")
      .def(
          "mass_matrix",
          [](const RobotModel& self, const py::object& q) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q");
            self.checkConfiguration(qv);
            Eigen::MatrixXd M(self.dof(), self.dof());
            self.massMatrix(scratchData(self), qv, M);
            return M;
          },
          py::arg("q"))
      .def(
          "coriolis",
          [](const RobotModel& self, const py::object& q, const py::object& qd) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q"), qdv = vectorArg(qd, self.dof(), "qd");
            self.checkConfiguration(qv);
            self.checkConfiguration(qdv, "qd");
            Eigen::VectorXd c(self.dof());
            self.coriolis(scratchData(self), qv, qdv, c);
            return c;
          },
          py::arg("q"), py::arg("qd"), "C(q, qd) qd")
      .def(
          "gravity",
          [](const RobotModel& self, const py::object& q) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q");
            self.checkConfiguration(qv);
            Eigen::VectorXd g(self.dof());
            self.gravityTorque(scratchData(self), qv, g);
            return g;
          },
          py::arg("q"), "G(q)")
      .def(
          "inverse_dynamics",
          [](const RobotModel& self, const py::object& q, const py::object& qd, const py::object& qdd) {
            const Eigen::VectorXd qv = vectorArg(q, self.dof(), "q"), qdv = vectorArg(qd, self.dof(), "qd"),
                                  qddv = vectorArg(qdd, self.dof(), "qdd");
            self.checkConfiguration(qv);
            self.checkConfiguration(qdv, "qd");
            self.checkConfiguration(qddv, "qdd");
            Eigen::VectorXd tau(self.dof());
            self.inverseDynamics(scratchData(self), qv, qdv, qddv, tau);
            return tau;
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), "tau = M qdd + C qd + G (recursive Newton-Euler)")
      .def("__repr__", [](const RobotModel& self) {
        return "<RobotModel '" + self.name() + "' " + self.baseLink() + " -> " + self.toolLink() + ", " +
               std::to_string(self.dof()) + " joints>";
      });
}

}  // namespace surfctl::python
