// The Model / Data split: a const RobotModel serves several RobotData independently, the
// results are those of the single-object model this split replaced, the queries allocate
// nothing, and data built before the model changed is detected as stale.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "alloc_counter.hpp"
#include "surfctl/model/robot_data.hpp"
#include "surfctl/model/robot_model.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

RobotModel placedPa10() {
  RobotModel m = test::pa10(Eigen::Vector3d(0.0, 0.0, 0.1));
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(0.0, -0.8, -0.5));
  base.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  m.setBasePlacement(base);
  return m;
}

struct State {
  Eigen::VectorXd q = Eigen::VectorXd(7), qd = Eigen::VectorXd(7), qdd = Eigen::VectorXd(7);
  State() {
    q << 0.3, -0.7, 0.5, 1.1, -0.4, 0.8, 0.2;
    qd << 0.1, -0.2, 0.3, -0.1, 0.2, 0.05, -0.3;
    qdd << 0.5, 0.4, -0.3, 0.2, -0.1, 0.6, 0.7;
  }
};

// Everything one data gives at a state.
struct Results {
  Eigen::Vector3d tool;
  Eigen::MatrixXd J = Eigen::MatrixXd(6, 7), J3 = Eigen::MatrixXd(3, 7), M = Eigen::MatrixXd(7, 7);
  Eigen::VectorXd g = Eigen::VectorXd(7), c = Eigen::VectorXd(7), tau = Eigen::VectorXd(7);
  std::vector<Eigen::Matrix4d> links;
};

Results evaluate(const RobotModel& model, RobotData& data, const State& s) {
  Results r;
  model.forwardKinematics(data, s.q);
  r.tool = model.toolPoint(data);
  model.toolJacobian(data, r.J);
  model.pointJacobian(data, 4, Eigen::Vector3d(0.01, 0.02, 0.1), r.J3);
  for (int k = 0; k < static_cast<int>(model.links().size()); ++k) r.links.push_back(model.linkPose(data, k).matrix());
  model.massMatrix(data, s.q, r.M);
  model.gravityTorque(data, s.q, r.g);
  model.coriolis(data, s.q, s.qd, r.c);
  model.inverseDynamics(data, s.q, s.qd, s.qdd, r.tau);
  return r;
}

void expectIdentical(const Results& a, const Results& b) {
  EXPECT_EQ(a.tool, b.tool);
  EXPECT_EQ(a.J, b.J);
  EXPECT_EQ(a.J3, b.J3);
  EXPECT_EQ(a.M, b.M);
  EXPECT_EQ(a.g, b.g);
  EXPECT_EQ(a.c, b.c);
  EXPECT_EQ(a.tau, b.tau);
  ASSERT_EQ(a.links.size(), b.links.size());
  for (std::size_t k = 0; k < a.links.size(); ++k) EXPECT_EQ(a.links[k], b.links[k]) << "link " << k;
}

TEST(RobotData, TwoDataOnOneConstModelAreIndependent) {
  const RobotModel model = placedPa10();
  RobotData a(model), b(model);
  const State s;
  State other;
  other.q = Eigen::VectorXd::Constant(7, -0.4);
  const Results alone = evaluate(model, a, s);
  // b at another state in between: a's kinematics stay where a left them.
  model.forwardKinematics(a, s.q);
  model.forwardKinematics(b, other.q);
  EXPECT_EQ(model.toolPoint(a), alone.tool);
  EXPECT_NE(model.toolPoint(b), alone.tool);
  Eigen::MatrixXd J(6, 7);
  model.toolJacobian(a, J);
  EXPECT_EQ(J, alone.J);
  // Interleaved calls give each data exactly what it gives alone.
  const Results rb = evaluate(model, b, s);
  const Results ra = evaluate(model, a, s);
  expectIdentical(ra, alone);
  expectIdentical(rb, alone);
  // A copy is a third, independent workspace with the same results.
  RobotData c(a);
  model.forwardKinematics(a, other.q);
  EXPECT_EQ(model.toolPoint(c), alone.tool);
  expectIdentical(evaluate(model, c, s), alone);
}

TEST(RobotData, ResultsMatchTheSingleObjectModel) {
  // Reference values (%a) of the single-object RobotModel (workspace inside the model)
  // for the same model and state: the split must not change a bit of them.
  const RobotModel model = placedPa10();
  RobotData data(model);
  const Results r = evaluate(model, data, State());
  EXPECT_DOUBLE_EQ(r.tool.x(), -0x1.ed50b8e968fcbp-4);
  EXPECT_DOUBLE_EQ(r.tool.y(), -0x1.295941a45a7c6p-1);
  EXPECT_DOUBLE_EQ(r.tool.z(), 0x1.4ffc77617cc9ep-1);
  EXPECT_DOUBLE_EQ(r.J(0, 0), -0x1.c1015fd4fc75p-3);
  EXPECT_DOUBLE_EQ(r.J(2, 3), -0x1.77e95ce32b0dap-2);
  EXPECT_DOUBLE_EQ(r.J(5, 6), 0x1.97a3c3231a362p-2);
  // M is no longer KDL's JntToMass but the composite-rigid-body algorithm: the same values to
  // rounding (model/test_composite_rigid_body.cpp), not to the bit.
  EXPECT_NEAR(r.M(0, 0), 0x1.0fc77ded67296p+0, 1e-14);
  EXPECT_NEAR(r.M(1, 3), 0x1.397f328e23d8p+0, 1e-14);
  EXPECT_DOUBLE_EQ(r.g(1), 0x1.febb05918f68fp+4);
  EXPECT_DOUBLE_EQ(r.g(3), -0x1.1dde2a04fae98p+3);
  // τ is no longer KDL's RNE but ours (model/test_recursive_newton_euler.cpp): to rounding.
  EXPECT_NEAR(r.tau(0), 0x1.4b573e00d6229p-2, 1e-13);
  EXPECT_NEAR(r.tau(1), 0x1.0cc52302a9ac6p+5, 1e-13);
  EXPECT_NEAR(r.tau(5), 0x1.0490c87be2ca3p-2, 1e-13);
}

TEST(RobotData, QueriesOnSeveralDataAllocateNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP() << "allocation counting disabled under sanitizers";
  const RobotModel model = placedPa10();
  RobotData a(model), b(model);
  const State s;
  Eigen::MatrixXd J(6, 7), J3(3, 7), M(7, 7);
  Eigen::VectorXd g(7), tau(7);
  Eigen::Vector3d sink = Eigen::Vector3d::Zero();
  test::AllocationCounter counter;
  for (int k = 0; k < 3; ++k) {
    for (RobotData* d : {&a, &b}) {
      model.forwardKinematics(*d, s.q);
      sink += model.toolPoint(*d) + model.toolPose(*d).translation() + model.pointPosition(*d, 3, sink);
      model.toolJacobian(*d, J);
      model.pointJacobian(*d, 5, Eigen::Vector3d::UnitZ(), J3);
      model.massMatrix(*d, s.q, M);
      model.gravityTorque(*d, s.q, g);
      model.inverseDynamics(*d, s.q, s.qd, s.qdd, tau);
      sink.x() += static_cast<double>(d->isFor(model)) + static_cast<double>(d->hasKinematicsAt(s.q));
    }
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(sink.allFinite());
}

TEST(RobotData, KnowsTheConfigurationOfItsKinematics) {
  // A caller skips a second forward kinematics only when the q is bit for bit the one the
  // kinematics were computed at; dynamics queries leave the kinematics (and so this) alone.
  const RobotModel model = placedPa10();
  RobotData d(model);
  const State s;
  EXPECT_FALSE(d.hasKinematicsAt(s.q));  // nothing computed yet
  model.forwardKinematics(d, s.q);
  EXPECT_TRUE(d.hasKinematicsAt(s.q));
  Eigen::VectorXd other = s.q;
  other[6] = std::nextafter(other[6], 1.0);
  EXPECT_FALSE(d.hasKinematicsAt(other));
  Eigen::VectorXd M(7);
  Eigen::MatrixXd Mm(7, 7);
  model.massMatrix(d, other, Mm);
  model.inverseDynamics(d, other, s.qd, s.qdd, M);
  EXPECT_TRUE(d.hasKinematicsAt(s.q));
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(7), minus_zero = zero;
  minus_zero[2] = -0.0;
  model.forwardKinematics(d, zero);
  EXPECT_TRUE(d.hasKinematicsAt(zero));
  EXPECT_FALSE(d.hasKinematicsAt(minus_zero));  // equal as numbers, not as bits
  Eigen::VectorXd nan = zero;
  nan[0] = std::nan("");
  model.forwardKinematics(d, nan);
  EXPECT_FALSE(d.hasKinematicsAt(nan));
  EXPECT_FALSE(d.hasKinematicsAt(Eigen::VectorXd::Zero(6)));  // another size
  RobotData copy(d);
  model.forwardKinematics(d, s.q);
  EXPECT_TRUE(d.hasKinematicsAt(s.q));
  EXPECT_FALSE(copy.hasKinematicsAt(s.q));  // the copy keeps its own
}

template <typename F>
std::string logicErrorOf(F&& f) {
  try {
    f();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "(no std::logic_error thrown)";
}

TEST(RobotData, StaleDataIsDetected) {
  RobotModel model = placedPa10();
  RobotData data(model);
  EXPECT_TRUE(data.isFor(model));
  EXPECT_NO_THROW(model.checkData(data));
  const auto before = model.revision();

  // Every setter makes the data built before stale: its solvers hold the old gravity,
  // placement or inertias.
  model.setGravity(Eigen::Vector3d(0.0, 0.0, -9.80665));
  EXPECT_NE(model.revision(), before);
  EXPECT_FALSE(data.isFor(model));
  const std::string msg = logicErrorOf([&] { model.checkData(data, "test"); });
  EXPECT_NE(msg.find("test: the RobotData was built for another RobotModel"), std::string::npos) << msg;
  data = RobotData(model);
  EXPECT_TRUE(data.isFor(model));

  const auto setters = std::vector<std::function<void(RobotModel&)>>{
      [](RobotModel& m) { m.setBasePlacement(Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.0, 0.0))); },
      [](RobotModel& m) { m.scaleMasses(1.2); },
      [](RobotModel& m) { m.setToolOffset(Eigen::Vector3d(0.0, 0.0, 0.2)); },
      [](RobotModel& m) { m.setVelocityLimits(m.velocityLimit() * 0.5); },
      [](RobotModel& m) { m.setPositionLimits(m.positionLower() * 0.5, m.positionUpper() * 0.5); },
  };
  for (std::size_t i = 0; i < setters.size(); ++i) {
    RobotData fresh(model);
    setters[i](model);
    EXPECT_FALSE(fresh.isFor(model)) << "setter " << i;
    EXPECT_THROW(model.checkData(fresh), std::logic_error) << "setter " << i;
  }

  // Data of another model, even an equal copy, is not this model's.
  const RobotModel copy = model;
  RobotData mine(model);
  EXPECT_FALSE(mine.isFor(copy));
  EXPECT_THROW(copy.checkData(mine), std::logic_error);
  // A moved model keeps its identity (its data stays valid).
  RobotModel moved = std::move(model);
  EXPECT_TRUE(mine.isFor(moved));
}

TEST(RobotData, StaleDataIsRejectedWhereComponentsAreSetUp) {
  // A component shares the model; changing the model behind its back is caught at reset.
  auto model = std::make_shared<RobotModel>(placedPa10());
  RobotData data(*model);
  model->setGravity(Eigen::Vector3d::Zero());
  EXPECT_THROW(model->checkData(data, "SurfaceTaskController::reset"), std::logic_error);
  EXPECT_THROW(requireModel(nullptr, "test"), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
