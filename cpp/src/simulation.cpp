#include "surfctl/simulation.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace surfctl {

const char* toString(SimEventType type) {
  switch (type) {
    case SimEventType::PhaseChange: return "phase_change";
    case SimEventType::ModeToB: return "mode_to_B";
    case SimEventType::ModeToA: return "mode_to_A";
    case SimEventType::FirstContact: return "first_contact";
    case SimEventType::Collision: return "collision";
    case SimEventType::VelocityLimit: return "velocity_limit";
    case SimEventType::JointLimit: return "joint_limit";
    case SimEventType::ClearanceViolation: return "clearance_violation";
    case SimEventType::ControllerFault: return "controller_fault";
    case SimEventType::ApproachTimeout: return "approach_timeout";
    case SimEventType::NonFinite: return "non_finite";
    case SimEventType::Saturation: return "saturation";
  }
  return "unknown";
}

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
    throw std::invalid_argument("SimulationOptions: period = " + std::to_string(ode.period) +
                                ", expected a finite value > 0");
  }
}

void SimulationLog::allocate(int dof, int cap) {
  capacity = cap;
  size = 0;
  time.setZero(cap);
  for (Eigen::VectorXi* v : {&phase, &mode, &status, &min_clearance_pair, &saturated_mask}) v->setZero(cap);
  for (Eigen::MatrixXd* m : {&q, &qd, &q_d, &qd_d, &tau}) m->setZero(dof, cap);
  for (Eigen::MatrixXd* m : {&tool, &target, &force}) m->setZero(3, cap);
  for (Eigen::VectorXd* v : {&h, &penetration, &normal_force, &phi, &V, &xi_norm, &min_clearance,
                             &min_obstacle_clearance, &min_region_clearance, &min_surface_clearance,
                             &min_joint_limit_margin, &max_velocity_ratio, &controller_us}) {
    v->setZero(cap);
  }
}

Simulation::Simulation(const RobotModel& model, const Scene& scene, const BeltZone& belt, const TaskPlan& task,
                       const DynamicControllerParams& params, const SimulationOptions& options,
                       const Eigen::VectorXd& q0)
    : model_(model), scene_(scene), options_(options) {
  options_.validate();
  model_.checkConfiguration(q0, "q0");
  const int n = model_.dof();
  for (int i = 0; i < n; ++i) {
    if (q0[i] < model_.positionLower()[i] || q0[i] > model_.positionUpper()[i]) {
      throw std::invalid_argument("Simulation: q0[" + std::to_string(i) + "] = " + std::to_string(q0[i]) +
                                  " is outside the joint limits [" + std::to_string(model_.positionLower()[i]) + ", " +
                                  std::to_string(model_.positionUpper()[i]) + "]");
    }
  }
  DynamicControllerParams control = params;
  control.period = options_.ode.period;  // the rate guard looks one control period ahead
  controller_ = std::make_unique<SurfaceTaskController>(model_, scene_, belt, task, control);
  const double T = options_.ode.period;
  switch (options_.plant) {
    case PlantKind::Ode: {
      if (!scene_.surface) throw std::invalid_argument("Simulation: the ODE plant needs a surface in the scene");
      OdePlantOptions ode = options_.ode;
      ode.tip_radius = scene_.tip_radius;
      ode_ = std::make_unique<OdePlant>(model_, *scene_.surface, ode, scene_.body_spheres, scene_.obstacles);
      ode_->setState(q0, Eigen::VectorXd::Zero(n));
      break;
    }
    case PlantKind::DoubleIntegrator:
      double_integrator_ = std::make_unique<DoubleIntegratorPlant>(n, T);
      double_integrator_->setState(q0, Eigen::VectorXd::Zero(n));
      break;
    case PlantKind::Kinematic:
      kinematic_ = std::make_unique<KinematicPlant>(n, T);
      kinematic_->setState(q0);
      break;
  }
  int capacity = options_.max_steps;
  if (capacity == 0) {
    double total = task.approach_timeout + task.stabilize_duration;
    if (task.path) total += task.path->duration() + task.track_settle;
    capacity = static_cast<int>(std::ceil(total / T)) + 2;
  }
  log_.allocate(n, capacity);
  events_.reserve(4096);
  q_ = q0;
  qd_.setZero(n);
  cmd_.setZero(n);
  velocity_flagged_.assign(static_cast<std::size_t>(n), 0);
  controller_->reset(0.0);
}

Simulation::~Simulation() = default;

double Simulation::time() const { return step_ * options_.ode.period; }

void Simulation::addEvent(SimEventType type, int index, double value, bool fatal) {
  if (events_.size() < events_.capacity()) {
    events_.push_back({type, step_, index, value, fatal});
  } else {
    ++dropped_events_;  // never grow on the hot path
  }
}

void Simulation::stop(const char* reason) {
  if (!stopped_) {
    stopped_ = true;
    stop_reason_ = reason;  // allocates once, when the run ends: not on the normal path
  }
}

std::string Simulation::clearancePairName(int i) const {
  return controller_->kinematic().navigation().clearances().describe(i);
}

int Simulation::clearancePairCount() const { return controller_->kinematic().navigation().clearances().size(); }

bool Simulation::step() {
  if (finished_ || stopped_) return false;
  if (log_.size >= log_.capacity) {
    finished_ = true;
    return false;
  }
  const int n = model_.dof();
  const double t = time();

  // ---- sense
  switch (options_.plant) {
    case PlantKind::Ode: {
      q_ = ode_->q();
      qd_ = ode_->qd();
      const ForceSensorReading& s = ode_->forceSensor();
      force_ = s.force;
      normal_force_ = s.normal_force;
      penetration_ = s.penetration;
      break;
    }
    case PlantKind::DoubleIntegrator:
      q_ = double_integrator_->q();
      qd_ = double_integrator_->qd();
      break;
    case PlantKind::Kinematic:
      q_ = kinematic_->q();
      qd_ = kinematic_->qd();
      break;
  }

  // ---- control
  const auto t0 = std::chrono::steady_clock::now();
  const TaskDiagnostics* diag;
  if (options_.controller == ControllerKind::Dynamic) {
    diag = &controller_->step(t, q_, qd_, force_, cmd_);
  } else {
    diag = &controller_->stepKinematic(t, q_, cmd_);
  }
  const auto t1 = std::chrono::steady_clock::now();
  const NavigationEvaluation& nav = controller_->navigation();
  const ClearanceQuery& cq = controller_->kinematic().navigation().clearances();

  const Eigen::Vector3d tool_point = model_.forwardKinematics(q_).translation();
  // Without contact physics (double integrator / kinematic plants) the force is that of
  // the same spring the ODE plant models, K_e times the penetration, along −N.
  if (options_.plant != PlantKind::Ode) {
    const BeltState bs = controller_->belt().state(tool_point);
    penetration_ = bs.penetration;
    normal_force_ = bs.penetration > 0.0 ? options_.ode.stiffness * bs.penetration : 0.0;
    force_ = -normal_force_ * bs.projection.normal;
  }

  // ---- log (column = step)
  const int k = log_.size;
  log_.time[k] = t;
  log_.phase[k] = static_cast<int>(diag->phase);
  log_.mode[k] = diag->mode == NavigationMode::A ? 0 : 1;
  log_.status[k] = static_cast<int>(diag->status);
  log_.q.col(k) = q_;
  log_.qd.col(k) = qd_;
  log_.q_d.col(k) = diag->q_d;
  log_.qd_d.col(k) = diag->qd_d;
  log_.tool.col(k) = tool_point;
  log_.target.col(k) = model_.forwardKinematics(diag->q_d).translation();
  log_.force.col(k) = force_;
  log_.normal_force[k] = normal_force_;
  log_.penetration[k] = penetration_;
  log_.h[k] = diag->h;
  log_.phi[k] = nav.phi;
  log_.V[k] = nav.V;
  log_.min_clearance[k] = nav.min_clearance;
  log_.min_clearance_pair[k] = nav.min_clearance_pair;
  log_.min_obstacle_clearance[k] =
      std::min(cq.minValue(ClearanceKind::BodyObstacle), cq.minValue(ClearanceKind::TipObstacle));
  log_.min_region_clearance[k] = cq.minValue(ClearanceKind::TipRegion);
  log_.min_surface_clearance[k] = cq.minValue(ClearanceKind::BodySurface);
  double margin = std::numeric_limits<double>::infinity(), ratio = 0.0;
  for (int i = 0; i < n; ++i) {
    margin = std::min(margin, std::min(q_[i] - model_.positionLower()[i], model_.positionUpper()[i] - q_[i]));
    ratio = std::max(ratio, std::abs(qd_[i]) / model_.velocityLimit()[i]);
  }
  log_.min_joint_limit_margin[k] = margin;
  log_.max_velocity_ratio[k] = ratio;
  const Eigen::VectorXi& sat = options_.controller == ControllerKind::Dynamic
                                   ? controller_->dynamic().diagnostics().saturated
                                   : controller_->kinematicOutput().saturated;
  int mask = 0;
  for (int i = 0; i < n && i < 30; ++i)
    if (sat[i] != 0) mask |= 1 << i;
  log_.saturated_mask[k] = mask;
  log_.xi_norm[k] =
      options_.controller == ControllerKind::Dynamic ? controller_->dynamic().diagnostics().xi_norm : 0.0;
  log_.controller_us[k] = std::chrono::duration<double, std::micro>(t1 - t0).count();
  log_.size = k + 1;

  // ---- events
  if (diag->phase_changed) addEvent(SimEventType::PhaseChange, static_cast<int>(diag->phase), t, false);
  if (diag->transition == ModeSwitch::Transition::EnteredBelt) {
    addEvent(SimEventType::ModeToB, -1, diag->h, false);
    if (mode_switch_step_ < 0) mode_switch_step_ = step_;
  } else if (diag->transition == ModeSwitch::Transition::LeftBelt) {
    addEvent(SimEventType::ModeToA, -1, diag->h, false);
  }
  if (mask != last_saturated_mask_) {
    int count = 0;
    for (int i = 0; i < n && i < 30; ++i) count += (mask >> i) & 1;
    addEvent(SimEventType::Saturation, mask, count, false);
    last_saturated_mask_ = mask;
  }
  if (contact_step_ < 0 && penetration_ > 0.0) {
    contact_step_ = step_;
    addEvent(SimEventType::FirstContact, -1, penetration_, false);
  }
  for (int i = 0; i < n; ++i) {
    const double r = std::abs(qd_[i]) / model_.velocityLimit()[i];
    if (r > 1.0 + 1e-9 && !velocity_flagged_[static_cast<std::size_t>(i)]) {
      velocity_flagged_[static_cast<std::size_t>(i)] = 1;  // first crossing per joint
      addEvent(SimEventType::VelocityLimit, i, r, false);
    }
    if (q_[i] < model_.positionLower()[i] || q_[i] > model_.positionUpper()[i]) {
      addEvent(SimEventType::JointLimit, i, q_[i], true);
      stop("a joint left its position limits");
    }
  }
  if (nav.min_clearance < 0.0) {
    addEvent(SimEventType::ClearanceViolation, nav.min_clearance_pair, nav.min_clearance, true);
    stop("a clearance became negative (body sphere or tip inside an obstacle, region or the surface)");
  }
  if (static_cast<int>(diag->status) != last_status_) {
    last_status_ = static_cast<int>(diag->status);
    if (diag->status != ControlStatus::Ok) addEvent(SimEventType::ControllerFault, last_status_, t, true);
  }
  if (diag->status == ControlStatus::NonFiniteInput) {
    addEvent(SimEventType::NonFinite, -1, t, true);
    stop("non-finite state");
  } else if (diag->status != ControlStatus::Ok) {
    stop("the controller left its valid set (see the controller_fault event and the log's status)");
  }
  if (diag->approach_timed_out) {
    addEvent(SimEventType::ApproachTimeout, -1, t, true);
    stop("the approach (mode A) did not reach the belt zone before approach_timeout");
  }

  // ---- actuate: hold the command for one period
  if (!stopped_) {
    switch (options_.plant) {
      case PlantKind::Ode: {
        ode_->step(cmd_);
        const int n_events = ode_->eventCount();
        for (int e = 0; e < n_events; ++e) {
          const PlantEvent& pe = ode_->event(e);
          if (pe.type == PlantEventType::NonFiniteState) {
            addEvent(SimEventType::NonFinite, -1, t, true);
            stop("the ODE plant produced a non-finite state");
          } else if (pe.type == PlantEventType::LinkLinkCollision) {
            // The covering spheres of links two apart overlap at the compact wrist; the
            // controller does not model self-collision, so it is reported once, not fatal.
            if (!self_contact_reported_) addEvent(SimEventType::Collision, static_cast<int>(pe.type), pe.depth, false);
            self_contact_reported_ = true;
          } else {
            addEvent(SimEventType::Collision, static_cast<int>(pe.type), pe.depth, options_.stop_on_collision);
            if (options_.stop_on_collision) stop("collision in the plant (a link or the tip touched an obstacle or the surface)");
          }
        }
        break;
      }
      case PlantKind::DoubleIntegrator:
        double_integrator_->step(controller_->dynamic().diagnostics().y);
        break;
      case PlantKind::Kinematic:
        kinematic_->step(cmd_);
        break;
    }
  }
  ++step_;
  if (diag->phase == TaskPhase::Done && !stopped_) finished_ = true;
  return !(finished_ || stopped_);
}

void Simulation::run(const std::function<void(int, int)>& progress) {
  while (step()) {
    if (progress && step_ % 400 == 0) progress(step_, log_.capacity);
  }
  if (progress) progress(step_, log_.capacity);
}

}  // namespace surfctl
