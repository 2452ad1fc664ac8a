// midpointGyroscopicTorque: the midpoint rule for −ω × Iω (docs/plant.md §1). Oracles:
// the defining equation itself, the continuous torque as h → 0, exact conservation of the
// kinetic energy by one update, and a free rigid body in ODE spinning about its unstable
// intermediate axis (the tumbling that ends up flipping the body), whose energy and
// angular momentum the exact motion keeps — ODE's own implicit term loses energy.
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "surfctl/plant/gyroscopic_torque.hpp"

namespace surfctl {
namespace {

Eigen::Matrix3d randomInertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> moment(0.01, 2.0), angle(-M_PI, M_PI);
  const Eigen::Vector3d axis = Eigen::Vector3d(angle(rng), angle(rng), angle(rng)).normalized();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle(rng), axis).toRotationMatrix();
  const double a = moment(rng), b = moment(rng);
  const double c = std::abs(a - b) + moment(rng) * (a + b - std::abs(a - b));  // triangle inequality
  return R * Eigen::Vector3d(a, b, c).asDiagonal() * R.transpose();
}

Eigen::Vector3d updated(const Eigen::Matrix3d& I, const Eigen::Vector3d& w, double h) {
  return w + h * I.inverse() * midpointGyroscopicTorque(I, w, h);
}

TEST(GyroscopicTorque, SolvesTheMidpointRuleAndKeepsTheEnergy) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> rate(-20.0, 20.0), step(1e-4, 1e-2);
  double worst_residual = 0.0, worst_energy = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Matrix3d I = randomInertia(rng);
    const Eigen::Vector3d w(rate(rng), rate(rng), rate(rng));
    const double h = step(rng);
    const Eigen::Vector3d w1 = updated(I, w, h);
    const Eigen::Vector3d residual = I * (w1 - w) / h + (0.5 * (w + w1)).cross(I * w);
    worst_residual = std::max(worst_residual, residual.norm() / (I * w).norm() / w.norm());
    const double e0 = w.dot(I * w), e1 = w1.dot(I * w1);
    worst_energy = std::max(worst_energy, std::abs(e1 - e0) / e0);
  }
  EXPECT_LT(worst_residual, 1e-12);
  EXPECT_LT(worst_energy, 1e-12);
}

TEST(GyroscopicTorque, TendsToMinusOmegaCrossIOmega) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> rate(-5.0, 5.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d I = randomInertia(rng);
    const Eigen::Vector3d w(rate(rng), rate(rng), rate(rng));
    const Eigen::Vector3d exact = -w.cross(I * w);
    const double err_coarse = (midpointGyroscopicTorque(I, w, 1e-3) - exact).norm();
    const double err_fine = (midpointGyroscopicTorque(I, w, 1e-5) - exact).norm();
    EXPECT_LT(err_fine, 1e-3 * exact.norm() + 1e-12);
    EXPECT_LT(err_fine, 0.02 * err_coarse + 1e-12);  // the error is O(h)
  }
}

// A free box-like body in ODE, gravity off, spinning mostly about its intermediate axis:
// the exact motion keeps KE and the world angular momentum L. Over 4 s of 2.5 ms steps (the
// plant's coarsest step) the plant's torque (ODE's gyroscopic mode off) keeps KE to round-off
// (measured 1e-14) where ODE's implicit term loses 6.5 %; L drifts by ~3 % with either (ODE's
// first-order rotation update, not the torque).
struct Drift {
  double energy = 0.0, momentum = 0.0;
};

Drift spin(bool midpoint) {
  dInitODE2(0);
  const dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0.0, 0.0, 0.0);
  const dBodyID body = dBodyCreate(world);
  dMass m;
  dMassSetParameters(&m, 1.0, 0.0, 0.0, 0.0, 0.02, 0.05, 0.08, 0.0, 0.0, 0.0);
  dBodySetMass(body, &m);
  dBodySetGyroscopicMode(body, midpoint ? 0 : 1);
  dBodySetAngularVel(body, 0.05, 6.0, 0.05);
  const Eigen::Matrix3d I_body = Eigen::Vector3d(0.02, 0.05, 0.08).asDiagonal();
  auto state = [&](double& ke, Eigen::Vector3d& L) {
    const dReal* r = dBodyGetRotation(body);
    Eigen::Matrix3d R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = r[4 * i + j];
    const dReal* a = dBodyGetAngularVel(body);
    const Eigen::Vector3d w(a[0], a[1], a[2]);
    const Eigen::Matrix3d I = R * I_body * R.transpose();
    L = I * w;
    ke = 0.5 * w.dot(L);
  };
  double ke0 = 0.0, ke = 0.0;
  Eigen::Vector3d L0, L;
  state(ke0, L0);
  Drift drift;
  const double h = 0.0025;
  for (int k = 0; k < 1600; ++k) {
    if (midpoint) {
      const dReal* r = dBodyGetRotation(body);
      Eigen::Matrix3d R;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R(i, j) = r[4 * i + j];
      const dReal* a = dBodyGetAngularVel(body);
      const Eigen::Vector3d t = midpointGyroscopicTorque(R * I_body * R.transpose(), Eigen::Vector3d(a[0], a[1], a[2]), h);
      dBodyAddTorque(body, t.x(), t.y(), t.z());
    }
    dWorldStep(world, h);
    state(ke, L);
    drift.energy = std::max(drift.energy, std::abs(ke - ke0) / ke0);
    drift.momentum = std::max(drift.momentum, (L - L0).norm() / L0.norm());
  }
  dWorldDestroy(world);
  return drift;
}

TEST(GyroscopicTorque, FreeBodyInOdeKeepsEnergyAndMomentum) {
  const Drift ours = spin(true), ode_implicit = spin(false);
  std::printf("[measured] free tumbling body, 1600 x 2.5 ms: midpoint KE %.3g L %.3g; ODE implicit KE %.3g L %.3g\n",
              ours.energy, ours.momentum, ode_implicit.energy, ode_implicit.momentum);
  EXPECT_LT(ours.energy, 0.02);
  EXPECT_LT(ours.momentum, 0.05);
  EXPECT_GT(ode_implicit.energy, 3.0 * ours.energy);  // the difference the option is for
}

}  // namespace
}  // namespace surfctl
