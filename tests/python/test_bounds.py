"""Bounds on every number a scenario gives (docs/bad-input.md): plant.period, plant.substeps,
plant.quick_step_iterations, the gains k1, pi2, kappa, surface.stiffness, and the contact the
ODE sub-step cannot resolve (ω·h). The C++ reader gives the same messages
(tests/cpp/scenario/test_scenario_reader.cpp, ScenarioReader.BoundsOnEveryNumber)."""
import copy
import dataclasses
import math
import warnings

import pytest

from surfctl import ScenarioError, Simulation, load_scenario
from surfctl.scenario import setup_checks
from surfctl.scenario.loading import scenario_from_dict

PAPER = load_scenario("paper")


def _error(paper_dict, table, key, value):
    data = copy.deepcopy(paper_dict)
    data.setdefault(table, {})[key] = value
    with pytest.raises(ScenarioError) as info:
        scenario_from_dict(data, source="test.toml")
    return info.value


@pytest.mark.parametrize("table,key,value,expected", [
    ("plant", "substeps", 100000000, "got 100000000, expected an integer in [1, 1000]"),
    ("plant", "quick_step_iterations", 5000, "got 5000, expected an integer in [1, 1000]"),
    ("plant", "period", 1.0, "got 1.0, expected a number in [0.0001, 0.1]"),
    ("plant", "period", 1e-5, "got 1e-05, expected a number in [0.0001, 0.1]"),
    ("plant", "gyroscopic", "explicit", "got 'explicit', expected one of \"midpoint\", \"ode_implicit\""),
    ("controller", "k1", 5000.0, "got 5000.0, expected a number in (0, 1000]"),
    ("controller", "pi2", 2000.0, "got 2000.0, expected a number in (0, 1000]"),
    ("controller", "kappa", 50.0, "got 50.0, expected a number in (0, 20]"),
    ("surface", "stiffness", 1e12, "got 1000000000000.0, expected a number in (0, 1e9] N/m"),
])
def test_out_of_bounds_values_are_named(paper_dict, table, key, value, expected):
    err = _error(paper_dict, table, key, value)
    assert err.field == f"{table}.{key}", str(err)
    assert expected in str(err), str(err)


@pytest.mark.parametrize("table,key,value", [
    ("plant", "substeps", 1000), ("plant", "period", 0.1), ("plant", "period", 1e-4),
    ("controller", "k1", 1000.0), ("controller", "kappa", 20.0), ("surface", "stiffness", 1e9),
])
def test_values_at_the_bounds_are_read(paper_dict, table, key, value):
    data = copy.deepcopy(paper_dict)
    data[table][key] = value
    scenario = scenario_from_dict(data, source="test.toml")
    assert getattr(getattr(scenario, table), key) == value


def _with_stiffness(k):
    return dataclasses.replace(PAPER, surface=dataclasses.replace(PAPER.surface, stiffness=k),
                               task=dataclasses.replace(PAPER.task, path=dataclasses.replace(PAPER.task.path,
                                                                                              type="none")))


def test_contact_omega_h_of_the_paper_is_small():
    sim = Simulation(_with_stiffness(PAPER.surface.stiffness))
    wh, omega, m_eff, h = setup_checks.contact_omega_h(sim.scenario, sim.model, sim.surface, sim.q_target)
    assert h == pytest.approx(PAPER.plant.period / PAPER.plant.substeps)
    assert 0.0 < m_eff < 50.0 and omega == pytest.approx(math.sqrt(PAPER.surface.stiffness / m_eff))
    assert wh < 0.02  # measured 0.0117 with the paper's one sub-step of 2.5 ms; the set-up accepts ≤ 0.5


def test_a_contact_the_sub_step_cannot_resolve_is_refused_by_name():
    with pytest.raises(ScenarioError) as info:
        Simulation(_with_stiffness(1e8))
    assert info.value.field == "surface.stiffness"
    assert "expected omega*h <= 0.5" in str(info.value) and "plant.substeps" in str(info.value)


def test_an_under_resolved_contact_is_warned_about():
    sim = Simulation(_with_stiffness(PAPER.surface.stiffness))
    _, _, m_eff, h = setup_checks.contact_omega_h(sim.scenario, sim.model, sim.surface, sim.q_target)
    k = m_eff * (0.3 / h) ** 2  # ω·h = 0.3: between the warning (0.2) and the refusal (0.5)
    with pytest.warns(UserWarning, match=r"surface.stiffness = .*omega\*h = 0.3"):
        Simulation(_with_stiffness(k))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Simulation(_with_stiffness(m_eff * (0.1 / h) ** 2))  # ω·h = 0.1: silent


@pytest.mark.parametrize("table,key", [("controller", "field_rate"), ("controller", "cross_term"),
                                       ("plant", "gyroscopic"), ("controller", "nav_form")])
def test_a_choice_changed_in_code_is_refused_by_name(table, key):
    # A spec changed with dataclasses.replace has not been through the reader; the builders
    # would map an unknown string to a default (scenario_builder.cpp's checkChoices is the C++ twin).
    part = dataclasses.replace(getattr(PAPER, table), **{key: "bogus"})
    with pytest.raises(ScenarioError) as info:
        Simulation(dataclasses.replace(PAPER, **{table: part}))
    assert info.value.field == f"{table}.{key}", str(info.value)
    assert "got 'bogus', expected one of" in str(info.value)
