#pragma once
// Internal: URDF (urdfdom) → our chain description and a KDL::Chain.
//
// We build the chain ourselves instead of using kdl_parser (docs/design.md §1). The mapping
// is the standard one: the segment for a child link carries the URDF joint (its axis
// expressed in the parent frame, through the joint origin) and, as its tip frame, the
// joint origin; so segment.pose(q) = origin · Rot(axis_child, q), the child link frame.
// The segment's inertia is the link's body_inertial (its <inertial> with the links it carries
// lumped in, carried_inertia.hpp), expressed in the child link frame.

#include <kdl/chain.hpp>
#include <string>
#include <vector>

#include "model/urdf_attachments.hpp"
#include "surfctl/model/robot_model.hpp"

namespace surfctl::detail {

struct ChainDescription {
  std::string robot_name;
  std::vector<LinkInfo> links;    // base link first, tool link last
  std::vector<JointInfo> joints;  // actuated joints, chain order
  KDL::Chain chain;               // one segment per link after the base
  Attachments attachments;        // the links off the chain
};

/// `source` names the file (or "<string>") in error messages.
ChainDescription buildChainFromUrdf(const std::string& xml, const std::string& source,
                                    const std::string& base_link, const std::string& tool_link);

/// Reads a file; throws std::invalid_argument naming the path if it is missing or unreadable.
std::string readTextFile(const std::string& path);

}  // namespace surfctl::detail
