"""Building the C++ objects of a scenario: every controller field of the spec reaches a
C++ parameter that exists, and a set field arrives with its value."""
import dataclasses

import surfctl
from surfctl import _core
from surfctl.scenario import build
from surfctl.scenario.spec import ControllerSpec

PAPER = surfctl.load_scenario("paper")
_CHOICES = {"type", "nav_form", "cross_term", "field_rate"}  # mapped to enums, not copied
_STRUCTS = {"force_adaptation"}  # switches a parameter struct of its own on (build_params)


def test_every_controller_field_maps_to_an_existing_cpp_parameter():
    tables = ((build.NAVIGATION_PARAMETERS, _core.NavigationParams()),
              (build.KINEMATIC_PARAMETERS, _core.KinematicControllerParams()),
              (build.DYNAMIC_PARAMETERS, _core.DynamicControllerParams()))
    mapped = [name for fields, _ in tables for name in fields]
    assert sorted(mapped) == sorted(f.name for f in dataclasses.fields(ControllerSpec) if f.name not in _CHOICES | _STRUCTS)
    for fields, params in tables:
        for attribute in fields.values():
            assert hasattr(params, attribute), attribute


def test_set_controller_fields_arrive():
    spec = dataclasses.replace(PAPER.controller, k1=7.0, kappa=3.0, pi2=11.0)
    p = build.build_params(dataclasses.replace(PAPER, controller=spec))
    assert (p.kinematic.k1, p.kinematic.navigation.kappa, p.pi2) == (7.0, 3.0, 11.0)
    central = build.build_params(dataclasses.replace(PAPER, controller=dataclasses.replace(spec, field_rate="central")))
    assert (p.field_rate, central.field_rate) == (_core.FieldRate.FORWARD, _core.FieldRate.CENTRAL)
    default = build.build_params(PAPER)
    assert default.kinematic.k1 == _core.KinematicControllerParams().k1  # unset: the C++ default
    assert default.period == PAPER.plant.period
