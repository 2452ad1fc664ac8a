"""Scenario files: the shipped paper scenario loads, and every validation error names its
field (dotted path), the value and what was expected."""
import copy
import math

import numpy as np
import pytest

import surfctl
from surfctl import ScenarioError, _core, _format, load_scenario, parse_scenario
from surfctl.scenario.build import build_belt, build_model, build_scene, build_surface
from surfctl.scenario.loading import scenario_from_dict

PAPER = load_scenario("paper")


def load_modified(base, edit):
    data = copy.deepcopy(base)
    edit(data)
    return scenario_from_dict(data, source="test.toml")


def expect_error(base, edit, field, *fragments):
    with pytest.raises(ScenarioError) as info:
        load_modified(base, edit)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.field == field, str(err)
    message = str(err)
    assert field in message
    for fragment in fragments:
        assert fragment in message, message
    return message


def _assert_read_as_written(spec, table, path):
    """Every key of a TOML table reached the spec field of its name, with its value (arrays as tuples)."""
    for key, value in table.items():
        if isinstance(value, dict):
            _assert_read_as_written(getattr(spec, key), value, f"{path}.{key}")
        else:
            assert getattr(spec, key) == (tuple(value) if isinstance(value, list) else value), f"{path}.{key}"


def test_paper_scenario_loads(paper_dict):
    s = load_scenario("paper")
    assert s.name == "paper" and s.source == str(surfctl.data_path("paper.toml"))
    for section in ("robot", "surface", "task", "controller", "plant", "sensor"):
        _assert_read_as_written(getattr(s, section), paper_dict[section], section)
    for name in ("obstacles", "regions"):
        assert len(getattr(s, name)) == len(paper_dict[name]) > 0
        for i, (spec, table) in enumerate(zip(getattr(s, name), paper_dict[name])):
            _assert_read_as_written(spec, table, f"{name}[{i}]")
    assert math.isclose(s.eps_d, paper_dict["task"]["desired_force"] / paper_dict["surface"]["stiffness"])
    assert s.surface.type == "ellipsoid" and s.task.path.type == "ellipse" and not s.task.path.start_at_target
    assert s.controller.type == "dynamic" and s.plant.type == "ode"
    # What the file leaves out takes the defaults; gains stay at the C++ defaults.
    assert s.robot.position_lower is None and s.task.path.laps == 1
    assert s.controller.k1 is None and s.controller.pi2 is None


def test_unknown_name_and_missing_file(tmp_path):
    with pytest.raises(ScenarioError, match="^scenario: got 'no_such_scenario': no shipped scenario of that name"):
        load_scenario("no_such_scenario")
    with pytest.raises(ScenarioError, match="^scenario: got .*missing.toml': no such file"):
        load_scenario(tmp_path / "missing.toml")
    with pytest.raises(ScenarioError, match="which is a directory"):
        load_scenario(tmp_path)


def test_missing_required_fields(paper_dict):
    expect_error(paper_dict, lambda d: d.pop("task"), "task", "missing")
    expect_error(paper_dict, lambda d: d["task"].pop("desired_force"), "task.desired_force", "missing")
    expect_error(paper_dict, lambda d: d["task"].pop("target"), "task.target", "missing")
    expect_error(paper_dict, lambda d: d["surface"].pop("semi_axes"), "surface.semi_axes", "missing")
    expect_error(paper_dict, lambda d: d["surface"].pop("type"), "surface.type", "missing")
    expect_error(paper_dict, lambda d: d["obstacles"][1].pop("center"), "obstacles[1].center", "missing")
    expect_error(paper_dict, lambda d: d["task"].pop("start_tool_position"), "task.start_tool_position",
                 "start_joints")


def test_unknown_keys_list_the_allowed_ones(paper_dict):
    msg = expect_error(paper_dict, lambda d: d["task"].update(desired_forces=2.0), "task.desired_forces",
                       "unknown key", "desired_force", "delta")
    assert "approach_timeout" in msg
    expect_error(paper_dict, lambda d: d.update(extra={}), "extra", "unknown key", "robot")
    expect_error(paper_dict, lambda d: d["controller"].update(gain=1.0), "controller.gain", "unknown key", "k1")
    expect_error(paper_dict, lambda d: d["task"]["path"].update(center=[0, 0]), "task.path.center", "unknown key",
                 "radii_s1s2")
    expect_error(paper_dict, lambda d: d["regions"][0].update(size=1.0), "regions[0].size", "unknown key", "radius")
    # Keys of another surface type are unknown for this one.
    expect_error(paper_dict, lambda d: d["surface"].update(half_length=1.0), "surface.half_length", "unknown key")


def test_wrong_types(paper_dict):
    expect_error(paper_dict, lambda d: d["task"].update(desired_force="2 N"), "task.desired_force", "'2 N'",
                 "expected a number")
    expect_error(paper_dict, lambda d: d["task"].update(desired_force=True), "task.desired_force", "expected a number")
    expect_error(paper_dict, lambda d: d["task"].update(target=d["task"]["target"][:2]), "task.target",
                 "expected an array of 3")
    expect_error(paper_dict, lambda d: d["task"].update(target=d["task"]["target"][0]), "task.target",
                 "expected an array")
    expect_error(paper_dict, lambda d: d["task"]["target"].__setitem__(1, "a"), "task.target[1]", "expected a number")
    expect_error(paper_dict, lambda d: d["plant"].update(substeps=2.5), "plant.substeps", "expected an integer")
    expect_error(paper_dict, lambda d: d["plant"].update(quick_step=1), "plant.quick_step", "true or false")
    expect_error(paper_dict, lambda d: d["plant"].update(type="mujoco"), "plant.type", "'mujoco'", '"ode"')
    expect_error(paper_dict, lambda d: d["controller"].update(nav_form="RK"), "controller.nav_form", '"rk"', '"paper"')
    expect_error(paper_dict, lambda d: d["controller"].update(cross_term=1), "controller.cross_term", '"standard"')
    message = expect_error(paper_dict, lambda d: d["controller"].update(field_rate="centered"),
                           "controller.field_rate", "'centered'")
    assert 'controller.field_rate: got \'centered\', expected one of "forward", "central"' in message  # the C++ text
    expect_error(paper_dict, lambda d: d["surface"].update(type="torus"), "surface.type", "'torus'", '"ellipsoid"')
    expect_error(paper_dict, lambda d: d.update(robot=[1]), "robot", "expected a table")


def test_nan_and_inf_rejected(paper_dict, paper_toml_with):
    expect_error(paper_dict, lambda d: d["task"].update(delta=float("nan")), "task.delta", "finite")
    expect_error(paper_dict, lambda d: d["surface"].update(stiffness=float("inf")), "surface.stiffness", "finite")
    expect_error(paper_dict, lambda d: d["obstacles"][0].update(center=[0.0, float("-inf"), 0.0]),
                 "obstacles[0].center[1]", "finite")
    # Through TOML's own nan/inf literals too.
    text = paper_toml_with("desired_force", "nan")
    with pytest.raises(ScenarioError, match=r"task\.desired_force.*finite"):
        parse_scenario(text)


def test_value_ranges(paper_dict):
    expect_error(paper_dict, lambda d: d["surface"].update(stiffness=0.0), "surface.stiffness", "got 0,", "> 0")
    expect_error(paper_dict, lambda d: d["surface"].update(stiffness=-5), "surface.stiffness", "> 0")
    expect_error(paper_dict, lambda d: d["task"].update(desired_force=0.0), "task.desired_force", "> 0")
    expect_error(paper_dict, lambda d: d["task"].update(desired_force=-2.0), "task.desired_force", "got -2,", "> 0")
    expect_error(paper_dict, lambda d: d["surface"]["semi_axes"].__setitem__(1, 0.0), "surface.semi_axes[1]", "> 0")
    expect_error(paper_dict, lambda d: d["regions"][2].update(radius=-0.1), "regions[2].radius", "> 0")
    expect_error(paper_dict, lambda d: d["surface"].update(damping=-1.0), "surface.damping", ">= 0")
    expect_error(paper_dict, lambda d: d["task"]["path"].update(alpha=1.5), "task.path.alpha", "(0, 1]")
    expect_error(paper_dict, lambda d: d["task"]["path"].update(lead_in=1.5), "task.path.lead_in", "got 1.5,",
                 "(0, 1]")
    expect_error(paper_dict, lambda d: d["task"]["path"].update(lead_in=-0.5), "task.path.lead_in", "got -0.5,",
                 "> 0")
    expect_error(paper_dict, lambda d: d["sensor"].update(seed=-1), "sensor.seed", ">= 0")
    # The C++ reader's message (ScenarioReader.OutOfRangeValueIsNamedWithTheValue).
    assert expect_error(paper_dict, lambda d: d["task"]["path"].update(time_scaling="fast"),
                        "task.path.time_scaling").endswith(
        "task.path.time_scaling: got 'fast', expected one of \"uniform\", \"rate_aware\"")
    assert load_modified(paper_dict, lambda d: d["task"]["path"].update(time_scaling="rate_aware")).task.path.time_scaling \
        == "rate_aware"


def test_delta_too_large_for_the_curvature(paper_dict):
    # The C++ BeltZone refuses 2 delta >= rho_m (the smallest radius of curvature); the error
    # names task.delta.
    delta = 0.6 * build_surface(PAPER.surface).min_radius_of_curvature()
    msg = expect_error(paper_dict, lambda d: d["task"].update(delta=delta), "task.delta", _format.number(delta),
                       "rho_m")
    assert "ValueError" not in msg


def _replaced(values, index, value):
    out = [float(v) for v in values]
    out[index] = value
    return out


def test_velocity_and_position_limit_overrides(paper_dict):
    model = build_model(PAPER)
    u_max, n = model.velocity_limits, model.dof
    expect_error(paper_dict, lambda d: d["robot"].update(velocity_limits=_replaced(u_max, 3, 0.0)),
                 "robot.velocity_limits[3]", "> 0")
    expect_error(paper_dict, lambda d: d["robot"].update(velocity_limits=_replaced(u_max, 1, -u_max[1])),
                 "robot.velocity_limits[1]", "> 0")
    expect_error(paper_dict, lambda d: d["robot"].update(velocity_limits=[float(v) for v in u_max[:2]]),
                 "robot.velocity_limits", f"expected {n}")
    lower, upper = ([float(v) for v in bound] for bound in model.position_limits)
    bad_upper = _replaced(upper, 2, lower[2])
    expect_error(paper_dict, lambda d: d["robot"].update(position_limits={"lower": lower, "upper": bad_upper}),
                 "robot.position_limits", "joint 2", "lower < upper")
    expect_error(paper_dict, lambda d: d["robot"].update(position_limits={"lower": lower}),
                 "robot.position_limits.upper", "missing")
    s = load_modified(paper_dict, lambda d: d["robot"].update(position_limits={"lower": lower, "upper": upper},
                                                             velocity_limits=[0.5] * n))
    assert s.robot.velocity_limits == (0.5,) * n


def test_start_and_consistency(paper_dict):
    def both(d):
        d["task"]["start_joints"] = [0.0] * 7
    expect_error(paper_dict, both, "task.start_joints", "one of the two")

    def joints(q):
        def edit(d):
            d["task"].pop("start_tool_position")
            d["task"]["start_joints"] = q
        return edit
    expect_error(paper_dict, joints([0.0] * 6), "task.start_joints", "expected 7")
    expect_error(paper_dict, joints([0.0, 2.0, 0, 0, 0, 0, 0]), "task.start_joints[1]", "joint limits")
    assert load_modified(paper_dict, joints([0.0] * 7)).task.start_joints == (0.0,) * 7
    expect_error(paper_dict, lambda d: d["controller"].update(type="kinematic"), "controller.type", "kinematic")
    expect_error(paper_dict, lambda d: d["robot"].update(urdf="/no/such/robot.urdf"), "robot.urdf", "does not exist")


def test_overrides_bring_the_matching_plant():
    s = load_scenario("paper")
    k = s.with_overrides(controller="kinematic")
    assert k.controller.type == "kinematic" and k.plant.type == "kinematic"
    d = k.with_overrides(plant="double_integrator")
    assert d.controller.type == "dynamic" and d.plant.type == "double_integrator"
    p = s.with_overrides(nav_form="paper", cross_term="paper", max_duration=1.5)
    assert (p.controller.nav_form, p.controller.cross_term, p.simulation.max_duration) == ("paper", "paper", 1.5)
    with pytest.raises(ScenarioError, match="controller.nav_form"):
        s.with_overrides(nav_form="nope")
    with pytest.raises(ScenarioError, match="controller.type"):
        s.with_overrides(plant="ode", controller="kinematic")


def test_path_variants(paper_dict):
    def raster(d):
        d["task"]["path"] = {"type": "raster", "start_at_target": True, "width_s1": 0.2, "height_s2": 0.1,
                             "passes": 3}
    s = load_modified(paper_dict, raster)
    assert s.task.path.type == "raster" and s.task.path.passes == 3
    expect_error(paper_dict, lambda d: d["task"]["path"].update(start_at_target=True), "task.path.center_s1s2",
                 "start_at_target")
    s = load_modified(paper_dict, lambda d: d["task"].update(path={"type": "none"}))
    assert s.task.path.type == "none"
    expect_error(paper_dict, lambda d: d["task"].update(path={"type": "none", "alpha": 0.5}), "task.path.alpha",
                 "unknown key")


def test_other_surface_types(paper_dict):
    def sphere(d):
        d["surface"] = {"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 0.3, "stiffness": 100.0}
    assert load_modified(paper_dict, sphere).surface.radius == 0.3

    def plane(d):
        d["surface"] = {"type": "plane", "position": [0, 0, 0], "half_extents": [0.5, 0.5], "stiffness": 50.0}
    assert load_modified(paper_dict, plane).surface.half_extents == (0.5, 0.5)
    assert load_modified(paper_dict, plane).surface.thickness == 0.2  # the slab behind it, by default

    def thick_plane(d):
        d["surface"] = {"type": "plane", "position": [0, 0, 0], "half_extents": [0.5, 0.5], "thickness": 0.4,
                        "stiffness": 50.0}
    thick = load_modified(paper_dict, thick_plane)
    assert thick.surface.thickness == 0.4
    from surfctl.scenario.build import build_surface
    assert build_surface(thick.surface).solid_half_thickness() == pytest.approx(0.2)


# --------------------------------------------------------------------------- bad input (issue 8, docs/bad-input.md)
# Checks that need the robot and the geometry: at load (setup_checks.check_geometry) or
# when the Simulation is set up (setup_checks.check_setup).
from surfctl.scenario import setup_checks  # noqa: E402



@pytest.fixture(scope="module")
def pressing_q():
    """A configuration of the paper's arm pressing at the paper's target (the tip centre
    tip_radius - eps_d inside the ellipsoid): the target's IK solution."""
    model = build_model(PAPER)
    surface = build_surface(PAPER.surface)
    target = _core.solve_surface_target(model, build_scene(PAPER, model, surface), build_belt(PAPER, surface),
                                        np.array(PAPER.task.target))
    return [float(q) for q in target.q]


def _above_base(dz):
    """A point dz above the paper's robot base (m)."""
    return [float(x) for x in np.add(PAPER.robot.base_position, [0.0, 0.0, dz])]


def _start_joints(q):
    def edit(d):
        d["task"].pop("start_tool_position")
        d["task"]["start_joints"] = list(q)
    return edit


def _both(*edits):
    def edit(d):
        for e in edits:
            e(d)
    return edit


def expect_setup_error(base, edit, field, *fragments):
    """The scenario loads, and building the Simulation raises a ScenarioError naming `field`."""
    scenario = load_modified(base, edit)
    with pytest.raises(ScenarioError) as info:
        surfctl.Simulation(scenario)
    err = info.value
    assert err.field == field, str(err)
    for fragment in (field,) + fragments:
        assert fragment in str(err), str(err)
    return str(err)


def test_start_joints_inside_an_obstacle_a_region_or_the_surface(paper_dict, pressing_q):
    # q = 0 is the arm straight up from its base.
    tip = [float(x) for x in np.asarray(build_model(PAPER).forward_kinematics(np.zeros(7)))[:3, 3]]
    assert load_modified(paper_dict, _start_joints([0.0] * 7)).task.start_joints == (0.0,) * 7
    expect_setup_error(paper_dict, _both(_start_joints([0.0] * 7),
                                         lambda d: d["obstacles"][1].update(center=_above_base(0.8))),
                       "task.start_joints", "x obstacle 1", "overlaps", "expected a collision-free start")
    expect_setup_error(paper_dict, _both(_start_joints([0.0] * 7),
                                         lambda d: d["regions"].append({"center": tip, "radius": 0.05})),
                       "task.start_joints", "tip x region 3", "expected a collision-free start")
    expect_setup_error(paper_dict, _start_joints(pressing_q), "task.start_joints", "tip centre", "from the surface",
                       "expected the tip outside the surface")


def test_start_tool_position_without_a_feasible_configuration(paper_dict):
    # Out of reach, inside an obstacle, inside the surface: the start IK refuses at set-up.
    expect_setup_error(paper_dict, lambda d: d["task"].update(start_tool_position=[2.5, 0.0, 0.0]),
                       "task.start_tool_position", "2.5", "no feasible start configuration")
    expect_setup_error(paper_dict, lambda d: d["task"].update(start_tool_position=list(PAPER.obstacles[0].center)),
                       "task.start_tool_position", "no feasible start configuration")
    expect_setup_error(paper_dict, lambda d: d["task"].update(start_tool_position=[0.3, -0.1, 0.1]),
                       "task.start_tool_position", "no feasible start configuration")


def test_target_off_the_surface_is_refused_beyond_the_tolerance(paper_dict):
    x, _, z = PAPER.task.target
    far = [x, -0.6, z]
    distance = abs(build_surface(PAPER.surface).signed_distance(far))
    assert distance > setup_checks.TARGET_TOLERANCE
    msg = expect_setup_error(paper_dict, lambda d: d["task"].update(target=far), "task.target",
                             _format.vector(far), f"{_format.number(distance, 4)} m from the surface",
                             f"within {setup_checks.TARGET_TOLERANCE:g} m of the surface")
    assert "closest surface point" in msg
    # Within the tolerance the target's closest surface point is used (documented projection).
    s = load_scenario("paper")
    surface = build_surface(s.surface)
    on = surface.project(list(s.task.target))
    off = [float(x) for x in (surface.point(*on.params) + 0.05 * surface.normal(*on.params))]
    sim_on = surfctl.Simulation(s)
    sim_off = surfctl.Simulation(load_modified(paper_dict, lambda d: d["task"].update(target=off)))
    assert sim_off.target.params == pytest.approx(sim_on.target.params, abs=1e-6)


def test_target_unreachable(paper_dict):
    # On the surface but on its far side (the base stands on the -y side): no feasible pressing configuration.
    assert PAPER.robot.base_position[1] < 0.0
    far_side = [0.0, PAPER.surface.semi_axes[1], 0.0]
    expect_setup_error(paper_dict, lambda d: d["task"].update(target=far_side), "task.target",
                       _format.vector(far_side), "no feasible target configuration")


def test_path_through_a_surface_region(paper_dict):
    def widened_from_the_target(d):  # the paper's loop started at the target, widened into region 0
        d["task"]["path"].pop("center_s1s2")
        d["task"]["path"].update(radii_s1s2=[0.6, 0.3], start_at_target=True, start_angle=0.0)
    expect_setup_error(paper_dict, widened_from_the_target, "task.path", "enters surface region 0", "re-plan the path")


def test_path_that_cannot_be_time_scaled_under_the_velocity_limits(paper_dict):
    # Without the check the lifting would try to sample ~1e7 s at 400 Hz (a hang / MemoryError).
    msg = expect_setup_error(paper_dict, lambda d: d["robot"].update(velocity_limits=[1e-6] * 7), "task.path",
                             "cannot be time-scaled under the velocity limits",
                             f"alpha = {_format.number(PAPER.task.path.alpha)}",
                             f"expected at most {setup_checks.MAX_PATH_DURATION:g} s")
    assert "needs T = " in msg
    expect_error(paper_dict, lambda d: d["task"]["path"].update(min_duration=1e5), "task.path.min_duration",
                 "100000", "at most 3600")


# The paper's loop: rate-aware (its own) estimated 18.578 s, lifted 18.58 s (rounded up to the
# period); uniform estimated 49.774 s, lifted 49.8875 s (2.3e-3 under: a node-wise estimate of
# the wrist's sharp peak of need near O1).
@pytest.mark.parametrize("time_scaling, rel", [("rate_aware", 5e-4), ("uniform", 3e-3)])
def test_path_duration_estimate_matches_the_lifting(paper_dict, time_scaling, rel):
    sim = surfctl.Simulation(load_modified(paper_dict, lambda d: d["task"]["path"].update(time_scaling=time_scaling)))
    T = setup_checks.path_duration_estimate(sim.scenario, sim.model, sim.lifted.q_nodes, sim.lifted.u_nodes)
    assert T == pytest.approx(sim.lifted.duration, rel=rel)


def test_obstacles_overlapping_the_surface_or_the_robot_base(paper_dict):
    expect_setup_error(paper_dict, lambda d: d["obstacles"][0].update(center=[0.5, -0.2, 0.1]), "obstacles[0]",
                       "(0.5, -0.2, 0.1)", "overlaps the surface", "expected an obstacle clear of the surface")
    # Entirely inside the solid ellipsoid.
    expect_setup_error(paper_dict, lambda d: d["obstacles"][0].update(center=[0.0, 0.0, 0.0]), "obstacles[0]",
                       "overlaps the surface")
    # Containing the base origin, or only touching the base link's collision spheres.
    expect_setup_error(paper_dict, lambda d: d["obstacles"][1].update(center=_above_base(0.0)), "obstacles[1]",
                       "contains the robot base 'base_link'", "expected an obstacle clear of the robot base")
    expect_setup_error(paper_dict, lambda d: d["obstacles"][1].update(center=_above_base(0.25),
                                                                      semi_axes=[0.05] * 3),
                       "obstacles[1]", "overlaps the robot base", "base_link/",
                       "expected an obstacle clear of the robot base")


def test_base_inside_the_surface(paper_dict):
    expect_setup_error(paper_dict, lambda d: d["robot"].update(base_position=[0.0, -0.1, -0.2]),
                       "robot.base_position", "(0, -0.1, -0.2)", "overlaps the surface",
                       "expected a base clear of the surface")


def test_obstacle_through_a_plane_patch(paper_dict):
    def plane(center):
        def edit(d):
            d["surface"] = {"type": "plane", "position": [0.3, -0.3, -0.6], "half_extents": [0.2, 0.2],
                            "stiffness": 100.0}
            d["obstacles"] = [{"center": center, "semi_axes": [0.05, 0.05, 0.05]}]
        return edit

    def check(center):
        s = load_modified(paper_dict, plane(center))
        model = build_model(s)
        surface = build_surface(s.surface)
        setup_checks.check_obstacles(s, model, surface, build_scene(s, model, surface))

    with pytest.raises(ScenarioError) as info:
        check([0.3, -0.3, -0.58])
    assert info.value.field == "obstacles[0]" and "overlaps the surface" in str(info.value)
    with pytest.raises(ScenarioError) as info:
        check([0.3, -0.3, -0.8])  # on the back of the patch's 0.2 m slab
    assert info.value.field == "obstacles[0]" and "overlaps the surface" in str(info.value)
    check([0.3, -0.3, -0.9])  # under the slab, clear of it: fine
    check([0.6, -0.3, -0.6])  # beside the patch, in its plane: fine


def test_run_lengths_are_bounded(paper_dict):
    expect_error(paper_dict, lambda d: d["task"].update(approach_timeout=1e9), "task.approach_timeout", "1e+09",
                 "control steps", "expected at most 10,000,000")
    expect_error(paper_dict, lambda d: d.setdefault("simulation", {}).update(max_duration=1e9),
                 "simulation.max_duration", "expected at most 10,000,000")


def test_too_many_laps_are_refused_at_set_up(paper_dict):
    paper_dict = copy.deepcopy(paper_dict)
    paper_dict["task"]["path"].pop("center_s1s2")  # laps repeat a loop that starts at the target (no lead-in)
    paper_dict["task"]["path"].update(start_at_target=True, start_angle=0.0, laps=10 ** 6)
    s = scenario_from_dict(paper_dict, source="inline")
    with pytest.raises(ScenarioError) as info:
        surfctl.Simulation(s)
    assert info.value.field == "task.path.laps"
    assert "expected at most 10,000,000" in str(info.value)
    paper_dict["task"]["path"]["laps"] = 0
    with pytest.raises(ScenarioError, match="task.path.laps"):
        scenario_from_dict(paper_dict, source="inline")


URDF_LINK = ('<link name="{0}"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
             'ixz="0" iyz="0"/></inertial></link>')
URDF_JOINT = ('<joint name="{0}" type="revolute"><parent link="{1}"/><child link="{2}"/><origin xyz="0 0 0.2"/>'
              '<axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="10"/>{3}</joint>')


def _urdf(tmp_path, name, links, joints):
    text = f'<robot name="{name}">' + "".join(URDF_LINK.format(n) for n in links) + "".join(
        URDF_JOINT.format(*j) for j in joints) + "</robot>"
    path = tmp_path / f"{name}.urdf"
    path.write_text(text)
    return str(path)


def test_urdf_that_is_not_a_serial_chain(paper_dict, tmp_path):
    def robot(urdf, base="base", tool="tool"):
        return lambda d: d["robot"].update(urdf=urdf, base_link=base, tool_link=tool)
    mimic = _urdf(tmp_path, "mimic", ["base", "a", "tool"],
                  [("j1", "base", "a", ""), ("j2", "a", "tool", '<mimic joint="j1"/>')])
    expect_error(paper_dict, robot(mimic), "robot.urdf", "joint 'j2' mimics joint 'j1'",
                 "expected independently actuated joints")
    two_parents = _urdf(tmp_path, "dag", ["base", "a", "tool"],
                        [("j1", "base", "a", ""), ("j2", "a", "tool", ""), ("j3", "base", "tool", "")])
    expect_error(paper_dict, robot(two_parents), "robot.urdf", "link 'tool' is the child of two joints",
                 "expected a tree")
    tree = _urdf(tmp_path, "tree", ["base", "a", "tool", "b"],
                 [("j1", "base", "a", ""), ("j2", "a", "tool", ""), ("jb", "a", "b", "")])
    expect_error(paper_dict, robot(tree, base="b"), "robot.tool_link", "is not below base link 'b'")


def test_cli_check_reports_set_up_errors(paper_toml_with, tmp_path, capsys):
    from surfctl.cli.main import main

    bad_path = tmp_path / "slow.toml"
    slow = "[" + ", ".join(["1e-6"] * 7) + "]"
    text = surfctl.data_path("paper.toml").read_text()
    bad_path.write_text(text.replace("[robot]\n", f"[robot]\nvelocity_limits = {slow}\n", 1))
    assert main(["check", str(bad_path)]) == 2
    err = capsys.readouterr().err
    assert "task.path" in err and "cannot be time-scaled" in err
    far = tmp_path / "far.toml"
    x, _, z = load_scenario("paper").task.target
    far.write_text(paper_toml_with("target", f"[{x!r}, -0.6, {z!r}]"))
    assert main(["check", str(far)]) == 2
    assert "task.target" in capsys.readouterr().err
