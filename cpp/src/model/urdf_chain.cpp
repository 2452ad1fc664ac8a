#include "model/urdf_chain.hpp"
#include "model/urdf_attachments.hpp"
#include "model/carried_inertia.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

namespace surfctl::detail {

Eigen::Isometry3d toEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << pose.position.x, pose.position.y, pose.position.z;
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  T.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return T;
}

namespace {

KDL::Frame toKdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

KDL::Vector toKdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

std::string listLinks(const urdf::ModelInterface& model) {
  std::string out;
  for (const auto& kv : model.links_) {
    if (!out.empty()) out += ", ";
    out += kv.first;
  }
  return out;
}

std::vector<CollisionShape> collisionShapes(const urdf::Link& link) {
  std::vector<CollisionShape> shapes;
  for (const auto& col : link.collision_array) {
    if (!col || !col->geometry) continue;
    CollisionShape shape;
    shape.link_T_shape = toEigen(col->origin);
    switch (col->geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(*col->geometry);
        shape.type = CollisionShape::Type::Sphere;
        shape.size << s.radius, 0.0, 0.0;
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*col->geometry);
        shape.type = CollisionShape::Type::Box;
        shape.size << b.dim.x, b.dim.y, b.dim.z;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*col->geometry);
        shape.type = CollisionShape::Type::Cylinder;
        shape.size << c.radius, c.length, 0.0;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*col->geometry);
        shape.type = CollisionShape::Type::Mesh;
        shape.mesh_filename = m.filename;
        shape.size << m.scale.x, m.scale.y, m.scale.z;
        break;
      }
    }
    shapes.push_back(shape);
  }
  return shapes;
}

}  // namespace

Eigen::Vector3d unitAxis(const urdf::Joint& joint, const std::string& source) {
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  const double n = axis.norm();
  if (!std::isfinite(n) || n < 1e-12) {
    throw std::invalid_argument(source + ": joint '" + joint.name + "' <axis xyz> is zero or not finite");
  }
  return axis / n;
}

LinkInfo describeLink(const urdf::Link& link, const std::string& source) {
  LinkInfo info;
  info.name = link.name;
  info.collisions = collisionShapes(link);
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    if (!std::isfinite(in.mass) || in.mass < 0.0) {
      throw std::invalid_argument(source + ": link '" + link.name + "' <inertial><mass value=\"" +
                                  formatNumber(in.mass) + "\">: expected a finite mass >= 0");
    }
    const Eigen::Isometry3d T = toEigen(in.origin);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) {
      throw std::invalid_argument(source + ": link '" + link.name + "' <inertia> has a non-finite entry");
    }
    info.has_inertial = true;
    info.inertial.mass = in.mass;
    info.inertial.com = T.translation();
    // URDF gives the inertia about the COM in the <inertial> frame's axes.
    info.inertial.inertia = T.linear() * I * T.linear().transpose();
  }
  return info;
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) {
    throw std::invalid_argument("URDF file '" + path + "' cannot be opened (missing or unreadable)");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw std::invalid_argument("URDF file '" + path + "' could not be read");
  return buffer.str();
}

ChainDescription buildChainFromUrdf(const std::string& xml, const std::string& source,
                                    const std::string& base_link, const std::string& tool_link) {
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw std::invalid_argument(source + ": the URDF is empty");
  }
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) {
    throw std::invalid_argument(source +
                                ": not a valid URDF (malformed XML or a <robot> that urdfdom rejects; "
                                "urdfdom printed the details above)");
  }
  // urdfdom keeps the last of several parent joints of a link without a word: a link with
  // two parents (a closed loop) must be refused here, or the chain would silently use one.
  {
    std::map<std::string, std::string> parent_joint;
    for (const auto& kv : model->joints_) {
      if (!kv.second) continue;
      const std::string& child = kv.second->child_link_name;
      const auto it = parent_joint.find(child);
      if (it != parent_joint.end()) {
        throw std::invalid_argument(source + ": link '" + child + "' is the child of two joints ('" + it->second +
                                    "' and '" + kv.first +
                                    "'); expected a tree (every link has at most one parent joint, no closed loops)");
      }
      parent_joint.emplace(child, kv.first);
    }
  }
  const urdf::LinkConstSharedPtr base = model->getLink(base_link);
  if (!base) {
    throw std::invalid_argument(source + ": unknown base link '" + base_link + "' (links: " + listLinks(*model) + ")");
  }
  const urdf::LinkConstSharedPtr tool = model->getLink(tool_link);
  if (!tool) {
    throw std::invalid_argument(source + ": unknown tool link '" + tool_link + "' (links: " + listLinks(*model) + ")");
  }

  // Walk up from the tool to the base; the chain is the reversed path.
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = tool; link; link = link->getParent()) {
    path.push_back(link);
    if (link->name == base_link) break;
  }
  if (path.back()->name != base_link) {
    throw std::invalid_argument(source + ": tool link '" + tool_link + "' is not below base link '" + base_link +
                                "' in the URDF tree");
  }
  std::reverse(path.begin(), path.end());

  ChainDescription out;
  out.robot_name = model->getName();
  out.links.push_back(describeLink(*path.front(), source));

  for (std::size_t k = 1; k < path.size(); ++k) {
    const urdf::Link& link = *path[k];
    const urdf::Joint& joint = *link.parent_joint;
    LinkInfo info = describeLink(link, source);
    info.parent_T_link_at_zero = toEigen(joint.parent_to_joint_origin_transform);
    const KDL::Frame origin = toKdl(info.parent_T_link_at_zero);

    Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    KDL::Joint kdl_joint(joint.name, KDL::Joint::None);
    JointInfo jinfo;
    jinfo.name = joint.name;
    switch (joint.type) {
      case urdf::Joint::FIXED:
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        if (joint.mimic) {
          // A mimic joint is driven by another joint: the chain would have fewer independent
          // coordinates than joints, and every joint here is commanded on its own.
          throw std::invalid_argument(source + ": joint '" + joint.name + "' mimics joint '" + joint.mimic->joint_name +
                                      "'; expected independently actuated joints only (no <mimic>) between '" +
                                      base_link + "' and '" + tool_link + "'");
        }
        axis = unitAxis(joint, source);
        const bool prismatic = joint.type == urdf::Joint::PRISMATIC;
        jinfo.type = prismatic ? JointType::Prismatic
                               : (joint.type == urdf::Joint::CONTINUOUS ? JointType::Continuous : JointType::Revolute);
        jinfo.axis = axis;
        const double inf = std::numeric_limits<double>::infinity();
        jinfo.lower = -inf;
        jinfo.upper = inf;
        jinfo.velocity = inf;
        jinfo.effort = inf;
        if (joint.limits) {
          if (jinfo.type != JointType::Continuous) {
            jinfo.lower = joint.limits->lower;
            jinfo.upper = joint.limits->upper;
            if (!(jinfo.lower < jinfo.upper)) {
              throw std::invalid_argument(source + ": joint '" + joint.name + "' <limit lower=" +
                                          formatNumber(jinfo.lower) + " upper=" + formatNumber(jinfo.upper) +
                                          ">: expected lower < upper");
            }
          }
          if (joint.limits->velocity > 0.0) jinfo.velocity = joint.limits->velocity;
          if (joint.limits->effort > 0.0) jinfo.effort = joint.limits->effort;
        } else if (jinfo.type != JointType::Continuous) {
          throw std::invalid_argument(source + ": joint '" + joint.name + "' has no <limit> (required for " +
                                      (prismatic ? "prismatic" : "revolute") + " joints)");
        }
        // KDL wants the axis in the segment's base (parent) frame, through the joint origin.
        const KDL::Vector axis_parent = origin.M * toKdl(axis);
        kdl_joint = KDL::Joint(joint.name, origin.p, axis_parent,
                               prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
        info.joint_index = static_cast<int>(out.joints.size());
        jinfo.link_index = static_cast<int>(out.links.size());
        out.joints.push_back(jinfo);
        break;
      }
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
      default: {
        const char* type = joint.type == urdf::Joint::FLOATING ? "floating"
                           : joint.type == urdf::Joint::PLANAR ? "planar"
                                                               : "unknown";
        throw std::invalid_argument(source + ": joint '" + joint.name + "' has type '" + type +
                                    "', which a serial arm model does not support (revolute, continuous, "
                                    "prismatic and fixed are)");
      }
    }
    info.joints_before = static_cast<int>(out.joints.size());

    // The segment's inertia is the link's with the links it carries (lumpCarriedInertials, below).
    out.chain.addSegment(KDL::Segment(link.name, kdl_joint, origin, KDL::RigidBodyInertia::Zero()));
    out.links.push_back(std::move(info));
  }

  std::vector<std::string> chain_names;
  for (const LinkInfo& l : out.links) chain_names.push_back(l.name);
  out.attachments = collectAttachments(*model, chain_names, source);
  placeAttachments(out.attachments);
  lumpCarriedInertials(out);

  if (out.joints.empty()) {
    throw std::invalid_argument(source + ": the chain from '" + base_link + "' to '" + tool_link +
                                "' has zero actuated joints");
  }
  return out;
}

}  // namespace surfctl::detail
