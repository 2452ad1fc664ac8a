"""task.approach and [[task.moves]] (docs/navigation.md §4.2) from Python: the reader's messages
are the C++ reader's (tests/cpp/scenario/test_scenario_moves.cpp checks the same strings), the
set-up plans a move around a region and refuses one into a region by name, and a nearest
approach lands at the surface point nearest the start, then moves in contact to the target
with every claim. The whole-run checks of a move around a region are in
tests/cpp/simulation/test_moves_in_contact.cpp."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

import surfctl
from surfctl import ScenarioError, load_scenario, parse_scenario
from surfctl.native.enums import TaskPhase
from surfctl.scenario.spec import MoveSpec, PathSpec, RegionSpec, Scenario

PAPER_TEXT = (Path(surfctl.__file__).parent / "data" / "paper.toml").read_text()
M = "[[task.moves]]\nto_s1s2 = [-1.0, 0.3]\n"


def variant(task_extra: str = "", moves: str = "") -> str:
    text = PAPER_TEXT
    if task_extra:
        text = text.replace("track_settle = 1.0", "track_settle = 1.0\n" + task_extra, 1)
    if moves:
        text = text.replace("[task.path]", moves + "\n[task.path]", 1)
    return text


def test_read_as_written_and_round_trip():
    s = parse_scenario(variant('approach = "nearest"', M + "hold = 0.5\nalpha = 0.4\nclearance_margin = 0.03\n"
                               "[[task.moves]]\nto_s1s2 = [-1.2, 0.2]"), source="variant.toml")
    assert s.task.approach == "nearest"
    assert s.task.moves == (MoveSpec((-1.0, 0.3), 0.5, 0.4, 0.03), MoveSpec((-1.2, 0.2), 1.0, 0.5, 0.02))
    assert Scenario.from_dict(s.to_dict()) == s
    paper = load_scenario("paper")
    assert paper.task.approach == "direct" and paper.task.moves == ()


@pytest.mark.parametrize("text, message", [
    (variant('approach = "sideways"'), "task.approach: got 'sideways', expected one of \"direct\", \"nearest\""),
    (variant("approach = 1"), "task.approach: got 1, expected one of \"direct\", \"nearest\""),
    (variant(moves="[[task.moves]]\nhold = 1.0"), "task.moves[0].to_s1s2: missing required field"),
    (variant(moves=M + "hold = -1.5"), "task.moves[0].hold: got -1.5, expected a number >= 0"),
    (variant(moves=M + "hold = 4000.5"), "task.moves[0].hold: got 4000.5 s, expected at most 3600 s"),
    (variant(moves=M + "alpha = 1.5"), "task.moves[0].alpha: got 1.5, expected a number in (0, 1]"),
    (variant(moves=M + "[[task.moves]]\nto_s1s2 = [-1.5]"),
     "task.moves[1].to_s1s2: got [-1.5] (1 entries), expected an array of 2 numbers"),
    (variant(moves=M + "speed = 2.0"), "task.moves[0].speed: unknown key; allowed keys in [task.moves[0]]: to_s1s2, "
     "hold, alpha, clearance_margin"),
    (variant(moves=M + "clearance_margin = -0.1"),
     "task.moves[0].clearance_margin: got -0.1, expected a number >= 0"),
    (variant("moves = 3"), "task.moves: got an integer, expected an array of tables ([[task.moves]])"),
])
def test_bad_values_have_the_cpp_messages(text, message):
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, source="variant.toml")
    assert str(info.value) == "variant.toml: " + message


def point_scenario(**task) -> Scenario:
    """The paper scenario without its path, a short stabilization, and `task`'s changes."""
    s = load_scenario("paper")
    return dataclasses.replace(s, task=dataclasses.replace(s.task, stabilize_duration=1.0, path=PathSpec(), **task))


def test_a_move_across_a_region_is_planned_around_it_and_one_into_a_region_is_refused():
    s = point_scenario()
    plain = surfctl.Simulation(s)
    t = np.asarray(plain.target.params)
    to, mid = t - np.array([0.46, 0.0]), t - np.array([0.23, 0.0])
    centre = np.asarray(plain.surface.point(*mid)) - 0.02 * np.asarray(plain.surface.normal(*mid))
    s = dataclasses.replace(s, regions=s.regions + (RegionSpec(tuple(centre), 0.07),),
                            task=dataclasses.replace(s.task, moves=(MoveSpec(tuple(to), 0.5),)))
    sim = surfctl.Simulation(s)
    assert len(sim.plan.moves) == 1
    route = sim.moves[0]["route"]
    assert route.grid_nodes > 0 and len(route.path.waypoints) > 2  # not the straight segment
    # The region's clearance along the route, sampled independently of the planner.
    region = sim.scene.regions[3]
    delta = sim.belt.delta
    worst = min(np.linalg.norm(np.asarray(sim.belt.tip_center_at(*route.path.params(u), delta)) - region.center)
                - region.radius - sim.scene.tip_radius for u in np.linspace(0.0, 1.0, 2001))
    assert worst >= 0.02
    assert sim.moves[0]["lifted"].min_clearance >= 0.02
    inside = tuple(plain.surface.project(np.asarray(s.regions[1].center)).params)
    with pytest.raises(ScenarioError) as info:
        surfctl.Simulation(dataclasses.replace(s, task=dataclasses.replace(s.task, moves=(MoveSpec(inside, 0.5),))))
    assert info.value.field == "task.moves[0]" and "region 1" in str(info.value)
    with pytest.raises(ScenarioError, match="task.approach: got 'sideways', expected one of"):
        surfctl.Simulation(point_scenario(approach="sideways"))


def test_nearest_lands_near_the_start_then_moves_to_the_target():
    s = point_scenario(approach="nearest", start_tool_position=(0.62, -0.32, 0.0))
    sim = surfctl.Simulation(s)
    start_tip = np.asarray(sim.model.forward_kinematics(sim.q0))[:3, 3]
    nearest = np.asarray(sim.surface.project(start_tip).point)
    assert np.linalg.norm(np.asarray(sim.surface.point(*sim.landing.params)) - nearest) <= 1e-6
    assert [m["field"] for m in sim.moves] == ["task.approach"]
    log = sim.run()
    summary = surfctl.summarize(log, s)
    assert summary["passed"], [c for c in summary["claims"] if c["status"] == "fail"]
    phase = np.asarray(log.phase)
    tool, target = np.asarray(log.tool), np.asarray(log.target)
    last_stabilize = np.flatnonzero(phase == TaskPhase.STABILIZE)[-1]
    moving = np.flatnonzero(phase == TaskPhase.MOVE)
    landing_tip = np.asarray(sim.belt.tip_center_at(*sim.landing.params, sim.belt.delta))
    target_tip = np.asarray(sim.belt.tip_center_at(*sim.target.params, sim.belt.delta))
    assert np.linalg.norm(tool[last_stabilize] - landing_tip) <= 0.002  # it stabilized at the nearest point
    assert np.linalg.norm(tool[moving[-1]] - target_tip) <= 0.002      # then reached the target
    force = np.asarray(log.normal_force)[moving]
    assert np.max(np.abs(force - s.task.desired_force)) <= 0.1 * s.task.desired_force
    assert sim.contact_step is not None and sim.contact_step <= 190  # measured 168 (the soft touch-down from above the landing); the direct approach: 934


def test_nearest_on_the_paper_scenario_is_refused_after_re_planning_around_the_body():
    # The C++ set-up gives the same message (MovesInContact.NearestApproachIsRefusedWhereTheArmCannotMakeTheMove):
    # both call plan_contact_move, which re-plans around where the forearm came under O1.
    with pytest.raises(ScenarioError) as info:
        surfctl.Simulation(point_scenario(approach="nearest"))
    text = str(info.value)
    assert info.value.field == "task.approach"
    assert "cannot be planned: no route in contact" in text
    assert "enclosed by region 0, region 2, the arm's body ('link5/" in text
    assert "x obstacle 0' at (s1, s2) = " in text and "(after 3 re-plans around the arm's body" in text


def test_plan_contact_move_reports_its_re_plans_and_keep_outs():
    sim = surfctl.Simulation(point_scenario(moves=(MoveSpec((-1.0, 0.3), 0.5),)))
    move = sim.moves[0]
    assert move["replans"] == 0 and list(move["keep_outs"]) == []
    with pytest.raises(ValueError, match="max_replans = -1, expected >= 0"):
        surfctl._core.plan_contact_move(sim.model, sim.scene, sim.belt, sim.target.params, (-1.0, 0.3), sim.q_target,
                                        surfctl._core.ContactMoveOptions(max_replans=-1))
