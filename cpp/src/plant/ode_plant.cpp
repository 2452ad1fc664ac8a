#include "surfctl/plant/ode_plant.hpp"
#include "surfctl/model/format.hpp"
#include "surfctl/plant/gyroscopic_torque.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "plant/ode_plant_impl.hpp"
#include "plant/velocity_ratio.hpp"

namespace surfctl {

using namespace ode_detail;

void OdePlant::Impl::stepWorld() {
  if (opt.quick_step) {
    // ODE reorders QuickStep's constraints with a process-global RNG; give it this
    // plant's own seed so interleaved plants stay deterministic.
    dRandSetSeed(quick_seed);
    dWorldQuickStep(world, h);
    quick_seed = dRandGetSeed();
  } else {
    dWorldStep(world, h);
  }
}

void OdePlant::Impl::addGyroscopicTorques() {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Eigen::Matrix3d R = fromOde(dBodyGetRotation(bodies[b]));
    const Eigen::Matrix3d inertia_world = R * body_inertia[b] * R.transpose();
    const Eigen::Vector3d t = midpointGyroscopicTorque(inertia_world, vec(dBodyGetAngularVel(bodies[b])), h);
    dBodyAddTorque(bodies[b], t.x(), t.y(), t.z());
  }
}

void OdePlant::Impl::placeBodies(const Eigen::Ref<const Eigen::VectorXd>& qv, const Eigen::Ref<const Eigen::VectorXd>& qdv) {
  model.forwardKinematics(data, qv);
  dMatrix3 R;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const int link = body_link[b];
    const Eigen::Isometry3d& T = model.linkPose(data, link);
    const Eigen::Vector3d p = T * body_com[b];
    model.pointJacobian(data, link, body_com[b], J);
    const Eigen::Vector3d v = J * qdv;
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    const int before = model.links()[static_cast<std::size_t>(link)].joints_before;
    for (int j = 0; j < before; ++j) {
      if (model.joints()[static_cast<std::size_t>(j)].type != JointType::Prismatic) {
        w += model.jointAxisWorld(data, j) * qdv[j];
      }
    }
    toOde(T.linear(), R);
    dBodySetPosition(bodies[b], p.x(), p.y(), p.z());
    dBodySetRotation(bodies[b], R);
    dBodySetLinearVel(bodies[b], v.x(), v.y(), v.z());
    dBodySetAngularVel(bodies[b], w.x(), w.y(), w.z());
    dBodySetForce(bodies[b], 0.0, 0.0, 0.0);
    dBodySetTorque(bodies[b], 0.0, 0.0, 0.0);
  }
}

/// Read the joints back, unwrapping each angle against `reference`.
void OdePlant::Impl::readJoints(const Eigen::Ref<const Eigen::VectorXd>& reference) {
  for (int i = 0; i < n; ++i) {
    const dJointID j = joints[static_cast<std::size_t>(i)];
    if (prismatic[static_cast<std::size_t>(i)]) {
      q[i] = dJointGetSliderPosition(j);
      qd[i] = dJointGetSliderPositionRate(j);
    } else {
      q[i] = unwrap(dJointGetHingeAngle(j), reference[i]);
      qd[i] = dJointGetHingeAngleRate(j);
    }
  }
}

void OdePlant::Impl::setState(const Eigen::Ref<const Eigen::VectorXd>& qv, const Eigen::Ref<const Eigen::VectorXd>& qdv) {
  placeBodies(qv, qdv);
  readJoints(qv);
  non_finite = false;
  velocity_ratio.setZero();
  event_count = 0;
  const SurfaceDistance tip_d = tipDistance();
  sensor.reset(tip_d.gradient, tip_d.signed_distance - opt.tip_radius);
}

SurfaceDistance OdePlant::Impl::tipDistance() const {
  const Eigen::Vector3d c = vec(dGeomGetPosition(tip));
  if (!c.allFinite()) {
    SurfaceDistance d;
    d.signed_distance = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  return surface->distance(c);
}

void OdePlant::Impl::addEvent(PlantEventType type, int substep, int sphere, int other, double depth) {
  if (event_count >= static_cast<int>(events.size())) return;  // cannot happen: one per pair + 1
  PlantEvent& e = events[static_cast<std::size_t>(event_count++)];
  e.type = type;
  e.step = step_count;
  e.substep = substep;
  e.body_sphere = sphere;
  e.other = other;
  e.depth = depth;
  ++total_events;
}

void OdePlant::Impl::collidePair(std::size_t p, int substep, dContact& contact) {
  const CollisionPair& pair = pairs[p];
  if (pair.reach > 0.0) {
    // Self-collision pairs are ~2400 of the PA10's pairs and nearly all far apart:
    // a centre distance test is enough to skip them (the same test dCollide would make).
    const dReal* pa = dGeomGetPosition(pair.a);
    const dReal* pb = dGeomGetPosition(pair.b);
    const double dx = pa[0] - pb[0], dy = pa[1] - pb[1], dz = pa[2] - pb[2];
    if (dx * dx + dy * dy + dz * dz > pair.reach * pair.reach) return;
  }
  if (dCollide(pair.a, pair.b, 1, &contact.geom, sizeof(dContact)) < 1) return;
  contact.surface = dSurfaceParameters{};
  contact.surface.mode = dContactSoftERP | dContactSoftCFM;
  if (opt.friction > 0.0) contact.surface.mode |= dContactApprox1;
  contact.surface.mu = opt.friction;
  contact.surface.soft_erp = soft.erp;
  contact.surface.soft_cfm = soft.cfm;
  contact.fdir1[0] = contact.fdir1[1] = contact.fdir1[2] = contact.fdir1[3] = 0.0;
  const dJointID cj = dJointCreateContact(world, contact_group, &contact);
  dJointAttach(cj, dGeomGetBody(contact.geom.g1), dGeomGetBody(contact.geom.g2));
  if (pair.working) {
    dJointSetFeedback(cj, &feedback[p]);
    working_joint = cj;
    working_normal = vec(contact.geom.normal);  // into the tip: the outward surface normal
  } else if (!pair_touched[p]) {
    pair_touched[p] = 1;
    addEvent(pair.type, substep, pair.body_sphere, pair.other, contact.geom.depth);
  }
}

// Every pair in the fixed order of `pairs` (so contacts, and hence the LCP, and events
// come out in the same order), minus those the broad phase proves apart: it skips only
// pairs that dCollide or the centre distance test would reject too.
void OdePlant::Impl::collide(int substep) {
  working_joint = nullptr;
  dContact contact;
  for (std::size_t p = 0; p < n_tip_pairs; ++p) collidePair(p, substep, contact);

  broad_phase.update(body_views.data());
  broad_phase.forEachEnvironmentCandidate([&](std::size_t p) { collidePair(p, substep, contact); });
  broad_phase.forEachSelfCandidate([&](std::size_t p) { collidePair(p, substep, contact); });
}

void OdePlant::Impl::step(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  event_count = 0;
  velocity_ratio.setZero();
  std::fill(pair_touched.begin(), pair_touched.end(), 0);
  sensor.beginPeriod();
  const dBodyID tipb = bodies[static_cast<std::size_t>(tip_body)];
  if (non_finite) {
    // A state that is already NaN is not stepped again (ODE would only spread it);
    // it is reported every period until setState().
    addEvent(PlantEventType::NonFiniteState, 0, -1, -1, 0.0);
  }

  for (int s = 0; s < opt.substeps && !non_finite; ++s) {
    tau_sub = tau - opt.joint_damping * qd;
    for (int i = 0; i < n; ++i) {
      if (prismatic[static_cast<std::size_t>(i)]) {
        dJointAddSliderForce(joints[static_cast<std::size_t>(i)], tau_sub[i]);
      } else {
        dJointAddHingeTorque(joints[static_cast<std::size_t>(i)], tau_sub[i]);
      }
    }
    if (opt.gyroscopic == GyroscopicTerm::Midpoint) addGyroscopicTorques();
    collide(s);
    // Where the contact acts, before the step moves the bodies: the tool point (for
    // the wrench's torque) and the tip body's COM (where ODE reports the torque).
    const Eigen::Vector3d tip_point = vec(dGeomGetPosition(tip));
    const Eigen::Vector3d tip_com = vec(dBodyGetPosition(tipb));
    stepWorld();
    if (working_joint != nullptr) {
      const dJointFeedback& fb = feedback[0];
      const Eigen::Vector3d f_tip = vec(fb.f1);  // on the tip body (body1)
      const Eigen::Vector3d t_tip_com = vec(fb.t1);
      // Torque on the tip about the tool point: τ_P = τ_COM + (COM − P) × f.
      const Eigen::Vector3d t_tip = t_tip_com + (tip_com - tip_point).cross(f_tip);
      sensor.addContactSubstep(f_tip, t_tip, working_normal);
    }
    dJointGroupEmpty(contact_group);
    readJoints(q);
    detail::raiseVelocityRatios(qd, velocity_limit, velocity_ratio);
    if (!q.allFinite() || !qd.allFinite()) {
      non_finite = true;
      addEvent(PlantEventType::NonFiniteState, s, -1, -1, 0.0);
    }
  }

  sensor.endPeriod(tipDistance().signed_distance - opt.tip_radius);

  ++step_count;
  time = step_count * opt.period;
}

void OdePlant::Impl::checkTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  if (tau.size() != n) {
    throw std::invalid_argument(std::string(kOwner) + ": tau has " + std::to_string(tau.size()) + " entries, expected " +
                                std::to_string(n) + " (one per joint)");
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(tau[i])) {
      throw std::invalid_argument(std::string(kOwner) + ": tau[" + std::to_string(i) + "] = " + num(tau[i]) +
                                  ", expected a finite value");
    }
  }
}

// ---------------------------------------------------------------------- OdePlant

OdePlant::OdePlant(const RobotModel& model, const Surface& surface, const OdePlantOptions& options,
                   const std::vector<BodySphere>& body_spheres, const std::vector<EllipsoidObstacle>& obstacles)
    : OdePlant(std::make_shared<const RobotModel>(model), surface, options, body_spheres, obstacles) {}

OdePlant::OdePlant(std::shared_ptr<const RobotModel> model, const Surface& surface, const OdePlantOptions& options,
                   const std::vector<BodySphere>& body_spheres, const std::vector<EllipsoidObstacle>& obstacles) {
  Impl::validateOptions(options);
  auto impl = std::make_unique<Impl>(std::move(model), surface, options, body_spheres, obstacles);
  impl->validateModelAndSpheres();
  impl->build();
  impl_ = std::move(impl);
}

OdePlant::~OdePlant() = default;
OdePlant::OdePlant(OdePlant&&) noexcept = default;
OdePlant& OdePlant::operator=(OdePlant&&) noexcept = default;

int OdePlant::dof() const { return impl_->n; }
const OdePlantOptions& OdePlant::options() const { return impl_->opt; }
double OdePlant::period() const { return impl_->opt.period; }
int OdePlant::substeps() const { return impl_->opt.substeps; }
double OdePlant::substepSize() const { return impl_->h; }
const std::vector<BodySphere>& OdePlant::bodySpheres() const { return impl_->spheres; }
int OdePlant::obstacleCount() const { return static_cast<int>(impl_->obstacles.size()); }

void OdePlant::setState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  impl_->model.checkConfiguration(q, "q");
  impl_->model.checkConfiguration(qd, "qd");
  impl_->setState(q, qd);
}
void OdePlant::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  setState(q, qd);
}
const Eigen::VectorXd& OdePlant::maxVelocityRatios() const { return impl_->velocity_ratio; }
const Eigen::VectorXd& OdePlant::q() const { return impl_->q; }
const Eigen::VectorXd& OdePlant::qd() const { return impl_->qd; }
double OdePlant::time() const { return impl_->time; }
int OdePlant::stepCount() const { return impl_->step_count; }

void OdePlant::step(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  impl_->checkTorque(tau);
  impl_->step(tau);
}

const ForceSensorReading& OdePlant::forceSensor() const { return impl_->sensor.reading(); }
Eigen::Matrix<double, 6, 1> OdePlant::contactWrench() const {
  Eigen::Matrix<double, 6, 1> w;
  w << impl_->sensor.reading().force, impl_->sensor.reading().torque;
  return w;
}

const PlantEvent* OdePlant::events() const { return impl_->events.data(); }
int OdePlant::eventCount() const { return impl_->event_count; }
const PlantEvent& OdePlant::event(int i) const {
  if (i < 0 || i >= impl_->event_count) {
    throw std::out_of_range("OdePlant::event: index " + std::to_string(i) + " outside [0, " +
                            std::to_string(impl_->event_count) + ")");
  }
  return impl_->events[static_cast<std::size_t>(i)];
}
long long OdePlant::totalEventCount() const { return impl_->total_events; }
int OdePlant::eventCapacity() const { return static_cast<int>(impl_->events.size()); }
int OdePlant::builtInSelfPairCount() const { return impl_->built_in_self_pairs; }

int OdePlant::bodyCount() const { return static_cast<int>(impl_->bodies.size()); }
int OdePlant::bodyLink(int body) const { return impl_->body_link.at(static_cast<std::size_t>(body)); }
const Eigen::Vector3d& OdePlant::bodyCom(int body) const { return impl_->body_com.at(static_cast<std::size_t>(body)); }
double OdePlant::bodyMass(int body) const { return impl_->body_mass.at(static_cast<std::size_t>(body)); }
const Eigen::Matrix3d& OdePlant::bodyInertia(int body) const {
  return impl_->body_inertia.at(static_cast<std::size_t>(body));
}
Eigen::Isometry3d OdePlant::bodyPose(int body) const {
  const dBodyID b = impl_->bodies.at(static_cast<std::size_t>(body));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = fromOde(dBodyGetRotation(b));
  T.translation() = vec(dBodyGetPosition(b));
  return T;
}
Eigen::Vector3d OdePlant::bodyLinearVelocity(int body) const {
  return vec(dBodyGetLinearVel(impl_->bodies.at(static_cast<std::size_t>(body))));
}
Eigen::Vector3d OdePlant::bodyAngularVelocity(int body) const {
  return vec(dBodyGetAngularVel(impl_->bodies.at(static_cast<std::size_t>(body))));
}
Eigen::Vector3d OdePlant::tipPosition() const { return vec(dGeomGetPosition(impl_->tip)); }
double OdePlant::tipRadius() const { return impl_->opt.tip_radius; }

double OdePlant::kineticEnergy() const {
  double e = 0.0;
  for (int b = 0; b < bodyCount(); ++b) {
    const Eigen::Matrix3d R = bodyPose(b).linear();
    const Eigen::Vector3d v = bodyLinearVelocity(b), w = bodyAngularVelocity(b);
    const Eigen::Vector3d w_body = R.transpose() * w;
    e += 0.5 * bodyMass(b) * v.squaredNorm() + 0.5 * w_body.dot(bodyInertia(b) * w_body);
  }
  return e;
}

double OdePlant::potentialEnergy() const {
  double e = 0.0;
  const Eigen::Vector3d& g = impl_->model.gravity();
  for (int b = 0; b < bodyCount(); ++b) e -= bodyMass(b) * g.dot(bodyPose(b).translation());
  return e;
}

}  // namespace surfctl
