#include "model/urdf_attachments.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace surfctl::detail {
namespace {

bool onChain(const std::vector<std::string>& chain, const std::string& name) {
  return std::find(chain.begin(), chain.end(), name) != chain.end();
}

class Collector {
 public:
  Collector(const urdf::ModelInterface& model, const std::vector<std::string>& chain, const std::string& source)
      : model_(model), chain_(chain), source_(source) {}

  Attachments run() {
    for (std::size_t ci = 0; ci < chain_.size(); ++ci) {
      const urdf::LinkConstSharedPtr link = model_.getLink(chain_[ci]);
      for (const auto& child : link->child_links) {
        if (!onChain(chain_, child->name)) visit(*child, *child->parent_joint, false, static_cast<int>(ci), {}, {}, "");
      }
      // Above the base only: every other chain link's parent is on the chain.
      if (ci == 0 && link->getParent()) visit(*link->getParent(), *link->parent_joint, true, 0, {}, {}, "");
    }
    return std::move(out_);
  }

 private:
  // `link` is reached from the chain through `joint` (walked child → parent when `upward`).
  void visit(const urdf::Link& link, const urdf::Joint& joint, bool upward, int chain_link,
             std::vector<AttachmentStep> steps, std::vector<int> passive, std::string unplaceable) {
    AttachmentStep step;
    step.origin = toEigen(joint.parent_to_joint_origin_transform);
    step.upward = upward;
    switch (joint.type) {
      case urdf::Joint::FIXED:
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        step.axis = unitAxis(joint, source_);
        step.prismatic = joint.type == urdf::Joint::PRISMATIC;
        step.passive = addPassive(joint);
        passive.push_back(step.passive);
        break;
      }
      default:
        if (unplaceable.empty()) {
          unplaceable = std::string("behind the ") + (joint.type == urdf::Joint::FLOATING ? "floating" : "planar") +
                        " joint '" + joint.name + "', which has no position to hold";
        }
    }
    steps.push_back(step);
    const LinkInfo info = describeLink(link, source_);
    AttachedLink a;
    a.name = info.name;
    a.chain_link = chain_link;
    a.passive_joints = passive;
    a.has_mass = info.has_inertial && info.inertial.mass > 0.0;
    a.has_inertial = info.has_inertial;
    a.inertial = info.inertial;
    a.collisions = info.collisions;
    a.unplaceable = unplaceable;
    out_.links.push_back(a);
    out_.paths.push_back(steps);
    for (const auto& child : link.child_links) {
      if (child.get() == nullptr || onChain(chain_, child->name)) continue;
      if (upward && visited(child->name)) continue;  // the link we came up from
      visit(*child, *child->parent_joint, false, chain_link, steps, passive, unplaceable);
    }
    if (upward && link.getParent()) {
      visit(*link.getParent(), *link.parent_joint, true, chain_link, steps, passive, unplaceable);
    }
  }

  bool visited(const std::string& name) const {
    return onChain(chain_, name) || std::any_of(out_.links.begin(), out_.links.end(),
                                                [&](const AttachedLink& l) { return l.name == name; });
  }

  int addPassive(const urdf::Joint& joint) {
    PassiveJoint p;
    p.name = joint.name;
    p.type = joint.type == urdf::Joint::PRISMATIC    ? JointType::Prismatic
             : joint.type == urdf::Joint::CONTINUOUS ? JointType::Continuous
                                                     : JointType::Revolute;
    const double inf = std::numeric_limits<double>::infinity();
    p.lower = -inf;
    p.upper = inf;
    if (joint.limits && p.type != JointType::Continuous) {
      p.lower = joint.limits->lower;
      p.upper = joint.limits->upper;
      if (!(p.lower <= p.upper)) {
        throw std::invalid_argument(source_ + ": joint '" + joint.name + "' <limit lower=" + formatNumber(p.lower) +
                                    " upper=" + formatNumber(p.upper) +
                                    ">: expected lower <= upper");
      }
    }
    if (joint.mimic) {
      p.mimics = joint.mimic->joint_name;
      p.multiplier = joint.mimic->multiplier;
      p.offset = joint.mimic->offset;
    }
    out_.joints.push_back(p);
    return static_cast<int>(out_.joints.size()) - 1;
  }

  const urdf::ModelInterface& model_;
  const std::vector<std::string>& chain_;
  const std::string& source_;
  Attachments out_;
};

double defaultPosition(const PassiveJoint& j) { return std::clamp(0.0, j.lower, j.upper); }

Eigen::Isometry3d motion(const AttachmentStep& s, double q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (s.prismatic) {
    T.translation() = q * s.axis;
  } else {
    T.linear() = Eigen::AngleAxisd(q, s.axis).toRotationMatrix();
  }
  return T;
}

}  // namespace

Attachments collectAttachments(const urdf::ModelInterface& model, const std::vector<std::string>& chain,
                               const std::string& source) {
  Attachments a = Collector(model, chain, source).run();
  // A mimic of a joint that is not passive (a chain joint, or one outside the tree walked) has
  // nothing to follow here: it is held at its own position like any other passive joint.
  for (PassiveJoint& j : a.joints) {
    const bool found = std::any_of(a.joints.begin(), a.joints.end(),
                                   [&](const PassiveJoint& o) { return o.name == j.mimics && o.mimics.empty(); });
    if (!found) j.mimics.clear();
    j.position = defaultPosition(j);
  }
  return a;
}

void placeAttachments(Attachments& a) {
  for (PassiveJoint& j : a.joints) {
    if (j.mimics.empty()) continue;
    for (const PassiveJoint& m : a.joints) {
      if (m.name == j.mimics) j.position = j.multiplier * m.position + j.offset;
    }
  }
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (const AttachmentStep& s : a.paths[i]) {
      const double q = s.passive >= 0 ? a.joints[static_cast<std::size_t>(s.passive)].position : 0.0;
      const Eigen::Isometry3d parent_T_child = s.origin * motion(s, q);
      T = T * (s.upward ? parent_T_child.inverse() : parent_T_child);
    }
    a.links[i].chain_T_link = T;
  }
}

}  // namespace surfctl::detail
