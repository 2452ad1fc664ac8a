"""surfctl: compliant surface tasks for redundant robot arms.

The C++ core lives in :mod:`surfctl._core`; this package re-exports it and adds
scenario files, logs, figures and the command line.
"""
from ._core import JointInfo, JointType, RobotModel, __version__
from .models import data_path, pa10
from .scenario import Scenario, ScenarioError, load_scenario, parse_scenario
from .simulation import Log, Simulation
from .summary import format_summary, summarize

__all__ = ["JointInfo", "JointType", "RobotModel", "__version__", "data_path", "pa10",
           "Scenario", "ScenarioError", "load_scenario", "parse_scenario", "Simulation", "Log", "summarize",
           "format_summary"]
