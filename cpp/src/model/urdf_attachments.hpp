#pragma once
// Internal: the links of a URDF tree that are not on the chain base → tool (docs/body-model.md,
// "Links off the chain"). Each is carried by the nearest chain link in the tree; the way there
// is a list of steps through joints, each fixed or passive (held at a declared position).

#include <string>
#include <vector>
#include <urdf_model/model.h>

#include "surfctl/model/robot_model.hpp"

namespace surfctl::detail {

/// One joint on the way from a chain link to an attached link.
struct AttachmentStep {
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< the URDF joint origin (parent → joint)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit axis in the child frame
  int passive = -1;        ///< index in the passive joints; -1 for a fixed joint
  bool prismatic = false;
  bool upward = false;     ///< walked child → parent (from the base up to its parent)
};

struct Attachments {
  std::vector<AttachedLink> links;
  std::vector<PassiveJoint> joints;
  std::vector<std::vector<AttachmentStep>> paths;  ///< one per link
};

/// urdf_chain.cpp's readers, shared: a URDF pose as an isometry; a link's name, inertial and
/// collision shapes (errors name `source`).
Eigen::Isometry3d toEigen(const urdf::Pose& pose);
LinkInfo describeLink(const urdf::Link& link, const std::string& source);
/// A movable joint's <axis>, normalized; throws naming the joint when it is zero or not finite.
Eigen::Vector3d unitAxis(const urdf::Joint& joint, const std::string& source);

/// Every link of `model` not named in `chain` (base first), with the joints on its way.
Attachments collectAttachments(const urdf::ModelInterface& model, const std::vector<std::string>& chain,
                               const std::string& source);

/// Set chain_T_link of every attached link from the passive joints' positions (mimics resolved).
void placeAttachments(Attachments& a);

}  // namespace surfctl::detail
