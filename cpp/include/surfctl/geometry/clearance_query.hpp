#pragma once
// ClearanceQuery: every clearance of the scene at a configuration, with its gradient
// with respect to q (docs/design.md §2.3, §3 β_O). Pairs:
//   body sphere × obstacle   every body sphere against every workspace obstacle;
//   body sphere × surface    every body sphere not rigidly attached to the last joint
//                            (the tool's own spheres touch the surface by design);
//   tip × region             the tip sphere against every surface obstacle region;
//   tip × obstacle           the tip sphere against every workspace obstacle.
// Each clearance c is in metres (> 0 free, < 0 overlapping); ∇_q c = J_pᵀ ∇_p c with
// J_p the Jacobian of the sphere's centre.
//
// Real-time contract: construct once; evaluate() allocates nothing. Pairs whose cheap
// lower bound (Surface::signedDistanceLowerBound) exceeds `cutoff` are not
// refined: their value is that lower bound, exact(i) is false and their gradient is
// zero — a navigation function with influence distance ≤ cutoff is unaffected, and the
// minimum is exact whenever it is below the cutoff.
#include <limits>
#include <string>
#include <vector>

#include "surfctl/model/robot_model.hpp"
#include "surfctl/geometry/scene.hpp"

namespace surfctl {

enum class ClearanceKind { BodyObstacle, BodySurface, TipRegion, TipObstacle };

/// The smallest clearance of each kind (+inf for a kind with no pairs), from one pass.
struct ClearanceMinima {
  double body_obstacle = std::numeric_limits<double>::infinity();
  double body_surface = std::numeric_limits<double>::infinity();
  double tip_region = std::numeric_limits<double>::infinity();
  double tip_obstacle = std::numeric_limits<double>::infinity();
  double of(ClearanceKind kind) const;
};

struct ClearancePair {
  ClearanceKind kind = ClearanceKind::BodyObstacle;
  int sphere = -1;  ///< body sphere index, or -1 for the tip sphere
  int other = -1;   ///< obstacle or region index, -1 for the surface
};

class ClearanceQuery {
 public:
  /// Validates the scene against the model (throws std::invalid_argument).
  ClearanceQuery(const RobotModel& model, const Scene& scene);

  /// Evaluate every pair at the configuration of `data` (the q of its last
  /// model.forwardKinematics(data, q)). Allocation-free.
  void evaluate(const RobotModel& model, const RobotData& data,
                double cutoff = std::numeric_limits<double>::infinity());
  /// Like evaluate(), for callers that only need the pairs below `cutoff` (a navigation
  /// field's value and gradient): body spheres are grouped (a few consecutive spheres of
  /// one link, with a bounding sphere), and a group whose bounding sphere's lower bound
  /// (Surface::signedDistanceLowerBound, 1-Lipschitz) exceeds cutoff + its radius is
  /// skipped against that obstacle or surface — every pair in it would have been left
  /// unrefined by evaluate(). Consecutive calls reuse the last call's group bounds lowered by
  /// the distance each group's centre has moved (still lower bounds): a group they prove far
  /// needs no new bound, any other gets one, so the groups skipped are the same.
  /// Skipped pairs get value +inf (not their lower bound),
  /// exact() false and a zero gradient; every other pair gets exactly what evaluate()
  /// gives it, so value(i) and gradient(i) agree with evaluate() for every pair whose
  /// value is ≤ cutoff, and minValue() does whenever it is ≤ cutoff. Allocation-free.
  void evaluateNear(const RobotModel& model, const RobotData& data, double cutoff);
  /// evaluateNear(), then the minima completed: minValue(), minValue(kind) and argmin()
  /// are those evaluate() gives (for a log that reports the smallest clearance of each
  /// kind also when it is beyond cutoff), while the field's pairs cost what evaluateNear's
  /// do. A skipped group is looked at only if its bound (the group centre's lower bound
  /// minus the group radius, below every member's value) could undercut the smallest value
  /// of its kind found so far; its pairs then get evaluate()'s values. Pairs still skipped
  /// keep value +inf. (An exact tie between two pairs' values may name another pair than
  /// evaluate() would; the values agree.) Allocation-free.
  void evaluateNearWithMinima(const RobotModel& model, const RobotData& data, double cutoff);
  /// The second half of evaluateNearWithMinima(), for a caller that needs the field's pairs
  /// now and the minima later (the navigation function's minima on demand): after
  /// evaluateNear(model, data, cutoff) with the same `data` (its kinematics unchanged), the
  /// values, minima and argmin become evaluateNearWithMinima()'s, bit for bit. Does nothing
  /// when the last pass was not evaluateNear() or its minima are complete already.
  /// Allocation-free.
  void completeMinima(const RobotModel& model, const RobotData& data);
  /// True after evaluateNear() until completeMinima() (or another pass) runs.
  bool minimaPending() const { return minima_pending_; }
  /// evaluateNear() at a configuration close to the one `reference` (another query of the
  /// same scene) last evaluated with evaluateNear() or evaluateNearWithMinima(), with what
  /// `reference` found reused as the broad phase: a group, or a pair, is left out when its
  /// lower bound there, less the distance its bounding sphere's centre, or the body
  /// sphere's centre, has actually moved since (the bounds are 1-Lipschitz), still exceeds
  /// what evaluateNear() would test it against; a group `reference` left out is tested at
  /// its group level the same way. So only the pairs that can be within `cutoff` are
  /// evaluated — for π1's shifted points, ε q̇ away from the nominal one, the dozen or so
  /// pairs near an obstacle instead of every group's and pair's lower bound. Every pair
  /// whose value is ≤ cutoff gets exactly what evaluateNear() gives it; every other pair is
  /// +inf, inexact, with a zero gradient, and minValue() covers the evaluated pairs only.
  /// Falls back to evaluateNear() when `reference` has no such evaluation or is this query.
  /// Allocation-free.
  void evaluateAround(const RobotModel& model, const RobotData& data, double cutoff, const ClearanceQuery& reference);

  int size() const { return static_cast<int>(pairs_.size()); }
  const ClearancePair& pair(int i) const { return pairs_[static_cast<std::size_t>(i)]; }
  double value(int i) const { return values_[i]; }
  bool exact(int i) const { return exact_[static_cast<std::size_t>(i)] != 0; }
  /// ∂c_i/∂q (dof entries; zero when !exact(i)).
  Eigen::Ref<const Eigen::VectorXd> gradient(int i) const { return gradients_.col(i); }
  /// Index of the smallest clearance (−1 when there are no pairs) and its value (+inf then).
  int argmin() const { return argmin_; }
  double minValue() const;
  /// The smallest clearance among pairs of one kind (+inf when there are none).
  double minValue(ClearanceKind kind) const;
  /// minValue(kind) of every kind, kept by the last evaluation as it went (what a log row
  /// needs, without a pass over the pairs).
  ClearanceMinima minima() const;
  /// The pairs whose value is below the cutoff of the last evaluation, in increasing index
  /// order: nearPair(0 … nearCount() − 1). With the default cutoff of evaluate() (+inf),
  /// every pair.
  int nearCount() const { return near_count_; }
  int nearPair(int k) const { return near_[static_cast<std::size_t>(k)]; }
  /// Human-readable pair name, e.g. "link4/2/0 x obstacle 0" (allocates: for logs only).
  std::string describe(int i) const;
  const Scene& scene() const { return scene_; }

 private:
  void addGradient(const RobotModel& model, const RobotData& data, int i, int link, const Eigen::Vector3d& p,
                   const Eigen::Vector3d& grad_p);
  void evaluatePair(const RobotModel& model, const RobotData& data, int i, const Eigen::Vector3d& p, double cutoff,
                    double& best);
  void zeroGradient(int i);
  /// Value +inf, inexact, zero gradient: a pair left out.
  void leaveOut(int i);
  void beginPass();
  /// The lower bound of target t (an obstacle, or the surface last) at p.
  double targetLowerBound(std::size_t t, const Eigen::Vector3d& p) const;
  /// The index into group_far_ / group_bound_ / group_cleared_ of pair i's target.
  std::size_t targetOf(int i) const;

  // A group of consecutive body spheres on one link, with a bounding sphere (link frame)
  // that contains every sphere of the group: evaluateNear's broad phase.
  struct SphereGroup {
    int link = 0;
    int first = 0, count = 0;  ///< body sphere indices [first, first + count)
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double radius = 0.0;
  };

  Scene scene_;
  std::vector<ClearancePair> pairs_;
  std::vector<std::string> sphere_names_;
  Eigen::VectorXd values_;
  std::vector<char> exact_;
  Eigen::MatrixXd gradients_;
  std::vector<Eigen::Vector3d> sphere_world_;
  std::vector<char> grad_zero_;          ///< gradient column i is known to be all zero
  std::vector<int> sphere_first_pair_;   ///< first pair of body sphere s (its pairs are consecutive)
  std::vector<int> sphere_pair_count_;
  std::vector<SphereGroup> groups_;
  std::vector<char> group_far_;          ///< [group × (obstacles + 1)]: skipped against that target
  std::vector<double> group_bound_;      ///< [group × (obstacles + 1)]: a lower bound at the centre there
  std::vector<char> group_cleared_;      ///< [group × (obstacles + 1)]: its pairs there hold +inf, zero gradient
  std::vector<Eigen::Vector3d> group_center_world_;  ///< [group]: bounding-sphere centre at the last evaluateNear()
  std::vector<char> group_stale_;        ///< [group × (obstacles + 1)]: group_bound_ is an earlier bound less the motion since
  std::vector<double> lower_bound_;      ///< [pair]: the lower bound evaluatePair() compared with the cutoff
  bool groups_current_ = false;          ///< group_* and lower_bound_ describe the last evaluateNear()
  bool minima_pending_ = false;          ///< the last pass was evaluateNear(), without completeMinima() yet
  double near_cutoff_ = 0.0;             ///< that evaluateNear()'s cutoff
  std::vector<int> near_;                ///< pairs below the last cutoff, increasing
  int near_count_ = 0;
  std::vector<int> around_written_;      ///< pairs evaluateAround() gave values to (to reset next time)
  int around_written_count_ = -1;        ///< −1: the last pass was not evaluateAround()
  int tool_link_ = 0;
  int first_tip_pair_ = 0;               ///< the tip's pairs are the last ones
  int argmin_ = -1;
  double kind_best_[4] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
};

}  // namespace surfctl
