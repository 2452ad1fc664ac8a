"""The start of the lifted reference (docs/reference.md, "The start of the lifted path"): the IK's
choice when it lifts, else another of its candidates or a 2π-equivalent; a path that no
configuration family keeps inside the margins is still refused, naming the joint and u."""
import copy
import math

import numpy as np
import pytest

import surfctl
from surfctl import _core
from surfctl.errors import ScenarioError
from surfctl.scenario.read_scenario import read_scenario


def _campaign_case(paper_dict, surface, task):
    """paper.toml with a campaign's surface and task (bench/campaign.py, seed 7): no obstacles or regions."""
    data = copy.deepcopy(paper_dict)
    data.pop("obstacles", None)
    data.pop("regions", None)
    data["surface"] = surface
    data["task"].update(task, approach_timeout=20.0, stabilize_duration=2.0, track_settle=0.5)
    return read_scenario(data, name="lift-start")


@pytest.fixture
def winding_case(paper_dict):
    """campaign-7-186-plane: the IK's choice has q5 = -2.85, and its lifting drifts into j5's margin."""
    return _campaign_case(paper_dict, {
        "type": "plane", "position": [-0.021791973695375822, -0.08617128852827197, 0.03031874955883493],
        "rpy": [1.4333960871256382, 0.287857939660857, 0.0317604997719117],
        "half_extents": [0.4697038856587221, 0.41395927385622533],
        "stiffness": 8999.631938864588, "damping": 2.3132845860196185, "friction": 0.0}, {
        "start_tool_position": [-0.2854522881633963, -0.3270301603978238, 0.018403982069865737],
        "target": [-0.07356597706824472, -0.07494827517731949, 0.1425421640388474],
        "desired_force": 2.6894899672395667, "delta": 0.01891580724917981,
        "path": {"type": "ellipse", "start_at_target": True, "start_angle": 5.224443260899315,
                 "radii_s1s2": [0.07814296636760074, 0.037613914064446974], "alpha": 0.5}})


@pytest.fixture
def no_family_case(paper_dict):
    """campaign-7-013-sphere: the tool pose alone forces the elbow (j4) into its margin."""
    return _campaign_case(paper_dict, {
        "type": "sphere", "center": [-0.020030612710949882, -0.04224534276489972, 0.02631809514014813],
        "radius": 0.2696618482436981, "stiffness": 76.90543264998638, "damping": 3.625569461601028,
        "friction": 0.0}, {
        "start_tool_position": [-0.3789232328274562, -0.2602378934843615, -0.17731466967644607],
        "target": [-0.1487589427283827, -0.26225508126908953, -0.061671929365179706],
        "desired_force": 1.3421452394332347, "delta": 0.031740670618829445,
        "path": {"type": "raster", "start_at_target": True, "width_s1": 0.10630610255291957,
                 "height_s2": 0.1566322329794801, "passes": 2, "alpha": 0.5}})


def test_a_path_refused_only_through_a_winding_lifts(winding_case):
    sim = surfctl.Simulation(winding_case)
    q_ik = np.asarray(sim.target.q)
    # The IK's own choice is refused at j5; the same pose with q5 + 2π lifts with the plain options.
    opts = _core.PathLiftingOptions(alpha=0.5, sample_period=winding_case.plant.period)
    with pytest.raises(RuntimeError, match=r"joint j5 margin"):
        _core.lift_path_detailed(sim.model, sim.scene, sim.belt, sim.path, q_ik, opts)
    turned = q_ik.copy()
    turned[4] += 2 * math.pi
    assert _core.lift_path_detailed(sim.model, sim.scene, sim.belt, sim.path, turned, opts).min_joint_margin >= 0.7
    # The built scenario lifts from another start, with every margin kept, and approaches it.
    assert sim.lifted.min_joint_margin >= 0.5
    assert sim.lifted.min_clearance >= 0.02
    assert not np.array_equal(sim.q_target, q_ik)
    np.testing.assert_allclose(np.asarray(sim.lifted.trajectory.q)[0], sim.q_target, atol=1e-6)
    np.testing.assert_allclose(np.asarray(sim.model.forward_kinematics(sim.q_target))[:3, 3],
                               np.asarray(sim.model.forward_kinematics(q_ik))[:3, 3], atol=1e-8)
    assert np.asarray(sim.plan.q_target).tolist() == sim.q_target.tolist()


def test_the_start_choice_is_the_core_function(winding_case):
    """Simulation and the C++ builder call the same chooseLiftStart: its start is the approach's goal."""
    sim = surfctl.Simulation(winding_case)
    chosen = _core.choose_lift_start(sim.model, sim.scene, sim.belt, sim.path, _core.lift_start_candidates(sim.target),
                                     sim.q0, _core.PathLiftingOptions(alpha=0.5,
                                                                      sample_period=winding_case.plant.period))
    assert not chosen.first_choice and chosen.limit_guard and chosen.starts_tried > 2
    assert np.asarray(chosen.q0).tolist() == sim.q_target.tolist()
    assert chosen.lifted.duration == sim.lifted.duration


def test_a_path_no_family_keeps_is_refused_naming_the_joint_and_u(no_family_case):
    with pytest.raises(ScenarioError, match=r"no start of the lifted reference keeps the margins: \d+ starts tried"
                                            r".*at u = 0\.4\d+: joint j4 margin") as err:
        surfctl.Simulation(no_family_case)
    assert err.value.field == "task.path"


def test_the_paper_lifts_from_the_ik_choice():
    sim = surfctl.Simulation(surfctl.load_scenario("paper"))
    assert sim.q_target.tolist() == np.asarray(sim.target.q).tolist()
