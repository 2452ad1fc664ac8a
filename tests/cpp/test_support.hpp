#pragma once
// Shared helpers for the C++ tests: the packaged PA10 model, seeded random
// configurations, and central finite differences.
#include <Eigen/Core>
#include <functional>
#include <random>
#include <string>

#include "surfctl/model/robot_model.hpp"
#include "surfctl/scenario/scenario_spec.hpp"

namespace surfctl::test {

/// Path of a file in python/surfctl/data (the package's data directory).
std::string dataPath(const std::string& file);

/// The packaged PA10-7C, chain base_link → tool_link, with the given tool offset.
RobotModel pa10(const Eigen::Vector3d& tool_offset = Eigen::Vector3d(0.0, 0.0, 0.1));

/// The tool pose at q, through a RobotData of its own (allocates: for tests).
Eigen::Isometry3d toolPoseAt(const RobotModel& model, const Eigen::VectorXd& q);

/// The paper's scenario as read from paper.toml (read once): fixtures derive from it
/// instead of repeating its numbers.
const ScenarioSpec& paperSpec();

/// paperSpec() with a loop started at the target (start_at_target, start_angle 0), without the
/// lead-in the paper's own start 0.19 m away needs (docs/navigation.md §4.1): the ellipse of
/// radii (0.25, 0.15) rad to the left of the target with the uniform time scaling, whose lifting
/// docs/scenario.md §4 measures (the paper's own loop passes O1 and needs the rate-aware scaling).
ScenarioSpec paperSpecWithALoopAtTheTarget();

/// The message of the ScenarioError that buildScenario(spec) throws; "" when it builds.
std::string buildError(const ScenarioSpec& spec);

/// A configuration drawn uniformly inside the joint limits shrunk by `margin` (fraction of the range).
Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng, double margin = 0.05);

/// Central difference of a vector function f: R^n → R^m, column j = (f(x+h e_j) − f(x−h e_j)) / 2h.
Eigen::MatrixXd centralDifference(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                  const Eigen::VectorXd& x, double h = 1e-6);

}  // namespace surfctl::test
