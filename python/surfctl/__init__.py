"""surfctl: compliant surface tasks for redundant robot arms.

The C++ core lives in :mod:`surfctl._core`; this package re-exports its main types and
adds scenario files, the simulation wrapper with its logs, figures, the summary against
the paper's claims, and the command line.

The package is layered, one folder a floor; a module imports only from its own folder's
earlier modules and from lower floors (tests/python/test_package_layers.py checks it):

1. the package root: ``_format`` (numbers in messages), ``errors`` (ScenarioError), ``_core`` (the C++ extension)
2. ``native/``: ``enums`` (the C++ enums as IntEnums), ``models`` (the shipped robot, data files),
   ``bspline_fit`` (``BSplineSurface.fit``)
3. ``scenario/``: ``spec`` -> ``toml_values`` -> ``read_faults``, ``overrides``, ``read_control_points``
   -> ``read_scenario`` (a TOML document to a spec, no C++) -> ``build`` (a spec to ``_core`` objects)
   -> ``setup_checks`` -> ``loading`` (``load_scenario``)
4. ``run/``: ``log``, ``progress`` -> ``simulation`` -> ``summary``
5. ``report/``: ``plots`` -> ``robustness`` (the fault cases)
6. ``replay/``: ``scene`` -> ``page`` (the 3-D replay page)
7. ``sweeps/``: ``variants`` -> ``run_variant`` -> ``engines``, ``results``, ``plot`` -> ``run_sweep`` (``surfctl.sweep``)
8. ``cli/``: ``arguments`` (the checks before any work, the exit codes) -> ``sweep_command`` -> ``main`` (the ``surfctl`` command)
9. the package itself (``__init__``) and ``__main__``
"""
from ._core import (
    BeltRegion,
    BeltZone,
    BodySphere,
    BSplineSurface,
    ClearanceQuery,
    Cylinder,
    DoubleIntegratorPlant,
    DynamicController,
    DynamicControllerParams,
    EllipsePath,
    Ellipsoid,
    EllipsoidObstacle,
    JointInfo,
    JointTrajectory,
    JointType,
    KinematicController,
    KinematicControllerParams,
    NavigationForm,
    NavigationFunction,
    NavigationMode,
    NavigationParams,
    OdePlant,
    OdePlantOptions,
    Plane,
    RasterPath,
    RobotModel,
    Scene,
    Sphere,
    SurfaceRegion,
    TaskPlan,
    __version__,
    body_spheres_from_collision_geometry,
    lift_path,
    solve_surface_target,
    solve_tool_target,
)
from .native.bspline_fit import BSplineFit
from .errors import ScenarioError
from .scenario.loading import load_scenario, parse_scenario
from .run.log import Log
from .native.models import data_path, pa10
from .run.simulation import Simulation
from .scenario.spec import Scenario
from .run.summary import format_summary, summarize
from .sweeps.run_sweep import sweep  # pandas and dask are imported when a sweep runs (optional: surfctl[sweep])


def draw_scene(*args, **kwargs):
    """Draw a scene in 3-D and save it as a PNG (see :func:`surfctl.report.plots.draw_scene`).

    Imported lazily so that ``import surfctl`` does not load matplotlib.
    """
    from .report.plots import draw_scene as _draw_scene

    return _draw_scene(*args, **kwargs)

__all__ = [
    "BeltRegion", "BeltZone", "BodySphere", "BSplineSurface", "ClearanceQuery", "Cylinder", "DoubleIntegratorPlant",
    "DynamicController", "DynamicControllerParams", "EllipsePath", "Ellipsoid", "EllipsoidObstacle", "JointInfo",
    "JointTrajectory", "JointType", "KinematicController", "KinematicControllerParams", "NavigationForm",
    "NavigationFunction", "NavigationMode", "NavigationParams", "OdePlant", "OdePlantOptions", "Plane", "RasterPath",
    "RobotModel", "Scene", "Sphere", "SurfaceRegion", "TaskPlan", "__version__",
    "body_spheres_from_collision_geometry", "lift_path", "solve_surface_target", "solve_tool_target",
    "data_path", "pa10", "draw_scene", "sweep", "Scenario", "ScenarioError", "load_scenario", "parse_scenario",
    "Log", "Simulation", "format_summary", "summarize", "BSplineFit",
]
