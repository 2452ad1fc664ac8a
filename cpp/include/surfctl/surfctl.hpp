#pragma once
// The whole embeddable library in one include, layer by layer from the bottom up
// (docs/architecture.md). Programs that need one layer can include its headers alone.

// model
#include "surfctl/model/format.hpp"
#include "surfctl/model/robot_data.hpp"
#include "surfctl/model/robot_model.hpp"

// geometry
#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/body_sphere.hpp"
#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/geometry/clearance_value.hpp"
#include "surfctl/geometry/bspline_basis.hpp"
#include "surfctl/geometry/bspline_surface.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/ellipsoid_obstacle.hpp"
#include "surfctl/geometry/mesh_path.hpp"
#include "surfctl/geometry/mesh_sphere_covering.hpp"
#include "surfctl/geometry/normal_reach.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/geometry/surface.hpp"
#include "surfctl/geometry/surface_region.hpp"
#include "surfctl/geometry/translated_surface.hpp"
#include "surfctl/geometry/triangle_mesh.hpp"

// navigation
#include "surfctl/navigation/navigation_function.hpp"

// reference
#include "surfctl/reference/joint_trajectory.hpp"
#include "surfctl/reference/path_border.hpp"
#include "surfctl/reference/lift_start.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/reference/surface_ik.hpp"
#include "surfctl/reference/surface_path.hpp"
#include "surfctl/reference/lead_in_path.hpp"
#include "surfctl/reference/spline_path.hpp"
#include "surfctl/reference/contact_move.hpp"
#include "surfctl/reference/rate_aware_scaling.hpp"
#include "surfctl/reference/surface_route.hpp"
#include "surfctl/reference/touchdown.hpp"

// control
#include "surfctl/control/contact_speed_bound.hpp"
#include "surfctl/control/force_adaptation.hpp"
#include "surfctl/control/dynamic_controller.hpp"
#include "surfctl/control/kinematic_controller.hpp"
#include "surfctl/control/surface_task_controller.hpp"

// plant
#include "surfctl/plant/collision_broad_phase.hpp"
#include "surfctl/plant/double_integrator_plant.hpp"
#include "surfctl/plant/gyroscopic_torque.hpp"
#include "surfctl/plant/kinematic_plant.hpp"
#include "surfctl/plant/ode_plant.hpp"
#include "surfctl/plant/plant.hpp"
#include "surfctl/plant/plant_types.hpp"
#include "surfctl/plant/soft_contact.hpp"

// simulation
#include "surfctl/simulation/fault_injection.hpp"
#include "surfctl/simulation/log_digest.hpp"
#include "surfctl/simulation/log_fields.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "surfctl/simulation/simulation.hpp"

// scenario
#include "surfctl/scenario/paper_scenario.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/scenario/scenario_reader.hpp"
#include "surfctl/scenario/scenario_spec.hpp"
