"""The package is built as layers (listed in surfctl/__init__.py): a module imports only
modules of lower layers, so the imports form no cycle and the scenario's data and its
reading need no C++.

The imports are read from the sources with ``ast`` (module level and inside functions
alike), without importing anything."""
import ast
from pathlib import Path
from typing import Dict, List, Set

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "python" / "surfctl"

#: Lowest first. A module may import modules of the layers before its own, never of its own or later ones.
LAYERS: List[List[str]] = [
    ["_format", "errors"],              # how messages print numbers; ScenarioError
    ["spec"],                           # the scenario as plain frozen dataclasses
    ["toml_values"],                    # typed getters of TOML values, Table
    ["read_faults", "overrides", "read_control_points"],  # [faults], [force_monitor] -> spec; --set KEY=VALUE on the document; a B-spline's control grid
    ["read_scenario"],                  # a parsed TOML document -> Scenario
    ["_core"],                          # the C++ extension: nothing above reads C++ into a spec
    ["enums", "models", "bspline_fit"],  # the C++ enums as IntEnums; the shipped robot and data files; B-spline fitting
    ["build"],                          # spec -> _core objects
    ["setup_checks"],                   # checks that need the robot and the geometry
    ["loading", "sweep_variants"],      # load_scenario: read, then check; a sweep's variants
    ["log", "progress"],                # the log and its fields; the progress bar
    ["simulation"],                     # the runnable scenario
    ["summary", "plots", "replay_scene"],  # a run against the paper's claims; its figures; a replay's scene
    ["robustness", "replay", "sweep_run"],  # the fault cases; the 3-D replay page; one sweep variant, where a worker runs it
    ["sweep_engines", "sweep_results", "sweep_plot"],  # local processes or Dask; rows and files; sweep.png
    ["sweeps"],                         # surfctl.sweep: variants -> engine -> table
    ["sweep_cli"],                      # surfctl sweep
    ["cli"],                            # the surfctl command
    ["__init__", "__main__"],           # the package's names; python -m surfctl
]


def _modules() -> Set[str]:
    names = {p.stem for p in PACKAGE.glob("*.py")}
    return names | {"_core"}


def imports_of(source: str, modules: Set[str]) -> Set[str]:
    """The package's modules that `source` (a module of the package) imports."""
    found: Set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1 or (node.level == 0 and node.module and node.module.split(".")[0] == "surfctl"):
                parts = (node.module or "").split(".")
                if node.level == 0:
                    parts = parts[1:]
                if parts and parts[0]:
                    found.add(parts[0])
                else:  # from . import x: a module, or a name of the package itself
                    found |= {a.name if a.name in modules else "__init__" for a in node.names}
            elif node.level > 1:
                raise AssertionError(f"an import from outside the package: level {node.level}")
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "surfctl":
                    found.add(parts[1] if len(parts) > 1 else "__init__")
    return found


def import_graph() -> Dict[str, Set[str]]:
    modules = _modules()
    return {p.stem: imports_of(p.read_text(encoding="utf-8"), modules) - {p.stem} for p in PACKAGE.glob("*.py")}


def layer_violations(graph: Dict[str, Set[str]], layers: List[List[str]]) -> List[str]:
    """Every import of a module of the same or a higher layer, and every module in no layer."""
    level = {m: i for i, group in enumerate(layers) for m in group}
    problems = [f"{m} is in no layer" for m in sorted(graph) if m not in level]
    for module, imported in sorted(graph.items()):
        for other in sorted(imported):
            if other not in level:
                problems.append(f"{module} imports {other}, which is in no layer")
            elif module in level and level[other] >= level[module]:
                problems.append(f"{module} (layer {level[module]}) imports {other} (layer {level[other]})")
    return problems


def find_cycle(graph: Dict[str, Set[str]]) -> List[str]:
    """One import cycle as [a, b, ..., a], or [] when there is none."""
    state: Dict[str, int] = {}
    stack: List[str] = []

    def visit(m: str) -> List[str]:
        state[m] = 1
        stack.append(m)
        for n in sorted(graph.get(m, ())):
            if state.get(n) == 1:
                return stack[stack.index(n):] + [n]
            if n not in state:
                cycle = visit(n)
                if cycle:
                    return cycle
        stack.pop()
        state[m] = 2
        return []

    for m in sorted(graph):
        if m not in state:
            cycle = visit(m)
            if cycle:
                return cycle
    return []


def test_every_module_imports_only_lower_layers():
    graph = import_graph()
    assert {"spec", "read_scenario", "build", "simulation", "cli"} <= set(graph)  # the sources were found
    assert layer_violations(graph, LAYERS) == []


def test_the_package_has_no_import_cycle():
    assert find_cycle(import_graph()) == []


def test_the_spec_and_the_reading_need_no_cpp():
    graph = import_graph()
    for module in ("spec", "toml_values", "read_faults", "read_scenario"):
        assert "_core" not in graph[module], module


@pytest.mark.parametrize("source,expected", [
    ("from . import _core, setup_checks", {"_core", "setup_checks"}),
    ("from .spec import Scenario", {"spec"}),
    ("from . import Scenario", {"__init__"}),
    ("import surfctl.build", {"build"}),
    ("from surfctl.loading import load_scenario", {"loading"}),
    ("def f():\n    from .simulation import Simulation\n", {"simulation"}),
    ("import numpy\nfrom typing import Any", set()),
])
def test_imports_are_read_from_the_source(source, expected):
    assert imports_of(source, {"_core", "setup_checks", "spec", "build", "loading", "simulation"}) == expected


def test_the_checks_fail_on_an_upward_import_and_a_cycle():
    layers = [["spec"], ["build"], ["simulation"]]
    upward = {"spec": {"simulation"}, "build": {"spec"}, "simulation": {"build"}}
    assert layer_violations(upward, layers) == ["spec (layer 0) imports simulation (layer 2)"]
    assert find_cycle(upward) == ["build", "spec", "simulation", "build"]
    assert layer_violations({"spec": set(), "extra": set()}, layers) == ["extra is in no layer"]
    assert layer_violations({"build": {"helpers"}}, layers) == ["build imports helpers, which is in no layer"]
    assert find_cycle({"a": {"b"}, "b": set()}) == []
