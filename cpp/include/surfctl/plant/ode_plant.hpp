#pragma once
// OdePlant: the physics the controllers drive (docs/plant.md). The
// same URDF as the RobotModel, as ODE rigid bodies and hinge/slider joints, joint
// torques in, the compliant surface as a soft ODE contact of stiffness K_e, and a force
// sensor out. docs/plant.md has the model, the derivations and the measured numbers.
//
// Bodies and frames. One ODE body per moving link (a link moved by an actuated joint),
// its frame at the link's centre of mass with the link's axes; fixed children (URDF
// fixed joints, e.g. tool_link) are merged into it (mass, COM and inertia summed with
// the parallel-axis theorem). Links before the first actuated joint (the base) are the
// static world. The bodies are built at q = 0, so ODE's hinge angle 0 is q = 0, and
// setState() places them anywhere by forward kinematics.
//
// Joint angles. dJointGetHingeAngle is wrapped to (−π, π], while the PA10's j5 and j7
// reach ±4.5 rad: q() is unwrapped continuously, after every sub-step, against the
// previous value (valid while a joint turns less than π per sub-step, i.e. below
// 2π/h ≈ 6000 rad/s at h = 0.5 ms). Every hinge attaches body1 = the child link and
// body2 = the parent link (or the static world), so ODE's angle, rate and
// dJointAddHingeTorque all have the sign of q and τ.
//
// Stepping. step(τ) holds τ for one control period (zero-order hold) while ODE takes
// `substeps` steps of h = period/substeps (default 2.5 ms / 5 = 0.5 ms) with
// dWorldStep (or dWorldQuickStep, optional). No joint friction, no motor inertia, no
// joint stops; an optional viscous joint damping (off by default). Each body's gyroscopic
// torque is integrated by the midpoint rule (gyroscopic_torque.hpp) unless
// `gyroscopic = OdeImplicit` asks for ODE's own step.
//
// Contact. The tool tip is an ODE sphere (radius tip_radius) centred at the tool point
// (tool link frame · RobotModel::toolOffset()), fixed to the last moving body. The
// surface and the workspace obstacles are geoms of one custom ODE class that wraps any
// Surface (src/ode_surface_geom.hpp). Each touching pair makes exactly one contact
// point, soft with ERP/CFM from softContactFromSpringDamper(K_e, c_e, h) — so the
// surface is the spring K_e (N points would act as N·K_e). Frictionless by default.
// Body spheres (on the links) also collide with the obstacles, the surface and each
// other (except spheres of the same or of adjacent bodies, and pairs that overlap by
// construction of the covering — in the zero pose or in every one of 256 sampled
// configurations, MoveIt's "default"/"always" rule): physical contacts with the same
// spring, and logged events. The tip against an obstacle is an event too.
//
// Force sensor (forceSensor()): the wrench the tool applies to the surface, world
// frame, = minus the contact force ODE applied to the tip body (dJointSetFeedback),
// averaged over the sub-steps of the last control period (sub-steps without contact
// count as zero). normal_force = the mean over sub-steps of (force on the tip)·N, N the
// outward surface normal at the contact: positive when the tool presses the surface,
// equal to K_e·depth at rest. An optional first-order low-pass filter (off by default);
// no noise: a Simulation adds the sensor's noise (SensorFaults), docs/plant.md §3.
//
// Real-time contract: the constructor allocates everything; step(), setState() and
// every accessor allocate nothing. Deterministic: the same construction and the same
// calls give bit-identical states and readings (dWorldQuickStep included: the plant
// keeps its own seed for ODE's process-global constraint-reordering RNG).
//
// Errors: every invalid argument throws std::invalid_argument naming the field, its
// value and what was expected, and is detected before ODE is touched, so a rejected
// call leaves the plant unchanged.
//
// Ownership: non-copyable (it owns an ODE world); movable (the ODE objects live behind
// a pointer, so moving keeps every geom's surface pointer valid). A moved-from plant may
// only be destroyed or assigned to. Not thread-safe; construct and step a plant on one
// thread (ODE's per-thread collision data is allocated for the constructing thread).
// ODE is initialized once per process and never closed; the custom geom class uses one
// of ODE's four user-class slots.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "surfctl/geometry/body_sphere.hpp"
#include "surfctl/geometry/ellipsoid_obstacle.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/geometry/surface.hpp"
#include "surfctl/plant/plant.hpp"

namespace surfctl {

/// How a body's gyroscopic torque −ω × Iω enters an ODE sub-step (gyroscopic_torque.hpp,
/// docs/plant.md §1): the energy-keeping midpoint rule (default), or ODE's own linearised
/// backward-Euler step (dBodySetGyroscopicMode), which loses energy ∝ h.
enum class GyroscopicTerm { Midpoint, OdeImplicit };

struct OdePlantOptions {
  double stiffness = 100.0;   ///< K_e (N/m), finite > 0: the paper's 100 N/m
  double damping = 0.0;       ///< c_e (N·s/m), finite ≥ 0
  double tip_radius = 0.005;  ///< r_tip (m), finite > 0
  double period = 0.0025;     ///< control period T (s), finite > 0: the paper's 400 Hz
  int substeps = 5;           ///< ODE steps per control period, ≥ 1
  double friction = 0.0;      ///< Coulomb μ, finite ≥ 0; 0 = frictionless (one constraint row)
  bool quick_step = false;    ///< dWorldQuickStep (iterative) instead of dWorldStep (exact LCP)
  int quick_step_iterations = 20;  ///< ≥ 1, used only with quick_step
  double joint_damping = 0.0;      ///< viscous b (N·m·s/rad or N·s/m) on every joint, finite ≥ 0
  /// ODE's ERP for the joints' own constraint drift (not the contacts), in (0, 1]. 0.8
  /// (ODE's default is 0.2) keeps the hinge drift of fast motion 4x smaller.
  double joint_erp = 0.8;
  GyroscopicTerm gyroscopic = GyroscopicTerm::Midpoint;
  /// Seed of the plant's own pseudo-random stream: ODE's constraint reordering in
  /// QuickStep. (Force-sensor noise is not the plant's: SensorFaults::force_noise_std.)
  std::uint32_t noise_seed = 0;
  double force_filter_cutoff = 0.0;  ///< first-order low-pass cutoff (Hz), ≥ 0; 0 = no filter
};

class OdePlant final : public Plant {
 public:
  /// Build the ODE model of `model` (its links, joints, inertials, base placement, gravity
  /// and tool offset; the plant shares the model, see robot_model.hpp) with `surface`
  /// (cloned) as the compliant working surface. Throws std::invalid_argument naming the
  /// field: an option out of range, a model without dynamics or with a massless moving
  /// body, a body sphere with a bad link index, centre or radius.
  OdePlant(std::shared_ptr<const RobotModel> model, const Surface& surface,
           const OdePlantOptions& options = OdePlantOptions(), const std::vector<BodySphere>& body_spheres = {},
           const std::vector<EllipsoidObstacle>& obstacles = {});
  /// Convenience: a copy of `model` becomes the shared model.
  OdePlant(const RobotModel& model, const Surface& surface, const OdePlantOptions& options = OdePlantOptions(),
           const std::vector<BodySphere>& body_spheres = {}, const std::vector<EllipsoidObstacle>& obstacles = {});
  ~OdePlant() override;
  OdePlant(const OdePlant&) = delete;
  OdePlant& operator=(const OdePlant&) = delete;
  OdePlant(OdePlant&&) noexcept;
  OdePlant& operator=(OdePlant&&) noexcept;

  // ---------------------------------------------------------------- description
  int dof() const override;
  const OdePlantOptions& options() const;
  double period() const override;
  PlantInput input() const override { return PlantInput::JointTorque; }
  bool modelsContact() const override { return true; }
  int substeps() const;
  double substepSize() const;  ///< h = period / substeps
  const std::vector<BodySphere>& bodySpheres() const;
  int obstacleCount() const;

  // ---------------------------------------------------------------- state
  /// Place every body by forward kinematics at q with velocities from q̇ (the COM
  /// velocities J_com q̇ and the link angular velocities), and read the joints back.
  /// Resets the force sensor (and its filter), the period's events and the velocity
  /// maxima. Throws
  /// std::invalid_argument for a wrong size or a non-finite entry (plant unchanged).
  void setState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);
  /// Plant::reset: the same as setState.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) override;
  /// Per joint, max over the period's sub-steps of |q̇_i| / u_max,i (RobotModel::velocityLimit),
  /// q̇ read back after each sub-step; 0 for a joint whose limit is not finite > 0.
  const Eigen::VectorXd& maxVelocityRatios() const override;
  /// Joint positions read back from ODE, unwrapped (see the header comment).
  const Eigen::VectorXd& q() const override;
  /// Joint rates read back from ODE (dJointGetHingeAngleRate / SliderPositionRate).
  const Eigen::VectorXd& qd() const override;
  double time() const override;   ///< s, stepCount() · period (setState does not reset it)
  int stepCount() const override;  ///< control periods stepped since construction

  /// One control period with τ held (N·m for hinges, N for sliders). Throws
  /// std::invalid_argument for a wrong size or a non-finite entry (plant unchanged).
  /// Allocation-free.
  void step(const Eigen::Ref<const Eigen::VectorXd>& tau) override;

  // ---------------------------------------------------------------- sensor
  const ForceSensorReading& forceSensor() const override;
  const Eigen::Vector3d& contactForce() const { return forceSensor().force; }
  double normalForce() const { return forceSensor().normal_force; }
  double penetration() const { return forceSensor().penetration; }
  bool inContact() const { return forceSensor().in_contact; }
  /// (force; torque) of forceSensor() as one 6-vector, world frame.
  Eigen::Matrix<double, 6, 1> contactWrench() const;

  // ---------------------------------------------------------------- events
  /// Events of the last control period (pointer to eventCount() entries; valid until the
  /// next step/setState).
  const PlantEvent* events() const override;
  int eventCount() const override;
  const PlantEvent& event(int i) const;  ///< throws std::out_of_range
  /// Events since construction (setState does not reset it).
  long long totalEventCount() const;
  /// Maximum events per period: one per checked pair, plus one NonFiniteState. Never exceeded.
  int eventCapacity() const;
  /// Self-collision sphere pairs left out because they overlap by construction of the
  /// covering (in the zero pose, or in every sampled configuration): see the header comment.
  int builtInSelfPairCount() const;

  // ---------------------------------------------------------------- diagnostics
  /// ODE bodies, one per moving link, in chain order.
  int bodyCount() const;
  int bodyLink(int body) const;                   ///< its moving link's index in RobotModel::links()
  const Eigen::Vector3d& bodyCom(int body) const;  ///< merged COM in that link's frame
  double bodyMass(int body) const;
  const Eigen::Matrix3d& bodyInertia(int body) const;  ///< about the COM, link axes
  Eigen::Isometry3d bodyPose(int body) const;     ///< world pose of the ODE body frame (COM, link axes)
  Eigen::Vector3d bodyLinearVelocity(int body) const;   ///< of the COM, world
  Eigen::Vector3d bodyAngularVelocity(int body) const;  ///< world
  Eigen::Vector3d tipPosition() const;  ///< the ODE tip sphere's centre, world
  double tipRadius() const;
  /// Σ ½ m v² + ½ ωᵀ I ω over the ODE bodies (J).
  double kineticEnergy() const;
  /// −Σ m g·p_com over the ODE bodies (J), zero at the world origin.
  double potentialEnergy() const;

 public:
  struct Impl;  ///< opaque: ODE handles stay out of the public header

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace surfctl
