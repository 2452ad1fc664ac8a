"""Open surfaces through Python (docs/geometry.md, "Open surfaces"): the bindings of the solid's
σ, the border insets and the belt's border, and the set-up refusals of a target, path or
start within the border margin, with the messages the C++ builder gives
(tests/cpp/scenario/test_scenario_open_surfaces.cpp)."""
import copy
import math

import numpy as np
import pytest

import surfctl
from surfctl import ScenarioError, _core
from surfctl.scenario.loading import scenario_from_dict

from surface_matrix import scenario_dict


def _wall_pose():
    T = np.eye(4)
    c, s = math.cos(math.pi / 2), math.sin(math.pi / 2)
    T[:3, :3] = [[1, 0, 0], [0, c, -s], [0, s, c]]  # rpy (pi/2, 0, 0): normal -y
    T[:3, 3] = [0.0, -0.25, 0.0]
    return T


def test_plane_is_a_slab_with_a_border():
    plane = _core.Plane(_wall_pose(), 0.35, 0.3)
    assert plane.thickness == 0.2 and plane.solid_half_thickness() == pytest.approx(0.1)
    # In front of the patch: the height; past its edge, on the far side of its plane: positive.
    assert plane.signed_distance([0.0, -0.3, 0.0]) == pytest.approx(0.05)
    assert plane.signed_distance([0.5, -0.2, 0.0]) > 0.0
    e, grad = plane.border_insets([0.1, -0.3, 0.05])
    np.testing.assert_allclose(e, [0.25, 0.45, 0.25, 0.35], atol=1e-12)
    assert grad.shape == (4, 3)
    assert plane.distance_to_border([0.1, -0.3, 0.05]) == pytest.approx(math.hypot(0.25, 0.05))
    cyl = _core.Cylinder(np.eye(4), 0.2, 0.3)
    assert cyl.signed_distance([0.0, 0.0, 0.35]) == pytest.approx(0.05)  # beyond the cap, within the radius
    assert len(_core.Sphere([0, 0, 0], 0.3).border_insets([0, 0, 1])[0]) == 0


def test_belt_ends_at_the_lateral_margin():
    belt = _core.BeltZone(_core.Plane(_wall_pose(), 0.35, 0.3), 0.03, 0.02, 0.005)
    assert belt.lateral_margin == pytest.approx(0.05) and belt.border_margin == pytest.approx(0.08)
    on_level = [0.0, -0.25 - (0.015 - 0.03 - 0.02 + 0.005), 0.0]  # h = delta / 2 over the centre
    assert belt.state(on_level).region == _core.BeltRegion.INTERNAL_BELT
    near_edge = [0.32, on_level[1], 0.0]
    state = belt.state(near_edge)
    assert state.border_clearance == pytest.approx(0.35 - 0.32 - 0.05)
    assert state.region == _core.BeltRegion.OUTSIDE
    assert belt.border_problem([0.0, -0.25, 0.0]) == ""
    assert "inside the Plane's border" in belt.border_problem([0.3, -0.25, 0.0])
    with pytest.raises(ValueError, match="half the thickness"):
        _core.BeltZone(_core.Plane(_wall_pose(), 0.35, 0.3, 0.05), 0.03, 0.02, 0.005)


def _wall(paper_dict, edit=None):
    d = scenario_dict(paper_dict, "plane-wall", "stabilize")
    if edit:
        edit(d)
    return scenario_from_dict(d, source="wall.toml")


def _setup_error(scenario):
    with pytest.raises(ScenarioError) as info:
        surfctl.Simulation(scenario)
    return info.value


def test_border_margin_errors_name_the_field(paper_dict):
    err = _setup_error(_wall(paper_dict, lambda d: d["task"].update(target=[0.3, -0.25, 0.05])))
    assert err.field == "task.target"
    assert ("its closest surface point lies 0.05 m inside the Plane's border (negative: beyond it); "
            "expected at least the border margin 2*delta + eps_d = 0.08 m") in str(err)
    err = _setup_error(_wall(paper_dict, lambda d: d["task"].update(
        path={"type": "ellipse", "start_at_target": True, "radii_s1s2": [0.3, 0.06]})))
    assert err.field == "task.path" and "leaves the Plane at u = " in str(err)
    err = _setup_error(_wall(paper_dict, lambda d: d["task"].update(
        path={"type": "ellipse", "start_at_target": True, "radii_s1s2": [0.2, 0.06]})))  # to x = -0.3
    assert err.field == "task.path" and "comes within 0.05 m of the Plane's border at u = 0." in str(err)
    err = _setup_error(_wall(paper_dict, lambda d: d["task"].update(start_tool_position=[0.36, -0.3, 0.0])))
    assert err.field == "task.start_tool_position"
    assert "the tip centre is 0.051 m from the Plane's border" in str(err)


def test_the_wall_scenario_sets_up(paper_dict):
    sim = surfctl.Simulation(_wall(paper_dict))
    assert sim.belt.border_margin == pytest.approx(0.08)
    # The start lies beyond the wall's -x edge: the approach passes over it.
    start = np.array(_wall(paper_dict).task.start_tool_position)
    assert sim.surface.border_insets(start)[0].min() < 0.0
    assert copy.deepcopy(paper_dict)["surface"]["type"] == "ellipsoid"  # the fixture is untouched


def test_a_path_off_a_closed_surfaces_parameters_is_not_called_a_border_problem():
    """An ellipse in (longitude, latitude) past the ellipsoid's pole: the message speaks of the
    parameter range and the pole, not of a border margin (a closed surface has no border)."""
    with pytest.raises(surfctl.ScenarioError) as info:
        surfctl.Simulation(surfctl.load_scenario("paper", overrides={"task.path.radii_s1s2": [0.4, 3.0]}))
    message = str(info.value)
    assert info.value.field == "task.path"
    assert "leaves the Ellipsoid's parameter range at u = " in message and "ends at a pole" in message
    assert "border" not in message and "Open surfaces" not in message
