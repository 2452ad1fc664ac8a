"""A path that starts away from the target (docs/navigation.md §4.1): the lead-in the Python
builder lifts (the same as C++ buildScenario), its refusals, and the binding of LeadInPath.
The whole runs are in tests/cpp/simulation/test_tracking_from_a_distance.cpp; the paper's
run (whose path starts 0.19 m away) in test_paper_acceptance.py."""
import copy

import numpy as np
import pytest

from surfctl import ScenarioError, Simulation, _core
from surfctl.scenario.loading import scenario_from_dict


def _away(paper_dict, **path):
    d = copy.deepcopy(paper_dict)
    d["task"]["path"] = {"type": "ellipse", "center_s1s2": [-1.2, 0.4], "radii_s1s2": [0.15, 0.1], **path}
    d["task"]["stabilize_duration"] = 0.5
    return scenario_from_dict(d, source="away.toml")


def test_destination_path_is_the_path_at_the_tool_and_a_lead_in_elsewhere():
    path = _core.EllipsePath([-1.2, 0.4], [0.15, 0.1], 0.0, False)
    same = _core.destination_path(path, path.params(0.0), 0.3)
    assert isinstance(same, _core.EllipsePath)
    lead = _core.destination_path(path, [-0.7857, 0.3854], 0.3)
    assert isinstance(lead, _core.LeadInPath)
    assert np.allclose(lead.params(0.0), [-0.7857, 0.3854], atol=1e-15)
    assert np.array_equal(lead.params(0.5), path.params(0.5))
    assert lead.merge_fraction == 0.3 and lead.merged(0.1) < 1.0 and lead.merged(0.3) == 1.0
    assert np.allclose(lead.offset, np.array([-0.7857, 0.3854]) - path.params(0.0))
    with pytest.raises(ValueError, match=r"merge_fraction = 0(\.0)?, expected a value in \(0, 1\]"):
        _core.LeadInPath(path, [0.0, 0.0], 0.0)


def test_the_simulation_lifts_the_lead_in_and_targets_the_path(paper_dict):
    sim = Simulation(_away(paper_dict))
    assert isinstance(sim.path, _core.EllipsePath)           # the requested path: the tracking target
    assert isinstance(sim.plan.surface_path, _core.EllipsePath)
    q_first = sim.lifted.trajectory.sample(0.0)[0]
    assert np.allclose(q_first, sim.q_target, atol=1e-9)     # the reference starts where the arm stands


def test_a_second_lap_of_a_lead_in_is_refused(paper_dict):
    with pytest.raises(ScenarioError) as info:
        Simulation(_away(paper_dict, laps=2))
    assert info.value.field == "task.path.laps"
    assert "got 2 with a path that starts away from the target (its start (s1, s2) = (-1.05, 0.4)" in str(info.value)
    assert "expected 1 (the lead-in onto the path is run once)" in str(info.value)
