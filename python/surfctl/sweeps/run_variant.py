"""One variant of a sweep, run where a worker runs it (a local process or a Dask worker).

:func:`run_variant` does what ``surfctl run SCENARIO --set ...`` does — read the scenario
text with the overrides, build the :class:`~surfctl.run.simulation.Simulation`, run it,
:func:`~surfctl.run.summary.summarize` the log — and returns a plain, picklable result, so a
sweep's row is the same run as the single command, bit for bit (docs/sweeps.md). The
scenario travels as its text, not as a path: a worker on another machine runs the same
scenario as the machine that started the sweep.

A result is a dict: ``status`` ("ran", "refused": the scenario reader or the set-up refused
the variant, with ``error`` its message naming the field; "crashed": the run raised
something else, with the exception in ``error``), ``summary`` (the summary as JSON would
write it) for a run, ``variant_wall_time`` (s, reading to summary) and, when asked,
``log_npz`` (the deterministic log.npz as bytes).
"""
from __future__ import annotations

import json
import os
import signal
import tempfile
import time as _time
from pathlib import Path
from typing import Any, Dict, Optional, Sequence

from ..errors import ScenarioError
from ..scenario.loading import parse_scenario
from ..run.log import to_jsonable
from ..scenario.overrides import Override
from ..run.simulation import Simulation
from ..run.summary import summarize

__all__ = ["ScenarioText", "run_variant", "run_variant_to_pipe"]

#: (text, source, name, base_dir): what :func:`surfctl.load_scenario` reads from a scenario file.
ScenarioText = Dict[str, Optional[str]]


def _kill_self_at(step_to_die: int):
    """A progress callback that SIGKILLs this process once the run passes `step_to_die` (crash tests)."""

    def callback(step: int, _capacity: int) -> None:
        if step >= step_to_die:
            os.kill(os.getpid(), signal.SIGKILL)

    return callback


def run_variant(scenario: ScenarioText, overrides: Sequence[Override], keep_log: bool = False,
                kill_at_step: Optional[int] = None) -> Dict[str, Any]:
    """Run one variant and return its result (see the module's docstring); never raises for the variant's sake.

    `kill_at_step` makes the process kill itself (SIGKILL) mid-run once the simulation has
    passed that step: a worker dying for real, which is how the sweep's crash handling is tested.
    """
    t0 = _time.perf_counter()
    result: Dict[str, Any] = {"status": "ran", "error": None, "summary": None, "log_npz": None}
    try:
        spec = parse_scenario(scenario["text"], source=scenario["source"], name=scenario["name"],
                              base_dir=Path(scenario["base_dir"]) if scenario["base_dir"] else None,
                              overrides=list(overrides))
        sim = Simulation(spec)
    except (ScenarioError, ValueError) as exc:  # what `surfctl run` reports as a scenario error (exit 2)
        result.update(status="refused", error=str(exc))
    else:
        try:
            log = sim.run(progress=_kill_self_at(kill_at_step) if kill_at_step is not None else False)
            # Through JSON and back: the row holds exactly what summary.json holds.
            result["summary"] = json.loads(json.dumps(to_jsonable(summarize(log, spec))))
            if keep_log:
                result["log_npz"] = _npz_bytes(log)
        except Exception as exc:  # noqa: BLE001 - a run that raises is a row, not the end of the sweep
            result.update(status="crashed", error=f"{type(exc).__name__}: {exc}")
    result["variant_wall_time"] = _time.perf_counter() - t0
    return result


def _npz_bytes(log) -> bytes:
    with tempfile.TemporaryDirectory(prefix="surfctl-log-") as tmp:
        path = Path(tmp) / "log.npz"
        log.to_npz(path)
        return path.read_bytes()


def run_variant_to_pipe(conn, scenario: ScenarioText, overrides: Sequence[Override], keep_log: bool,
                        kill_at_step: Optional[int]) -> None:
    """The body of a local worker process: run the variant, send the result, exit."""
    # Ctrl-C on a terminal reaches the whole process group: the sweep's process stops the workers itself.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        conn.send(run_variant(scenario, overrides, keep_log, kill_at_step))
    finally:
        conn.close()
