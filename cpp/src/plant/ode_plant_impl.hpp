#pragma once
// OdePlant::Impl, shared by the plant's sources: ode_plant.cpp (state, stepping, the
// accessors) and ode_plant_build.cpp (validation and the construction of the ODE world).
#include <ode/ode.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "plant/force_sensor_model.hpp"
#include "surfctl/plant/collision_broad_phase.hpp"
#include "surfctl/plant/ode_plant.hpp"
#include "surfctl/plant/soft_contact.hpp"

namespace surfctl {
namespace ode_detail {

static_assert(sizeof(dReal) == sizeof(double), "the broad phase reads ODE's poses as double");

inline constexpr const char* kOwner = "OdePlant";

inline void toOde(const Eigen::Matrix3d& R, dMatrix3 out) {
  // dMatrix3 is 3 rows of 4 (the 4th column is padding).
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[4 * r + c] = R(r, c);
    out[4 * r + 3] = 0.0;
  }
}

inline Eigen::Matrix3d fromOde(const dReal* R) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[4 * r + c];
  return M;
}

inline Eigen::Vector3d vec(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

inline std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

/// q nearest to `previous` among a + 2πk: the continuous unwrapping of a wrapped angle.
inline double unwrap(double wrapped, double previous) {
  constexpr double two_pi = 2.0 * M_PI;
  return wrapped + two_pi * std::round((previous - wrapped) / two_pi);
}

// One pair of geoms checked every sub-step.
struct CollisionPair {
  dGeomID a = nullptr;  // the moving one (a body sphere or the tip) first, so ODE's body1 moves
  dGeomID b = nullptr;
  bool working = false;  // the tip–surface contact: the force sensor, not an event
  PlantEventType type = PlantEventType::LinkObstacleCollision;
  int body_sphere = -1;
  int other = -1;
  double reach = 0.0;  // sphere–sphere pairs: r_a + r_b, for the distance test before dCollide
};

}  // namespace ode_detail

struct OdePlant::Impl {
  using CollisionPair = ode_detail::CollisionPair;

  std::shared_ptr<const RobotModel> shared_model;
  const RobotModel& model;
  RobotData data;  // the build's kinematics and the per-step body-state Jacobians
  OdePlantOptions opt;
  std::vector<BodySphere> spheres;
  std::unique_ptr<Surface> surface;
  std::vector<std::unique_ptr<Surface>> obstacles;
  SoftContact soft;
  double h = 0.0;
  int n = 0;

  dWorldID world = nullptr;
  dJointGroupID contact_group = nullptr;

  // Bodies (one per moving link) and the map link → body (−1: static base).
  std::vector<dBodyID> bodies;
  std::vector<int> body_link;
  std::vector<Eigen::Vector3d> body_com;  // in the moving link's frame
  std::vector<double> body_mass;
  std::vector<Eigen::Matrix3d> body_inertia;  // about the COM, link axes
  std::vector<int> link_body;
  std::vector<Eigen::Isometry3d> link_in_body_link;  // link frame in its body's moving-link frame

  // Joints, one per dof.
  std::vector<dJointID> joints;
  std::vector<bool> prismatic;

  // Geoms.
  dGeomID tip = nullptr;
  int tip_body = -1;
  dGeomID surface_geom = nullptr;
  std::vector<dGeomID> obstacle_geoms;
  std::vector<dGeomID> sphere_geoms;
  std::vector<CollisionPair> pairs;
  // Which pairs after the tip's are worth dCollide this sub-step (collision_broad_phase.hpp);
  // body_views[b]: body b's ODE position and rotation, stable for the body's life.
  CollisionBroadPhase broad_phase;
  std::vector<BodyPoseView> body_views;
  int built_in_self_pairs = 0;               // self pairs left out: they overlap by construction
  std::size_t n_tip_pairs = 0;
  std::vector<dJointFeedback> feedback;  // one per pair
  std::vector<char> pair_touched;        // in this period
  dJointID working_joint = nullptr;      // the tip–surface contact of this sub-step
  Eigen::Vector3d working_normal = Eigen::Vector3d::UnitZ();  // its normal, into the tip

  // State.
  Eigen::VectorXd q, qd, tau_sub;
  Eigen::MatrixXd J;  // 3×n workspace
  double time = 0.0;
  int step_count = 0;
  bool non_finite = false;

  // Per joint, max |q̇_i| / u_max,i over this period's sub-steps (0 where u_max,i is
  // not finite > 0), and u_max.
  Eigen::VectorXd velocity_ratio, velocity_limit;

  // Sensor.
  ForceSensorModel sensor;
  unsigned long quick_seed = 0;

  // Events.
  std::vector<PlantEvent> events;
  int event_count = 0;
  long long total_events = 0;

  Impl(std::shared_ptr<const RobotModel> m, const Surface& s, const OdePlantOptions& o,
       const std::vector<BodySphere>& bs, const std::vector<EllipsoidObstacle>& obs)
      : shared_model(std::move(m)), model(requireModel(shared_model, ode_detail::kOwner)), data(model), opt(o), spheres(bs),
        surface(s.clone()) {
    for (const EllipsoidObstacle& ob : obs) obstacles.push_back(ob.shape().clone());
  }

  ~Impl() {
    for (dGeomID g : sphere_geoms) dGeomDestroy(g);
    for (dGeomID g : obstacle_geoms) dGeomDestroy(g);
    if (surface_geom) dGeomDestroy(surface_geom);
    if (tip) dGeomDestroy(tip);
    if (contact_group) dJointGroupDestroy(contact_group);
    if (world) dWorldDestroy(world);  // also destroys the bodies and the joints
  }

  // ------------------------------------------------------------------ validation
  static void validateOptions(const OdePlantOptions& o);
  void validateModelAndSpheres() const;
  std::vector<char> builtInOverlaps(const std::vector<int>& sphere_body);
  // ------------------------------------------------------------------ construction
  void build();
  void groupLinksIntoBodies();
  void computeMassProperties();
  void createWorld();
  void createBodies();
  void createJoints();
  std::vector<int> createGeoms();
  void buildPairs(const std::vector<int>& sphere_body);
  void buildBroadPhase(const std::vector<int>& sphere_body);
  void warmUp();
  // ------------------------------------------------------------------ state
  void stepWorld();  // one dWorldStep (or QuickStep with this plant's own seed) of h
  void addGyroscopicTorques();  // the midpoint-rule −ω × Iω of every body for the next sub-step
  void placeBodies(const Eigen::Ref<const Eigen::VectorXd>& qv, const Eigen::Ref<const Eigen::VectorXd>& qdv);
  void readJoints(const Eigen::Ref<const Eigen::VectorXd>& reference);
  void setState(const Eigen::Ref<const Eigen::VectorXd>& qv, const Eigen::Ref<const Eigen::VectorXd>& qdv);
  SurfaceDistance tipDistance() const;  ///< the tip centre's σ and ∇σ (NaN σ when it is not finite)
  // ------------------------------------------------------------------ stepping
  void addEvent(PlantEventType type, int substep, int sphere, int other, double depth);
  void collidePair(std::size_t p, int substep, dContact& contact);
  void collide(int substep);
  void step(const Eigen::Ref<const Eigen::VectorXd>& tau);
  void checkTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) const;
};

}  // namespace surfctl
