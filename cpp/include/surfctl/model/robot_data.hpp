#pragma once
// RobotData: the workspace of RobotModel's queries (in the spirit of Pinocchio's Data).
//
// A RobotModel is the arm's description and never changes while it is shared; every
// query is a const member of the model that reads and writes a RobotData:
//
//   const RobotModel& model = ...;
//   RobotData data(model);                   // allocates; do it at set-up
//   model.forwardKinematics(data, q);        // fills data: link poses, joint axes
//   model.toolPoint(data); model.pointJacobian(data, link, p, J);  // read it
//   model.massMatrix(data, q, M);            // KDL scratch lives in data too
//
// Contract:
// - A RobotData is built for one model and must not outlive it (its KDL solvers refer
//   to the model's chain).
// - A model changed after the data was built (gravity, base placement, masses, limits,
//   tool offset: any setter) needs new data: `data.isFor(model)` turns false, and
//   `model.checkData(data)` throws std::logic_error. Components check at their set-up
//   boundaries (construction, reset); the queries themselves only assert it.
// - Kinematic reads (linkPose, toolPoint, the Jacobians, joint axes) see the q of the
//   last forwardKinematics(data, q); dynamics queries take q and leave the kinematics
//   alone. `data.hasKinematicsAt(q)` says whether that q is exactly this one, so a caller
//   that may be handed the same q twice (a task controller and its navigation function in
//   one period) computes the kinematics once.
// - One RobotData per thread / per user; a const model can serve any number of them.
// - Copying a RobotData gives an independent workspace for the same model (allocates).
//   A moved-from RobotData may only be assigned to or destroyed.

#include <Eigen/Core>
#include <memory>

namespace surfctl {

class RobotModel;

class RobotData {
 public:
  explicit RobotData(const RobotModel& model);
  RobotData(const RobotData& other);
  RobotData& operator=(const RobotData& other);
  RobotData(RobotData&&) noexcept;
  RobotData& operator=(RobotData&&) noexcept;
  ~RobotData();

  /// True when this data was built for `model` and the model has not changed since.
  bool isFor(const RobotModel& model) const;
  /// True when the last RobotModel::forwardKinematics on this data was at exactly `q`
  /// (bit for bit: −0.0 and 0.0 differ, a NaN never matches). Allocation-free.
  bool hasKinematicsAt(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  struct Impl;  ///< opaque: KDL objects stay out of the public header

 private:
  friend class RobotModel;
  std::unique_ptr<Impl> impl_;
};

}  // namespace surfctl
