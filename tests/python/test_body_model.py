"""The body model (docs/geometry.md, "The body model"): collision geometry that cannot be used
is refused by link and file unless robot.allow_missing_collision, and then every report
says so; [[robot.body_spheres]] completes a mesh robot; a run with a hole never passes;
continuous joints are refused naming robot.position_limits; events name the links.
Robot variants are the shipped PA10 URDF with its text edited."""
import copy
import re

import numpy as np
import pytest

import surfctl
from surfctl import ScenarioError
from surfctl.scenario.build import build_model
from surfctl.cli.main import main
from surfctl.scenario.loading import scenario_from_dict
from surfctl.scenario.read_scenario import read_scenario
from surfctl.run.simulation import Simulation
from surfctl.run.summary import BODY_MODEL_NA, format_summary, summarize

MESH = '<geometry><mesh filename="package://surfctl_no_such_package/y.stl"/></geometry>'
PA10 = surfctl.data_path("pa10.urdf").read_text(encoding="utf-8")
_COLLISION_GEOMETRY = re.compile(r"(<collision[^>]*>(?:(?!</collision>).)*?)<geometry>.*?</geometry>", re.S)


def mesh_only() -> str:
    return _COLLISION_GEOMETRY.sub(lambda m: m.group(1) + MESH, PA10)


def partly_meshed() -> str:
    """link4's elbow cylinder replaced by a mesh; its forearm primitives stay."""
    head, tail = PA10.split('<collision name="link4_elbow">', 1)
    return head + '<collision name="link4_elbow">' + _COLLISION_GEOMETRY.sub(
        lambda m: m.group(1) + MESH, "<collision>" + tail, count=1)[len("<collision>"):]


def without_link4_collision() -> str:
    head, rest = PA10.split('<link name="link4">', 1)
    body, tail = rest.split("</link>", 1)
    return head + '<link name="link4">' + re.sub(r"<collision.*?</collision>", "", body, flags=re.S) + "</link>" + tail


def write(tmp_path, name, text):
    p = tmp_path / f"{name}.urdf"
    p.write_text(text, encoding="utf-8")
    return str(p)


def scenario(paper_dict, urdf=None, **robot):
    data = copy.deepcopy(paper_dict)
    if urdf is not None:
        data["robot"]["urdf"] = urdf
    data["robot"].update(robot)
    return scenario_from_dict(data, source="test.toml")


def error(paper_dict, urdf=None, **robot) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        scenario(paper_dict, urdf, **robot)
    return info.value


def test_the_shipped_pa10_is_complete():
    sim = Simulation(surfctl.load_scenario("paper").with_overrides(controller="kinematic", max_duration=0.1))
    report = sim.body_report
    assert report["complete"] and report["warning"] is None
    assert report["spheres"] == len(sim.scene.body_spheres) > 0
    assert report["links_without_geometry"] == ["tool_link"]  # a massless frame: not a hole
    link4 = next(l for l in report["links"] if l["link"] == "link4")
    assert link4["source"] == "collision" and link4["spheres"] > 0 and 0 < link4["overshoot"] < 0.05
    text = sim.describe_setup()
    assert "body model: complete" in text and "link4: " in text and "overshoot" in text and "WARNING" not in text


def test_a_mesh_robot_is_refused_by_link_and_file(paper_dict, tmp_path):
    urdf = write(tmp_path, "mesh_only", mesh_only())
    err = error(paper_dict, urdf)
    assert err.field == "robot"
    message = str(err)
    assert f"link 'base_link' ({urdf}): cannot use mesh 'package://surfctl_no_such_package/y.stl'" in message
    assert f"link 'link4' ({urdf}): cannot use 7 x mesh 'package://surfctl_no_such_package/y.stl': " in message  # counted, not repeated
    assert ("cannot use 7 x mesh 'package://surfctl_no_such_package/y.stl': unknown package 'surfctl_no_such_package' in 'package://surfctl_no_such_package/y.stl' (searched "
            "robot.package_paths, ROS_PACKAGE_PATH and the folders above the URDF); link 'link5'") in message
    assert "link 'link7'" in message and "[[robot.body_spheres]]" in message
    assert "robot.allow_missing_collision = true" in message


def test_a_partly_meshed_link_is_refused(paper_dict, tmp_path):
    urdf = write(tmp_path, "partly", partly_meshed())
    message = str(error(paper_dict, urdf))
    assert f"link 'link4' ({urdf}): only part of its collision geometry can be used; cannot use mesh" in message
    assert "link 'link3'" not in message


def test_a_link_with_mass_and_no_collision_is_refused(paper_dict, tmp_path):
    urdf = write(tmp_path, "no_link4", without_link4_collision())
    assert "link 'link4' (" + urdf + "): has mass but no collision geometry" in str(error(paper_dict, urdf))


def test_allow_missing_collision_says_so(paper_dict, tmp_path, capsys):
    urdf = write(tmp_path, "no_link4", without_link4_collision())
    s = scenario(paper_dict, urdf, allow_missing_collision=True).with_overrides(controller="kinematic",
                                                                                max_duration=0.05)
    sim = Simulation(s)
    assert not sim.body_report["complete"]
    assert sim.body_report["missing_links"] == ["link4"]
    text = sim.describe_setup()
    assert "WARNING: BODY MODEL INCOMPLETE: no collision model for link4; every clearance and collision claim " \
           "covers only the modelled links (robot.allow_missing_collision = true)" in text
    assert "link4: 0 spheres (none)  <- NOT MODELLED" in text
    summary = summarize(sim.run(), s)
    assert summary["body_model_complete"] is False
    assert summary["body_model"]["warning"].startswith("BODY MODEL INCOMPLETE")
    assert "WARNING: BODY MODEL INCOMPLETE" in format_summary(summary)


def test_explicit_spheres_complete_a_mesh_robot(paper_dict, tmp_path):
    reference = Simulation(surfctl.load_scenario("paper").with_overrides(controller="kinematic", max_duration=0.1))
    names = reference.model.link_names
    given = [{"link": names[b.link], "center": list(b.center), "radius": b.radius}
             for b in reference.scene.body_spheres]
    urdf = write(tmp_path, "mesh_given", mesh_only())
    s = scenario(paper_dict, urdf, body_spheres=given).with_overrides(controller="kinematic", max_duration=0.1)
    sim = Simulation(s)
    assert sim.body_report["complete"]
    assert {l["source"] for l in sim.body_report["links"]} == {"explicit", "none"}
    assert [(b.link, tuple(b.center), b.radius) for b in sim.scene.body_spheres] == \
        [(b.link, tuple(b.center), b.radius) for b in reference.scene.body_spheres]
    log = sim.run()
    assert len(log) > 0
    assert summarize(log, s)["body_model_complete"] is True


def test_explicit_sphere_errors_name_the_field(paper_dict):
    def field(spheres):
        return error(paper_dict, body_spheres=spheres).field
    ok = {"link": "link4", "center": [0.0, 0.0, 0.1], "radius": 0.06}
    assert field([dict(ok, link="no_link")]) == "robot.body_spheres[0].link"
    assert "expected a link of the chain (base_link, link1," in str(error(paper_dict, body_spheres=[dict(ok, link="x")]))
    assert field([ok, dict(ok, radius=-0.1)]) == "robot.body_spheres[1].radius"
    assert field([dict(ok, radius=0.0)]) == "robot.body_spheres[0].radius"
    assert field([dict(ok, center=[0.0, 0.0])]) == "robot.body_spheres[0].center"
    assert field([dict(ok, center=[0.0, 0.0, float("nan")])]) == "robot.body_spheres[0].center[2]"
    assert field([{"center": [0.0, 0.0, 0.0], "radius": 0.1}]) == "robot.body_spheres[0].link"
    assert field([dict(ok, r=1.0)]) == "robot.body_spheres[0].r"
    assert error(paper_dict, body_spheres={"link": "link4"}).field == "robot.body_spheres"
    assert error(paper_dict, allow_missing_collision=1).field == "robot.allow_missing_collision"
    # An explicit sphere replaces the covering of its link only.
    s = scenario(paper_dict, body_spheres=[ok], allow_missing_collision=True)
    body = surfctl.scenario.build.build_body_model(s, build_model(s))
    sources = {l.link: (l.source, l.spheres) for l in body.links}
    assert sources["link4"] == ("explicit", 1) and sources["link3"][0] == "collision"


def test_explicit_spheres_that_leave_geometry_outside_are_a_hole(paper_dict):
    """One 6 cm sphere for link4 leaves most of its primitives outside: refused naming the link
    and the distance (the C++ builder's words, test_scenario_attached_links.cpp); allowed, the
    reports carry the distance; the PA10's own covering given explicitly leaves nothing outside."""
    one = [{"link": "link4", "center": [0.0, 0.0, 0.1], "radius": 0.06}]
    message = str(error(paper_dict, body_spheres=one))
    assert "robot: the body model has holes: link 'link4' (pa10): its robot.body_spheres leave its collision " \
           "geometry up to " in message and " mm outside them" in message
    s = scenario(paper_dict, body_spheres=one, allow_missing_collision=True).with_overrides(controller="kinematic",
                                                                                          max_duration=0.05)
    sim = Simulation(s)
    link4 = next(l for l in sim.body_report["links"] if l["link"] == "link4")
    assert link4["missing"] and 0.09 < link4["uncovered"] < 0.11  # measured 98.1 mm
    assert f"link4: 1 spheres (explicit, geometry up to {link4['uncovered'] * 1000:.1f} mm outside the spheres)" \
        in sim.describe_setup()
    reference = Simulation(surfctl.load_scenario("paper").with_overrides(controller="kinematic", max_duration=0.1))
    names = reference.model.link_names
    given = [{"link": names[b.link], "center": list(b.center), "radius": b.radius}
             for b in reference.scene.body_spheres]
    s = scenario(paper_dict, body_spheres=given)
    body = surfctl.scenario.build.build_body_model(s, build_model(s))
    assert body.complete
    assert max(l.uncovered for l in body.links if l.source == "explicit") <= 1e-6


def test_passive_joint_position_errors_name_the_field(paper_dict):
    """The same words as the C++ reader and builder (test_scenario_attached_links.cpp)."""
    err = error(paper_dict, passive_joint_positions=3)
    assert err.field == "robot.passive_joint_positions"
    assert "robot.passive_joint_positions: got 3 (an integer), expected a table of joint name = position" in str(err)
    assert error(paper_dict, passive_joint_positions={"a": "x"}).field == "robot.passive_joint_positions.a"
    assert error(paper_dict, passive_joint_positions={"a": float("nan")}).field == "robot.passive_joint_positions.a"
    data = copy.deepcopy(paper_dict)
    data["robot"]["passive_joint_positions"] = {"b": 0.5, "a": 2}
    assert read_scenario(data).robot.passive_joint_positions == (("a", 2.0), ("b", 0.5))
    err = error(paper_dict, passive_joint_positions={"j1": 0.1})
    assert "robot.passive_joint_positions: joint 'j1' is not a passive joint of the model (passive joints: none)" \
        in str(err)


def test_no_false_pass_with_a_hole(paper_dict, tmp_path):
    """An obstacle that only link4 passes through: with link4's collision model removed the run
    cannot see it, so the clearance claims are n/a and the run does not pass."""
    base = surfctl.load_scenario("paper").with_overrides(controller="kinematic", max_duration=0.1)
    q0 = Simulation(base).q0
    model = build_model(base)
    centre = (np.asarray(model.link_pose(q0, "link4")) @ np.array([0.0, 0.0, 0.14, 1.0]))[:3]
    data = copy.deepcopy(paper_dict)
    data["task"].pop("start_tool_position")
    data["task"]["start_joints"] = [float(x) for x in q0]
    data["obstacles"].append({"center": [float(x) for x in centre], "semi_axes": [0.02, 0.02, 0.02]})
    # With the whole body the start is refused: the obstacle really is inside link4.
    with pytest.raises(ScenarioError, match="collision-free start"):
        Simulation(scenario_from_dict(copy.deepcopy(data), source="test.toml").with_overrides(
            controller="kinematic", max_duration=0.1))
    data["robot"]["urdf"] = write(tmp_path, "no_link4", without_link4_collision())
    data["robot"]["allow_missing_collision"] = True
    s = scenario_from_dict(data, source="test.toml").with_overrides(controller="kinematic", max_duration=0.1)
    sim = Simulation(s)
    summary = summarize(sim.run(), s)
    claims = {c["name"]: c for c in summary["claims"]}
    assert summary["min_obstacle_clearance"] > 0.0  # the modelled parts stay clear ...
    assert claims["min_obstacle_clearance"]["passed"] is False  # ... but that claims nothing about link4
    assert claims["min_obstacle_clearance"]["note"] == BODY_MODEL_NA
    assert claims["collisions"]["note"] == BODY_MODEL_NA
    assert "note" not in claims["max_joint_velocity_ratio"]
    assert summary["body_model_complete"] is False and summary["passed"] is False
    # The C++ RunSummary applies the same rule when told the body model is incomplete.
    cpp = sim.core.summary(s.task.desired_force, body_model_complete=False)
    assert [(c["name"], c["status"], c.get("note")) for c in cpp["claims"]] == \
        [(c["name"], c["status"], c.get("note")) for c in summary["claims"]]
    assert cpp["passed"] is False and cpp["body_model_complete"] is False
    whole = {c["name"]: c for c in sim.core.summary(s.task.desired_force, body_model_complete=True)["claims"]}
    assert whole["min_obstacle_clearance"]["status"] == "pass" and "note" not in whole["min_obstacle_clearance"]
    # The rule itself: the same log with a complete body model lets the claim pass.
    log = sim.log
    log.meta["body_model"] = dict(log.meta["body_model"], complete=True, warning=None)
    again = {c["name"]: c for c in summarize(log, s)["claims"]}
    assert again["min_obstacle_clearance"]["passed"] is True and "note" not in again["min_obstacle_clearance"]


def _continuous_j7() -> str:
    return PA10.replace('<joint name="j7" type="revolute">', '<joint name="j7" type="continuous">', 1)


def test_continuous_joints_are_refused_naming_the_limits(paper_dict, tmp_path):
    urdf = write(tmp_path, "continuous", _continuous_j7())
    err = error(paper_dict, urdf)
    assert err.field == "robot.position_limits"
    assert "joint 6 ('j7') is continuous and has no finite position limits; the navigation function needs them. " \
           "Set [robot.position_limits] lower = [...] and upper = [...]" in str(err)
    lower, upper = surfctl.pa10().position_limits
    s = scenario(paper_dict, urdf, position_limits={"lower": list(lower), "upper": list(upper)})
    assert build_model(s).position_limits[1][6] == upper[6]


def test_model_command_marks_continuous_joints_and_the_body(tmp_path, capsys):
    urdf = write(tmp_path, "continuous", _continuous_j7())
    assert main(["model", urdf, "base_link", "tool_link"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^j7 .*  continuous$", out, re.M), out
    assert "continuous joints (j7) have no position limits" in out
    assert "body model: complete" in out and "link4: " in out
    assert main(["model", write(tmp_path, "mesh", mesh_only()), "base_link", "tool_link"]) == 0
    out = capsys.readouterr().out
    assert "body model: INCOMPLETE" in out and "NOT MODELLED" in out and "cannot use mesh" in out

