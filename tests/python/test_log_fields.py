"""_core.log_fields(): the C++ table of the log's fields, which the log arrays follow."""
import numpy as np
import pytest

import surfctl
from surfctl import _core
from surfctl.run.simulation import Simulation


@pytest.fixture(scope="module")
def stepped():
    sim = Simulation(surfctl.load_scenario("paper").with_overrides(controller="kinematic", max_duration=0.1))
    for _ in range(10):
        assert sim.step()
    return sim


def test_table_lists_every_log_array_with_its_shape_and_dtype(stepped):
    fields = _core.log_fields()
    names = [f["name"] for f in fields]
    assert len(names) == len(set(names))
    assert set(names) == set(_core.Simulation.log_fields)
    core = stepped.core
    dof = stepped.model.dof
    for f in fields:
        assert set(f) == {"name", "dtype", "width", "unit", "doc"}
        assert f["doc"]
        a = core.log_array(f["name"])
        assert a.dtype == np.dtype(f["dtype"]), f["name"]
        if f["width"] == 1:
            assert a.shape == (10,), f["name"]
        else:
            assert a.shape == (10, dof if f["width"] == "dof" else f["width"]), f["name"]
