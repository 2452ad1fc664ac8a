#include "test_support.hpp"

#include "surfctl/scenario/paper_scenario.hpp"

namespace surfctl::test {

std::string dataPath(const std::string& file) { return std::string(SURFCTL_DATA_DIR) + "/" + file; }

RobotModel pa10(const Eigen::Vector3d& tool_offset) {
  return RobotModel::fromUrdfFile(dataPath("pa10.urdf"), "base_link", "tool_link", tool_offset);
}

Eigen::Isometry3d toolPoseAt(const RobotModel& model, const Eigen::VectorXd& q) {
  RobotData data(model);
  model.forwardKinematics(data, q);
  return model.toolPose(data);
}

std::string buildError(const ScenarioSpec& spec) {
  try {
    buildScenario(spec);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

const ScenarioSpec& paperSpec() {
  static const ScenarioSpec spec = paperScenarioSpec();
  return spec;
}

ScenarioSpec paperSpecWithALoopAtTheTarget() {
  ScenarioSpec spec = paperSpec();
  spec.task.path.start_at_target = true;
  spec.task.path.center_s1s2.reset();
  spec.task.path.radii_s1s2 = Eigen::Vector2d(0.25, 0.15);
  spec.task.path.start_angle = 0.0;
  spec.task.path.time_scaling = "uniform";
  return spec;
}

Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng, double margin) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const double lo = model.positionLower()[i], hi = model.positionUpper()[i];
    const double span = hi - lo;
    q[i] = lo + span * (margin + (1.0 - 2.0 * margin) * unit(rng));
  }
  return q;
}

Eigen::MatrixXd centralDifference(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                  const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (int j = 0; j < x.size(); ++j) {
    xp[j] = x[j] + h;
    xm[j] = x[j] - h;
    J.col(j) = (f(xp) - f(xm)) / (2.0 * h);
    xp[j] = x[j];
    xm[j] = x[j];
  }
  return J;
}

}  // namespace surfctl::test
