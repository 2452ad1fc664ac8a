"""[surface] type = "bspline" through the Python reader (docs/scenario-format.md): the panel
scenario, the grid from .csv and .npy files, and the errors, with the messages the C++ reader
gives (tests/cpp/scenario/test_scenario_bspline.cpp). The panel's run itself is checked in C++
(BSplineScenario.PanelRunMeetsEveryClaim) and by examples/04_bspline_panel.py in CI."""
import re

import numpy as np
import pytest

import surfctl
from surfctl import ScenarioError
from surfctl.scenario.loading import parse_scenario
from surfctl.native.models import data_path

PANEL = data_path("panel.toml").read_text(encoding="utf-8")


def _with_grid(replacement: str) -> str:
    return re.sub(r"control_points = \[\n.*?\n\]\n", replacement + "\n", PANEL, count=1, flags=re.S)


def _with(old: str, new: str) -> str:
    assert old in PANEL
    return PANEL.replace(old, new, 1)


def _error(text: str, base_dir=None) -> str:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, source="panel.toml", base_dir=base_dir)
    return str(info.value)


def test_the_panel_loads():
    s = surfctl.load_scenario("panel")
    assert s.surface.type == "bspline" and s.surface.degree == 3
    assert len(s.surface.control_points) == 5 and len(s.surface.control_points[0]) == 6
    assert s.surface.control_points[4][5] == (0.35, -0.16, 0.3)
    sim = surfctl.Simulation(s)  # builds: the set-up checks pass
    assert isinstance(sim.surface, surfctl.BSplineSurface)
    assert sim.surface.normal(0.5, 0.5) @ [0.0, -1.0, 0.0] > 0.99  # it faces the robot


@pytest.mark.parametrize("text,message", [
    (_with("degree = 3", "degree = 2"), "surface.degree: got 2, expected 3, 4 or 5"),
    (_with("degree = 3", 'degree = 3\ncontrol_points_file = "grid.csv"'),
     "surface.control_points: given with control_points_file, expected one of the two"),
    (_with_grid(""), "surface.control_points: missing required field (or control_points_file)"),
    (_with_grid("control_points = 5"),
     "surface.control_points: got 5 (an integer), expected an array of rows of [x, y, z] points"),
    (_with_grid("control_points = [5]"),
     "surface.control_points[0]: got 5 (an integer), expected an array of [x, y, z] points"),
    (_with_grid("control_points = [[[0.5, 1.5]]]"),
     "surface.control_points[0][0]: got [0.5, 1.5] (2 entries), expected an array of 3 numbers"),
    (_with_grid("control_points = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]]]"),
     "surface: BSplineSurface: control_points has 1 rows, expected at least degree + 1 = 4"),
    (_with("thickness = 0.2", "thickness = 0.2\nradius = 1.0"),
     "surface.radius: unknown key; allowed keys in [surface]: type, degree, control_points, control_points_file, "
     "flip_normal, thickness, stiffness, damping, friction"),
    (_with("thickness = 0.2 ", "thickness = -0.2 "), "surface.thickness: got -0.2, expected a number > 0"),
    (_with_grid('control_points_file = "missing.csv"'), 'surface.control_points_file: got "missing.csv": no such file'),
])
def test_errors_name_the_field(text, message):
    assert message in _error(text, base_dir=data_path("panel.toml").parent)


def test_the_grid_from_csv_and_npy_files(tmp_path):
    inline = surfctl.load_scenario("panel").surface.control_points
    grid = np.array(inline)
    lines = ["# one row of the grid per line: x, y, z of each point"]
    lines += [", ".join(repr(float(v)) for v in row.ravel()) for row in grid]
    (tmp_path / "grid.csv").write_text("\n".join(lines) + "\n")
    np.save(tmp_path / "grid.npy", grid)
    for name in ("grid.csv", "grid.npy"):
        s = parse_scenario(_with_grid(f'control_points_file = "{name}"'), source="panel.toml", base_dir=tmp_path)
        assert s.surface.control_points == inline and s.surface.control_points_file == name
    np.save(tmp_path / "f4.npy", np.zeros((4, 4, 3), dtype="<f4"))
    assert ('surface.control_points_file: got "f4.npy": an array of dtype \'<f4\' and shape (4, 4, 3), expected a '
            "C-order float64 ('<f8') array of shape (rows, cols, 3)") in _error(
                _with_grid('control_points_file = "f4.npy"'), tmp_path)
    (tmp_path / "bad.csv").write_text("0, 0, 0, 1, 0, 0\n0, 1, abc\n")
    assert "surface.control_points_file: got \"bad.csv\": line 2: 'abc' is not a number" in _error(
        _with_grid('control_points_file = "bad.csv"'), tmp_path)
    (tmp_path / "short.csv").write_text("0, 0, 0, 1, 0\n")
    assert "line 1 has 5 numbers, expected x, y, z for each point of the row (a multiple of 3)" in _error(
        _with_grid('control_points_file = "short.csv"'), tmp_path)
    (tmp_path / "grid.txt").write_text("")
    assert 'got "grid.txt": expected a .npy or .csv file' in _error(_with_grid('control_points_file = "grid.txt"'),
                                                                     tmp_path)
