"""The package is built in floors, one folder a floor (listed in surfctl/__init__.py): a
module imports only from lower floors and from the earlier modules of its own folder, so the
imports form no cycle and the scenario's data and its reading need no C++.

The folders and the imports are read from the sources (``ast``, module level and inside
functions alike), without importing anything."""
import ast
from pathlib import Path
from typing import Dict, List, Set, Tuple

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "python" / "surfctl"

#: Lowest floor first: (folder, its modules in one-way order). "" is the package root, whose
#: modules sit on the bottom floor (basics) or the top one (the package's names).
FLOORS: List[Tuple[str, List[List[str]]]] = [
    ("", [["_format", "errors"], ["_core"]]),   # numbers in messages, ScenarioError; the C++ extension
    ("native", [["enums", "models", "bspline_fit"]]),  # the C++ enums; the shipped robot and data; B-spline fitting
    ("scenario", [["spec"], ["toml_values"], ["read_faults", "overrides", "read_control_points"],
                  ["read_scenario"], ["build"], ["setup_checks"], ["loading"]]),  # TOML -> spec (no C++) -> objects
    ("run", [["log", "progress"], ["simulation", "summary"]]),  # the log; the runnable scenario; the claims
    ("report", [["plots"], ["robustness"]]),    # figures; the fault cases
    ("replay", [["scene"], ["page"]]),          # the scene's description; the 3-D replay page
    ("sweeps", [["variants"], ["run_variant"], ["engines", "results", "plot"], ["run_sweep"]]),
    ("cli", [["arguments"], ["sweep_command"], ["main"]]),  # argument checks, exit codes; surfctl sweep; the command
    ("top", [["__init__", "__main__"]]),        # the package's names; python -m surfctl
]
#: The modules of the package root that belong on the top floor.
TOP = {"__init__", "__main__"}


def module_name(path: Path) -> str:
    """"folder.module" for a file of a sub-package, "module" for one of the root."""
    rel = path.relative_to(PACKAGE).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__" and len(parts) > 1:
        parts[-1] = "__init__"
    return ".".join(parts)


def _sources() -> Dict[str, Path]:
    return {module_name(p): p for p in PACKAGE.rglob("*.py") if "data" not in p.relative_to(PACKAGE).parts}


def _modules() -> Set[str]:
    return set(_sources()) | {"_core"}


def _resolve(base: List[str], parts: List[str], names: List[str], modules: Set[str]) -> Set[str]:
    """The package modules named by `from <base + parts> import <names>`."""
    path = [p for p in base + parts if p]
    dotted = ".".join(path)
    if dotted in modules:
        return {dotted}
    found = set()
    for n in names:
        candidate = ".".join(path + [n])
        if candidate in modules:
            found.add(candidate)
        else:  # a name of a sub-package's or the root's __init__
            found.add(".".join(path + ["__init__"]) if path else "__init__")
    return found


def imports_of(source: str, modules: Set[str], module: str = "") -> Set[str]:
    """The package's modules that `source` (the module `module` of the package) imports."""
    folder = module.split(".")[:-1]
    found: Set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            parts = (node.module or "").split(".") if node.module else []
            names = [a.name for a in node.names]
            if node.level == 0:
                if parts and parts[0] == "surfctl":
                    found |= _resolve([], parts[1:], names, modules)
            else:
                if node.level - 1 > len(folder):
                    raise AssertionError(f"an import from outside the package: level {node.level} in {module}")
                base = folder[:len(folder) - (node.level - 1)]
                found |= _resolve(base, parts, names, modules)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "surfctl":
                    found |= _resolve([], parts[1:-1], parts[-1:], modules) if len(parts) > 1 else {"__init__"}
    return found


def import_graph() -> Dict[str, Set[str]]:
    modules = _modules()
    return {m: imports_of(p.read_text(encoding="utf-8"), modules, m) - {m} for m, p in _sources().items()}


def levels(floors=FLOORS) -> Dict[str, Tuple[int, int]]:
    """Every listed module's (floor, step within the floor)."""
    out = {}
    for f, (folder, groups) in enumerate(floors):
        for g, group in enumerate(groups):
            for m in group:
                out[m if folder in ("", "top") else f"{folder}.{m}"] = (f, g)
    return out


def layer_violations(graph: Dict[str, Set[str]], floors=FLOORS) -> List[str]:
    """Every import of a module of a higher floor or of the same or a later step of one's own
    floor, every module in no floor, and every folder that is not a floor."""
    level = levels(floors)
    for folder, _ in floors:  # a sub-package's __init__ sits at the start of its floor
        if folder not in ("", "top"):
            f = next(i for i, (name, _) in enumerate(floors) if name == folder)
            level.setdefault(f"{folder}.__init__", (f, -1))
    problems = [f"{m} is in no floor" for m in sorted(graph) if m not in level]
    for module, imported in sorted(graph.items()):
        for other in sorted(imported):
            if other not in level:
                problems.append(f"{module} imports {other}, which is in no floor")
            elif module in level and level[other] >= level[module]:
                problems.append(f"{module} {level[module]} imports {other} {level[other]}")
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


def test_every_module_imports_only_lower_floors():
    graph = import_graph()
    assert {"scenario.spec", "scenario.read_scenario", "scenario.build", "run.simulation", "cli.main"} <= set(graph)
    assert layer_violations(graph) == []


def test_the_folders_are_the_floors():
    folders = {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert folders == {folder for folder, _ in FLOORS if folder not in ("", "top")}
    root = {p.stem for p in PACKAGE.glob("*.py")}
    assert root == {m for folder, groups in FLOORS if folder in ("", "top") for g in groups for m in g} - {"_core"}


def test_the_package_has_no_import_cycle():
    assert find_cycle(import_graph()) == []


def test_the_spec_and_the_reading_need_no_cpp():
    graph = import_graph()
    for module in ("scenario.spec", "scenario.toml_values", "scenario.read_faults", "scenario.read_scenario",
                   "scenario.overrides", "scenario.read_control_points"):
        assert not {m for m in graph[module] if m == "_core" or m.startswith("native.")}, module


@pytest.mark.parametrize("module,source,expected", [
    ("run.simulation", "from .. import _core\nfrom ..scenario import setup_checks", {"_core", "scenario.setup_checks"}),
    ("run.simulation", "from ..scenario.spec import Scenario", {"scenario.spec"}),
    ("run.simulation", "from .log import Log", {"run.log"}),
    ("__init__", "from .run.log import Log", {"run.log"}),
    ("__init__", "from . import _core", {"_core"}),
    ("run.log", "from .. import Scenario", {"__init__"}),
    ("run.log", "import surfctl.scenario.build", {"scenario.build"}),
    ("run.log", "from surfctl.scenario.loading import load_scenario", {"scenario.loading"}),
    ("run.log", "def f():\n    from .simulation import Simulation\n", {"run.simulation"}),
    ("run.log", "import numpy\nfrom typing import Any", set()),
])
def test_imports_are_read_from_the_source(module, source, expected):
    modules = {"_core", "scenario.setup_checks", "scenario.spec", "scenario.build", "scenario.loading",
               "run.simulation", "run.log"}
    assert imports_of(source, modules, module) == expected


def test_the_checks_fail_on_an_upward_import_and_a_cycle():
    floors = [("", [["spec"]]), ("mid", [["build"], ["later"]]), ("top", [["simulation"]])]
    upward = {"spec": {"simulation"}, "mid.build": {"spec", "mid.later"}, "simulation": {"mid.build"}}
    assert layer_violations(upward, floors) == ["mid.build (1, 0) imports mid.later (1, 1)",
                                                "spec (0, 0) imports simulation (2, 0)"]
    assert find_cycle(upward) == ["mid.build", "spec", "simulation", "mid.build"]
    assert layer_violations({"spec": set(), "extra": set()}, floors) == ["extra is in no floor"]
    assert layer_violations({"mid.build": {"helpers"}}, floors) == ["mid.build imports helpers, which is in no floor"]
    assert find_cycle({"a": {"b"}, "b": set()}) == []
