#include "surfctl/simulation/simulation.hpp"
#include "surfctl/model/format.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "simulation/simulation_period.hpp"
#include "surfctl/geometry/translated_surface.hpp"
#include "surfctl/plant/double_integrator_plant.hpp"
#include "surfctl/plant/kinematic_plant.hpp"

namespace surfctl {

void SimulationOptions::validate() const {
  if (plant == PlantKind::Kinematic && controller != ControllerKind::Kinematic) {
    throw std::invalid_argument("SimulationOptions: the kinematic plant (qdot = u) needs controller = kinematic");
  }
  if (controller == ControllerKind::Kinematic && plant != PlantKind::Kinematic) {
    throw std::invalid_argument(
        "SimulationOptions: controller = kinematic commands joint rates; it needs plant = kinematic");
  }
  if (max_steps < 0) {
    throw std::invalid_argument("SimulationOptions: max_steps = " + std::to_string(max_steps) + ", expected >= 0");
  }
  if (!std::isfinite(ode.period) || ode.period <= 0.0) {
    throw std::invalid_argument("SimulationOptions: period = " + formatNumber(ode.period) +
                                ", expected a finite value > 0");
  }
  if (log_every < 1) {
    throw std::invalid_argument("SimulationOptions: log_every = " + std::to_string(log_every) + ", expected >= 1");
  }
  const ForceMonitorOptions& fm = force_monitor;
  for (const auto& [field, v] : {std::pair<const char*, double>{"tolerance", fm.tolerance},
                                 {"relative_tolerance", fm.relative_tolerance},
                                 {"duration", fm.duration}}) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument(std::string("SimulationOptions: force_monitor.") + field + " = " + formatNumber(v) +
                                  ", expected a finite value >= 0");
    }
  }
  if (plant != PlantKind::Ode && (faults.plant.any() || faults.push.any())) {
    throw std::invalid_argument(
        "SimulationOptions: faults.plant (mass, stiffness, surface offset) and faults.push act on the physics; they "
        "need plant = ode");
  }
}

Simulation::Simulation(const RobotModel& model, const Scene& scene, const BeltZone& belt, const TaskPlan& task,
                       const DynamicControllerParams& params, const SimulationOptions& options,
                       const Eigen::VectorXd& q0)
    : Simulation(std::make_shared<const RobotModel>(model), scene, belt, task, params, options, q0) {}

Simulation::Simulation(std::shared_ptr<const RobotModel> model, const Scene& scene, const BeltZone& belt,
                       const TaskPlan& task, const DynamicControllerParams& params, const SimulationOptions& options,
                       const Eigen::VectorXd& q0)
    : model_(std::move(model)),
      data_(requireModel(model_, "Simulation")),
      scene_(scene),
      options_(options),
      plant_model_(model_),
      rng_(options.faults.sensor.seed) {
  options_.validate();
  options_.faults.validate(static_cast<int>(model_->links().size()));
  model_->checkConfiguration(q0, "q0");
  const int n = model_->dof();
  for (int i = 0; i < n; ++i) {
    if (q0[i] < model_->positionLower()[i] || q0[i] > model_->positionUpper()[i]) {
      throw std::invalid_argument("Simulation: q0[" + std::to_string(i) + "] = " + formatNumber(q0[i]) +
                                  " is outside the joint limits [" + formatNumber(model_->positionLower()[i]) + ", " +
                                  formatNumber(model_->positionUpper()[i]) + "]");
    }
  }
  DynamicControllerParams control = params;
  control.period = options_.ode.period;  // the rate guard looks one control period ahead
  if (options_.plant == PlantKind::Ode) {  // the surface the guard's contact bound assumes
    control.contact_stiffness = options_.ode.stiffness;
    control.contact_damping = options_.ode.damping;
  }
  controller_ = std::make_unique<SurfaceTaskController>(model_, scene_, belt, task, control);
  controller_->setClearanceMinimaOnDemand(true);  // the log's minima: monitor(), outside the timed step
  plant_ = makePlant(q0);
  const double T = options_.ode.period;
  max_steps_ = options_.max_steps;
  if (max_steps_ == 0) {
    double total = task.approach_timeout + task.stabilize_duration + task.movesDuration();
    if (task.path) total += task.trackDuration() + task.track_settle;
    const double steps = std::ceil(total / T) + 2.0;
    if (!(steps < 1e9)) {
      throw std::invalid_argument("Simulation: the task lasts " + formatNumber(total) + " s = " +
                                  formatNumber(steps) + " control steps; expected fewer than 1e9 (set max_steps)");
    }
    max_steps_ = static_cast<int>(steps);
  }
  log_.allocate(n, (max_steps_ + options_.log_every - 1) / options_.log_every);
  events_.reserve(4096);
  q_ = q0;
  qd_.setZero(n);
  q_true_ = q0;
  qd_true_.setZero(n);
  cmd_.setZero(n);
  tau_plant_.setZero(n);
  J_push_.setZero(3, n);
  // With noise on q the controller's clearances are those of the measured q; the log and
  // the limit checks want the true ones, so they get their own query.
  if (options_.faults.sensor.q_noise_std > 0.0) truth_clearances_ = std::make_unique<ClearanceQuery>(*model_, scene_);
  velocity_flagged_.assign(static_cast<std::size_t>(n), 0);
  controller_->reset(0.0);
}

std::unique_ptr<Plant> Simulation::makePlant(const Eigen::VectorXd& q0) {
  const int n = model_->dof();
  const double T = options_.ode.period;
  std::unique_ptr<Plant> plant;
  switch (options_.plant) {
    case PlantKind::Ode: {
      if (!scene_.surface) throw std::invalid_argument("Simulation: the ODE plant needs a surface in the scene");
      // The plant is the world as it is; the controller has the world as it was told
      // (they differ only with faults.plant).
      const PlantMismatch& mismatch = options_.faults.plant;
      if (mismatch.mass_scale != 1.0) {
        auto heavier = std::make_shared<RobotModel>(*model_);
        heavier->scaleMasses(mismatch.mass_scale);
        plant_model_ = std::move(heavier);
      }
      OdePlantOptions ode = options_.ode;
      ode.tip_radius = scene_.tip_radius;
      ode.stiffness = options_.ode.stiffness * mismatch.stiffness_scale;
      const TranslatedSurface moved(*scene_.surface, mismatch.surface_offset);  // OdePlant clones its surface
      const Surface& surface = mismatch.surface_offset.isZero(0.0) ? *scene_.surface : moved;
      plant = std::make_unique<OdePlant>(plant_model_, surface, ode, scene_.body_spheres, scene_.obstacles);
      break;
    }
    case PlantKind::DoubleIntegrator:
      plant = std::make_unique<DoubleIntegratorPlant>(n, T, model_->velocityLimit());
      break;
    case PlantKind::Kinematic:
      plant = std::make_unique<KinematicPlant>(n, T, model_->velocityLimit());
      break;
  }
  plant->reset(q0, Eigen::VectorXd::Zero(n));
  return plant;
}

Simulation::~Simulation() = default;

Eigen::Vector3d Simulation::toolPointAt(const Eigen::VectorXd& q) {
  model_->forwardKinematics(data_, q);
  return model_->toolPoint(data_);
}

double Simulation::time() const { return step_ * options_.ode.period; }

std::string Simulation::clearancePairName(int i) const {
  return controller_->kinematic().navigation().clearances().describe(i);
}

int Simulation::clearancePairCount() const { return controller_->kinematic().navigation().clearances().size(); }

bool Simulation::step() {
  if (finished_ || stopped_) return false;
  if (step_ >= max_steps_) {
    finished_ = true;
    return false;
  }
  Period p;
  p.t = time();
  sense(p.t);
  p.diag = &control(p.t, p.controller_us);
  if (plant_->modelsContact()) readToolPoint();
  monitor(p);
  actuate(p);
  logRow(p);
  ++step_;
  if (p.diag->phase == TaskPhase::Done && !stopped_) finished_ = true;
  return !(finished_ || stopped_);
}

void Simulation::sense(double t) {
  readPlant();
  applySensorFaults(t);
}

// The plant's truth. The tool point once: the monitor and the log use it, and without
// contact physics the force too; with it, readToolPoint() finds it after the control step.
void Simulation::readPlant() {
  q_true_ = plant_->q();
  qd_true_ = plant_->qd();
  if (plant_->modelsContact()) {
    const ForceSensorReading& s = plant_->forceSensor();
    force_true_ = s.force_true;
    normal_force_ = s.normal_force_true;
    penetration_ = s.penetration;
    force_ = s.force;  // the plant's own sensor model (its filter) when enabled
  } else {
    // Without contact physics the force is that of the same spring the ODE plant
    // models, K_e times the penetration, along −N.
    tool_true_ = toolPointAt(q_true_);
    const BeltState bs = controller_->belt().state(tool_true_);
    penetration_ = bs.penetration;
    normal_force_ = bs.penetration > 0.0 ? options_.ode.stiffness * bs.penetration : 0.0;
    force_true_ = -normal_force_ * bs.projection.normal;
    force_ = force_true_;
  }
}

// The tool point at the true q: from the controller's kinematics when its evaluation was at
// exactly that q (no noise on q), instead of a second forward kinematics.
void Simulation::readToolPoint() {
  const RobotData& k = controller_->kinematic().navigation().kinematics();
  tool_true_ = k.hasKinematicsAt(q_true_) ? model_->toolPoint(k) : toolPointAt(q_true_);
}

// What the controller reads: the truth, with the sensor faults when there are any.
void Simulation::applySensorFaults(double t) {
  q_ = q_true_;
  qd_ = qd_true_;
  const SensorFaults& f = options_.faults.sensor;
  if (!f.any()) return;
  const int n = model_->dof();
  if (f.q_noise_std > 0.0)
    for (int i = 0; i < n; ++i) q_[i] += f.q_noise_std * gauss_(rng_);
  if (f.qd_noise_std > 0.0)
    for (int i = 0; i < n; ++i) qd_[i] += f.qd_noise_std * gauss_(rng_);
  if (f.force_noise_std > 0.0)  // the one place force-sensor noise is added (docs/plant.md §3)
    for (int i = 0; i < 3; ++i) force_[i] += f.force_noise_std * gauss_(rng_);
  const double T = options_.ode.period;
  if (f.force_spike_interval > 0.0 && t >= f.force_spike_start - 0.5 * T) {
    // one control period per interval, the one nearest to start + k·interval
    const double since = t - f.force_spike_start;
    const double k = std::round(since / f.force_spike_interval);
    if (std::abs(since - k * f.force_spike_interval) < 0.5 * T) force_ += f.force_spike;
  }
  if (f.force_dropout_duration > 0.0 && t >= f.force_dropout_start && t < f.force_dropout_start + f.force_dropout_duration) {
    force_.setZero();
  }
}

const TaskDiagnostics& Simulation::control(double t, double& controller_us) {
  const auto t0 = std::chrono::steady_clock::now();
  const TaskDiagnostics& diag = options_.controller == ControllerKind::Dynamic
                                    ? controller_->step(t, q_, qd_, force_, cmd_)
                                    : controller_->stepKinematic(t, q_, cmd_);
  const auto t1 = std::chrono::steady_clock::now();
  controller_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  return diag;
}

void Simulation::actuate(Period& p) {
  if (stopped_) return;
  switch (plant_->input()) {
    case PlantInput::JointTorque: plant_->step(torqueWithPush(p.t)); break;
    case PlantInput::JointAcceleration: plant_->step(controller_->dynamic().diagnostics().y); break;
    case PlantInput::JointRate: plant_->step(cmd_); break;
  }
  reportPlantEvents(p.t);
  checkPlantRates(p);
}

const Eigen::VectorXd& Simulation::torqueWithPush(double t) {
  tau_plant_ = cmd_;
  const ExternalPush& push = options_.faults.push;
  if (push.any() && t >= push.start && t < push.start + push.duration) {
    // A force f at a point of the arm is the generalized force J_pᵀ f (exact for
    // rigid bodies), so the push enters the plant as joint torques.
    model_->forwardKinematics(data_, q_true_);
    if (push.link < 0) {
      model_->pointJacobian(data_, model_->toolLinkIndex(), model_->toolOffset(), J_push_);
    } else {
      model_->pointJacobian(data_, push.link, push.point, J_push_);
    }
    tau_plant_.noalias() += J_push_.transpose() * push.force;
  }
  return tau_plant_;
}

void Simulation::run(const std::function<void(int, int)>& progress) {
  while (step()) {
    if (progress && step_ % 400 == 0) progress(step_, max_steps_);
  }
  if (progress) progress(step_, max_steps_);
}

}  // namespace surfctl
