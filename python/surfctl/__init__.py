"""surfctl: compliant surface tasks for redundant robot arms.

The C++ core lives in :mod:`surfctl._core`; this package re-exports its main types and
adds scenario files, the simulation wrapper with its logs, figures, the summary against
the paper's claims, and the command line.

The modules are layers; each imports only modules of the layers above it in this list
(tests/python/test_package_layers.py checks it):

1. ``_format`` (numbers in messages), ``errors`` (ScenarioError)
2. ``spec`` (the scenario as frozen dataclasses)
3. ``toml_values`` -> ``read_faults``, ``overrides`` (``--set`` on the document), ``read_control_points``
   (a B-spline's control grid) -> ``read_scenario``
   (a TOML document to a spec, no C++)
4. ``_core`` (the C++ extension)
5. ``enums`` (the C++ enums as IntEnums), ``models`` (the shipped robot, data files), ``bspline_fit``
   (``BSplineSurface.fit``)
6. ``build`` (a spec to ``_core`` objects)
7. ``setup_checks`` (checks that need the robot and the geometry)
8. ``loading`` (``load_scenario``: read, then check), ``sweep_variants``
9. ``log``, ``progress`` -> ``simulation``
10. ``summary``, ``plots``, ``replay_scene`` -> ``robustness``, ``replay`` (the 3-D replay page), ``sweep_run`` (one variant)
11. ``sweep_engines``, ``sweep_results``, ``sweep_plot`` -> ``sweeps`` (``surfctl.sweep``) -> ``sweep_cli``
12. ``cli``, then the package itself and ``__main__``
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
from .bspline_fit import BSplineFit
from .errors import ScenarioError
from .loading import load_scenario, parse_scenario
from .log import Log
from .models import data_path, pa10
from .simulation import Simulation
from .spec import Scenario
from .summary import format_summary, summarize
from .sweeps import sweep  # pandas and dask are imported when a sweep runs (optional: surfctl[sweep])


def draw_scene(*args, **kwargs):
    """Draw a scene in 3-D and save it as a PNG (see :func:`surfctl.plots.draw_scene`).

    Imported lazily so that ``import surfctl`` does not load matplotlib.
    """
    from .plots import draw_scene as _draw_scene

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
