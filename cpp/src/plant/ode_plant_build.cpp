// OdePlant::Impl's construction: validation, the bodies' mass properties, the ODE
// world (bodies, joints, geoms), the collision pair list and its broad phase.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "plant/ode_plant_impl.hpp"
#include "plant/ode_surface_geom.hpp"

namespace surfctl {

using namespace ode_detail;

void OdePlant::Impl::validateOptions(const OdePlantOptions& o) {
  detail::requirePositive(kOwner, "stiffness", o.stiffness);
  detail::requireNonNegative(kOwner, "damping", o.damping);
  detail::requirePositive(kOwner, "tip_radius", o.tip_radius);
  detail::requirePositive(kOwner, "period", o.period);
  if (o.substeps < 1) {
    throw std::invalid_argument(std::string(kOwner) + ": substeps = " + std::to_string(o.substeps) +
                                ", expected an integer >= 1");
  }
  detail::requireNonNegative(kOwner, "friction", o.friction);
  if (o.quick_step_iterations < 1) {
    throw std::invalid_argument(std::string(kOwner) + ": quick_step_iterations = " +
                                std::to_string(o.quick_step_iterations) + ", expected an integer >= 1");
  }
  detail::requireNonNegative(kOwner, "joint_damping", o.joint_damping);
  if (!std::isfinite(o.joint_erp) || !(o.joint_erp > 0.0) || !(o.joint_erp <= 1.0)) {
    throw std::invalid_argument(std::string(kOwner) + ": joint_erp = " + num(o.joint_erp) + ", expected a value in (0, 1]");
  }
  detail::requireNonNegative(kOwner, "force_filter_cutoff", o.force_filter_cutoff);
  // The spring must be representable at the sub-step too (h = period/substeps > 0).
  softContactFromSpringDamper(o.stiffness, o.damping, o.period / o.substeps);
}

void OdePlant::Impl::validateModelAndSpheres() const {
  if (!model.hasDynamics()) {
    // The model's own message names the link without an <inertial>.
    try {
      Eigen::VectorXd z = Eigen::VectorXd::Zero(model.dof()), g(model.dof());
      RobotData scratch(model);
      model.gravityTorque(scratch, z, g);
    } catch (const std::logic_error& e) {
      throw std::invalid_argument(std::string(kOwner) + ": model: " + e.what());
    }
  }
  if (model.dof() < 1) throw std::invalid_argument(std::string(kOwner) + ": model has no actuated joint");
  const int nlinks = static_cast<int>(model.links().size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const BodySphere& s = spheres[i];
    const std::string field = "body_spheres[" + std::to_string(i) + "]" + (s.name.empty() ? "" : " ('" + s.name + "')");
    if (s.link < 0 || s.link >= nlinks) {
      throw std::invalid_argument(std::string(kOwner) + ": " + field + ".link = " + std::to_string(s.link) +
                                  ", expected a link index in [0, " + std::to_string(nlinks - 1) + "]");
    }
    detail::requireFinite(kOwner, (field + ".center").c_str(), s.center);
    detail::requirePositive(kOwner, (field + ".radius").c_str(), s.radius);
  }
}

// Self-collision pairs that overlap by construction of the sphere covering, not by a
// motion of the arm: those overlapping in the zero pose, and those overlapping in every
// one of 256 random configurations within the limits (fixed seed). This is the rule of
// MoveIt's setup assistant ("default" and "always" collisions). Without it, the
// covering spheres of bodies two apart at the PA10's compact wrist touch in every
// sub-step and push the links apart with contact forces no real arm has (docs/plant.md §4).
std::vector<char> OdePlant::Impl::builtInOverlaps(const std::vector<int>& sphere_body) {
  const std::size_t ns = spheres.size();
  std::vector<char> always(ns * ns, 1), at_zero(ns * ns, 0);
  std::vector<Eigen::Vector3d> c(ns);
  auto centres = [&]() {
    for (std::size_t i = 0; i < ns; ++i) c[i] = model.linkPose(data, spheres[i].link) * spheres[i].center;
  };
  auto overlap = [&](std::size_t i, std::size_t k) {
    return (c[i] - c[k]).norm() < spheres[i].radius + spheres[k].radius;
  };
  model.forwardKinematics(data, Eigen::VectorXd::Zero(n));
  centres();
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t k = i + 1; k < ns; ++k) at_zero[i * ns + k] = overlap(i, k) ? 1 : 0;
  std::mt19937 rng(20261212u);
  Eigen::VectorXd q(n);
  for (int sample = 0; sample < 256; ++sample) {
    for (int j = 0; j < n; ++j) {
      double lo = model.positionLower()[j], hi = model.positionUpper()[j];
      if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -M_PI, hi = M_PI;
      q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    model.forwardKinematics(data, q);
    centres();
    for (std::size_t i = 0; i < ns; ++i)
      for (std::size_t k = i + 1; k < ns; ++k)
        if (always[i * ns + k] && !overlap(i, k)) always[i * ns + k] = 0;
  }
  model.forwardKinematics(data, Eigen::VectorXd::Zero(n));  // the build pose, which the rest of build() reads
  std::vector<char> out(ns * ns, 0);
  built_in_self_pairs = 0;
  for (std::size_t i = 0; i < ns; ++i) {
    for (std::size_t k = i + 1; k < ns; ++k) {
      const int bi = sphere_body[i], bk = sphere_body[k];
      if ((bi < 0 && bk < 0) || std::abs(bi - bk) <= 1) continue;
      if (at_zero[i * ns + k] || always[i * ns + k]) {
        out[i * ns + k] = 1;
        ++built_in_self_pairs;
      }
    }
  }
  return out;
}

void OdePlant::Impl::build() {
  n = model.dof();
  h = opt.period / opt.substeps;
  soft = softContactFromSpringDamper(opt.stiffness, opt.damping, h);

  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  model.forwardKinematics(data, zero);
  groupLinksIntoBodies();
  computeMassProperties();
  // ODE objects. Validation is over; from here on only ODE can fail.
  createWorld();
  createBodies();
  createJoints();
  const std::vector<int> sphere_body = createGeoms();
  buildPairs(sphere_body);
  buildBroadPhase(sphere_body);
  feedback.assign(pairs.size(), dJointFeedback{});
  pair_touched.assign(pairs.size(), 0);
  events.assign(pairs.size() + 1, PlantEvent{});

  q = Eigen::VectorXd::Zero(n);
  qd = Eigen::VectorXd::Zero(n);
  tau_sub = Eigen::VectorXd::Zero(n);
  J = Eigen::MatrixXd::Zero(3, n);
  velocity_ratio = Eigen::VectorXd::Zero(n);
  velocity_limit = model.velocityLimit();
  sensor.configure(opt.substeps, opt.period, opt.force_filter_cutoff);
  quick_seed = 0x5eed5eedul ^ static_cast<unsigned long>(opt.noise_seed);
  warmUp();
  setState(zero, zero);
}

// Each moving link starts a body; fixed links join the body before them.
void OdePlant::Impl::groupLinksIntoBodies() {
  const auto& links = model.links();
  const int nlinks = static_cast<int>(links.size());
  link_body.assign(static_cast<std::size_t>(nlinks), -1);
  link_in_body_link.assign(static_cast<std::size_t>(nlinks), Eigen::Isometry3d::Identity());
  int current = -1;
  for (int k = 0; k < nlinks; ++k) {
    if (links[static_cast<std::size_t>(k)].joint_index >= 0) {
      current = static_cast<int>(body_link.size());
      body_link.push_back(k);
    }
    link_body[static_cast<std::size_t>(k)] = current;
    if (current >= 0) {
      const Eigen::Isometry3d& owner = model.linkPose(data, body_link[static_cast<std::size_t>(current)]);
      link_in_body_link[static_cast<std::size_t>(k)] = owner.inverse() * model.linkPose(data, k);
    }
  }
}

// Mass, COM and inertia of each body in its moving link's frame, fixed children merged
// with the parallel-axis theorem. Each link contributes its body_inertial, which already holds
// the links off the chain it carries (the controller's KDL segments hold the same).
void OdePlant::Impl::computeMassProperties() {
  const auto& links = model.links();
  const int nlinks = static_cast<int>(links.size());
  const std::size_t nb = body_link.size();
  body_com.assign(nb, Eigen::Vector3d::Zero());
  body_mass.assign(nb, 0.0);
  body_inertia.assign(nb, Eigen::Matrix3d::Zero());
  for (std::size_t b = 0; b < nb; ++b) {
    double m = 0.0;
    Eigen::Vector3d mc = Eigen::Vector3d::Zero();
    for (int k = 0; k < nlinks; ++k) {
      const LinkInfo& L = links[static_cast<std::size_t>(k)];
      if (link_body[static_cast<std::size_t>(k)] != static_cast<int>(b)) continue;
      m += L.body_inertial.mass;
      mc += L.body_inertial.mass * (link_in_body_link[static_cast<std::size_t>(k)] * L.body_inertial.com);
    }
    const std::string& lname = links[static_cast<std::size_t>(body_link[b])].name;
    if (!(m > 0.0) || !std::isfinite(m)) {
      throw std::invalid_argument(std::string(kOwner) + ": moving link '" + lname + "' (with its fixed children) has mass " +
                                  num(m) + ", expected > 0 (every ODE body needs mass)");
    }
    const Eigen::Vector3d com = mc / m;
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (int k = 0; k < nlinks; ++k) {
      const LinkInfo& L = links[static_cast<std::size_t>(k)];
      if (link_body[static_cast<std::size_t>(k)] != static_cast<int>(b)) continue;
      const Eigen::Isometry3d& T = link_in_body_link[static_cast<std::size_t>(k)];
      const Eigen::Vector3d d = T * L.body_inertial.com - com;
      I += T.linear() * L.body_inertial.inertia * T.linear().transpose() +
           L.body_inertial.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    body_mass[b] = m;
    body_com[b] = com;
    body_inertia[b] = 0.5 * (I + I.transpose());
  }
}

void OdePlant::Impl::createWorld() {
  detail::ensureOdeInitialized();
  world = dWorldCreate();
  const Eigen::Vector3d& g = model.gravity();
  dWorldSetGravity(world, g.x(), g.y(), g.z());
  // The joints' own constraint stabilization (contacts have their own ERP). ODE's
  // default 0.2 leaves a 4x larger O(h²ω²r) hinge drift in fast motion than 0.8.
  dWorldSetERP(world, opt.joint_erp);
  if (opt.quick_step) dWorldSetQuickStepNumIterations(world, opt.quick_step_iterations);
  // Reserve the stepper's working memory up front, so the first contact (more
  // constraint rows) does not reallocate it inside step().
  dWorldStepReserveInfo reserve{};
  reserve.struct_size = sizeof(reserve);
  reserve.reserve_factor = 2.0f;
  reserve.reserve_minimum = 1u << 20;
  dWorldSetStepMemoryReservationPolicy(world, &reserve);
  contact_group = dJointGroupCreate(0);
}

void OdePlant::Impl::createBodies() {
  const auto& links = model.links();
  const std::size_t nb = body_link.size();
  bodies.assign(nb, nullptr);
  for (std::size_t b = 0; b < nb; ++b) {
    dMass mass;
    const Eigen::Matrix3d& I = body_inertia[b];
    dMassSetParameters(&mass, body_mass[b], 0.0, 0.0, 0.0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    if (!dMassCheck(&mass)) {
      throw std::invalid_argument(std::string(kOwner) + ": moving link '" + links[static_cast<std::size_t>(body_link[b])].name +
                                  "' has an inertia tensor that is not physical (not positive definite or violates "
                                  "the triangle inequality)");
    }
    bodies[b] = dBodyCreate(world);
    dBodySetMass(bodies[b], &mass);
    // With the midpoint rule the plant adds the gyroscopic torque itself (step()).
    dBodySetGyroscopicMode(bodies[b], opt.gyroscopic == GyroscopicTerm::OdeImplicit ? 1 : 0);
  }
}

// One hinge (or slider) per joint, built at q = 0 so that ODE's angle 0 is q = 0.
void OdePlant::Impl::createJoints() {
  const auto& jinfo = model.joints();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  joints.assign(static_cast<std::size_t>(n), nullptr);
  prismatic.assign(static_cast<std::size_t>(n), false);
  placeBodies(zero, zero);  // the q = 0 pose: hinge angle 0 ⇔ q = 0
  for (int i = 0; i < n; ++i) {
    const JointInfo& J = jinfo[static_cast<std::size_t>(i)];
    const int k = J.link_index;
    const dBodyID child = bodies[static_cast<std::size_t>(link_body[static_cast<std::size_t>(k)])];
    const int parent_body = link_body[static_cast<std::size_t>(k - 1)];
    const dBodyID parent = parent_body >= 0 ? bodies[static_cast<std::size_t>(parent_body)] : nullptr;
    const Eigen::Vector3d axis = model.jointAxisWorld(data, i);
    const Eigen::Vector3d origin = model.jointOriginWorld(data, i);
    dJointID j;
    if (J.type == JointType::Prismatic) {
      j = dJointCreateSlider(world, nullptr);
      dJointAttach(j, child, parent);
      dJointSetSliderAxis(j, axis.x(), axis.y(), axis.z());
      prismatic[static_cast<std::size_t>(i)] = true;
    } else {
      j = dJointCreateHinge(world, nullptr);
      dJointAttach(j, child, parent);  // body1 = child, body2 = parent or the world (0)
      dJointSetHingeAnchor(j, origin.x(), origin.y(), origin.z());
      dJointSetHingeAxis(j, axis.x(), axis.y(), axis.z());
    }
    joints[static_cast<std::size_t>(i)] = j;
  }
}

// The tip, the surface and obstacle geoms and the body spheres; returns each sphere's body
// (−1: the static base).
std::vector<int> OdePlant::Impl::createGeoms() {
  const auto& links = model.links();
  // None is put in an ODE space: the pair list (buildPairs) is explicit.
  const int tool = model.toolLinkIndex();
  tip_body = link_body[static_cast<std::size_t>(tool)];
  if (tip_body < 0) {
    throw std::invalid_argument(std::string(kOwner) + ": the tool link '" + links[static_cast<std::size_t>(tool)].name +
                                "' does not move (no actuated joint before it)");
  }
  tip = dCreateSphere(nullptr, opt.tip_radius);
  dGeomSetBody(tip, bodies[static_cast<std::size_t>(tip_body)]);
  const Eigen::Vector3d tip_in_body =
      link_in_body_link[static_cast<std::size_t>(tool)] * model.toolOffset() - body_com[static_cast<std::size_t>(tip_body)];
  dGeomSetOffsetPosition(tip, tip_in_body.x(), tip_in_body.y(), tip_in_body.z());

  surface_geom = detail::createSurfaceGeom(surface.get());
  for (const auto& ob : obstacles) obstacle_geoms.push_back(detail::createSurfaceGeom(ob.get()));

  std::vector<int> sphere_body(spheres.size(), -1);
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const BodySphere& s = spheres[i];
    dGeomID gs = dCreateSphere(nullptr, s.radius);
    const int b = link_body[static_cast<std::size_t>(s.link)];
    sphere_body[i] = b;
    if (b >= 0) {
      dGeomSetBody(gs, bodies[static_cast<std::size_t>(b)]);
      const Eigen::Vector3d off =
          link_in_body_link[static_cast<std::size_t>(s.link)] * s.center - body_com[static_cast<std::size_t>(b)];
      dGeomSetOffsetPosition(gs, off.x(), off.y(), off.z());
    } else {
      const Eigen::Vector3d p = model.linkPose(data, s.link) * s.center;  // the base never moves
      dGeomSetPosition(gs, p.x(), p.y(), p.z());
    }
    sphere_geoms.push_back(gs);
  }
  return sphere_body;
}

void OdePlant::Impl::buildPairs(const std::vector<int>& sphere_body) {
  const std::vector<char> built_in = builtInOverlaps(sphere_body);

  // The pairs, in a fixed order (determinism). Static–static pairs cannot move, so
  // they are left out; so are spheres of the same or adjacent bodies (the base is
  // body "−1", adjacent to the first moving body), which overlap by design at joints,
  // and pairs that overlap by construction of the covering (builtInOverlaps).
  pairs.push_back(CollisionPair{tip, surface_geom, true, PlantEventType::LinkSurfaceCollision, -1, -1});
  for (std::size_t j = 0; j < obstacle_geoms.size(); ++j) {
    pairs.push_back(CollisionPair{tip, obstacle_geoms[j], false, PlantEventType::TipObstacleCollision, -1,
                                  static_cast<int>(j)});
  }
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    if (sphere_body[i] < 0) continue;
    for (std::size_t j = 0; j < obstacle_geoms.size(); ++j) {
      pairs.push_back(CollisionPair{sphere_geoms[i], obstacle_geoms[j], false, PlantEventType::LinkObstacleCollision,
                                    static_cast<int>(i), static_cast<int>(j)});
    }
    pairs.push_back(
        CollisionPair{sphere_geoms[i], surface_geom, false, PlantEventType::LinkSurfaceCollision, static_cast<int>(i), -1});
  }
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    for (std::size_t k = i + 1; k < spheres.size(); ++k) {
      const int bi = sphere_body[i], bk = sphere_body[k];
      if (bi < 0 && bk < 0) continue;
      if (std::abs(bi - bk) <= 1) continue;
      if (built_in[i * spheres.size() + k]) continue;
      // Moving geom first.
      const bool i_first = bi >= 0;
      pairs.push_back(CollisionPair{i_first ? sphere_geoms[i] : sphere_geoms[k], i_first ? sphere_geoms[k] : sphere_geoms[i],
                                    false, PlantEventType::LinkLinkCollision, static_cast<int>(i_first ? i : k),
                                    static_cast<int>(i_first ? k : i), spheres[i].radius + spheres[k].radius});
    }
  }
}

void OdePlant::Impl::buildBroadPhase(const std::vector<int>& sphere_body) {
  const std::size_t n_s = spheres.size(), n_t = obstacles.size() + 1;
  n_tip_pairs = 1 + obstacle_geoms.size();
  std::vector<int> env_pair(n_s * n_t, -1), self_pair(n_s * n_s, -1);
  for (std::size_t p = n_tip_pairs; p < pairs.size(); ++p) {
    const CollisionPair& pr = pairs[p];
    const auto a = static_cast<std::size_t>(pr.body_sphere);
    if (pr.type == PlantEventType::LinkLinkCollision) {
      const auto b = static_cast<std::size_t>(pr.other);
      self_pair[std::min(a, b) * n_s + std::max(a, b)] = static_cast<int>(p);
    } else {
      const std::size_t t = pr.other < 0 ? n_t - 1 : static_cast<std::size_t>(pr.other);
      env_pair[a * n_t + t] = static_cast<int>(p);
    }
  }
  // Centres as ODE keeps them: offsets in the body frame, world positions for the base.
  std::vector<Eigen::Vector3d> centers(n_s);
  std::vector<double> radii(n_s);
  for (std::size_t i = 0; i < n_s; ++i) {
    centers[i] = sphere_body[i] >= 0 ? vec(dGeomGetOffsetPosition(sphere_geoms[i])) : vec(dGeomGetPosition(sphere_geoms[i]));
    radii[i] = spheres[i].radius;
  }
  std::vector<const Surface*> targets;
  for (const auto& ob : obstacles) targets.push_back(ob.get());
  targets.push_back(surface.get());
  broad_phase = CollisionBroadPhase(sphere_body, centers, radii, targets, env_pair, self_pair);
  body_views.clear();
  for (const dBodyID b : bodies) body_views.push_back(BodyPoseView{dBodyGetPosition(b), dBodyGetRotation(b)});
}

/// One throw-away step with a contact joint on every pair at once: ODE allocates its
/// stepper arena and the contact group's storage lazily, sized by the constraint
/// count, so this sizes both for the worst case here instead of inside step(). The
/// state it leaves is overwritten by the setState() that follows.
void OdePlant::Impl::warmUp() {
  dContact c;
  c.surface = dSurfaceParameters{};
  c.surface.mode = dContactSoftERP | dContactSoftCFM | (opt.friction > 0.0 ? dContactApprox1 : 0);
  c.surface.mu = opt.friction;
  c.surface.soft_erp = soft.erp;
  c.surface.soft_cfm = soft.cfm;
  c.geom.normal[0] = 0.0;
  c.geom.normal[1] = 0.0;
  c.geom.normal[2] = 1.0;
  c.geom.normal[3] = 0.0;
  c.geom.depth = 0.0;
  for (int i = 0; i < 4; ++i) c.fdir1[i] = 0.0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const dReal* pos = dGeomGetPosition(pairs[p].a);
    for (int i = 0; i < 3; ++i) c.geom.pos[i] = pos[i];
    c.geom.g1 = pairs[p].a;
    c.geom.g2 = pairs[p].b;
    const dJointID cj = dJointCreateContact(world, contact_group, &c);
    dJointAttach(cj, dGeomGetBody(pairs[p].a), dGeomGetBody(pairs[p].b));
    dJointSetFeedback(cj, &feedback[p]);
  }
  stepWorld();
  dJointGroupEmpty(contact_group);
  feedback.assign(pairs.size(), dJointFeedback{});
}
}  // namespace surfctl
