"""Where a sweep's variants run: local worker processes, or a Dask cluster (docs/sweeps.md).

Both engines take tasks ``(variant, kwargs of run_variant)`` and call ``on_result(variant,
result)`` in the caller's thread as each finishes, in completion order, and ``on_ready(workers)``
once before the first task with the number of workers that will run them (on a running Dask
cluster, the workers registered with its scheduler, not the ``workers`` asked for). Neither stops for a
variant: a worker process that dies mid-run gives that variant a "crashed" result naming how
it died, and the sweep goes on.

* ``local``: at most `workers` processes at a time, a new one per variant, forked from a
  fork server that has surfctl imported already (so a process costs milliseconds, not an
  interpreter start). One process per variant keeps variants from sharing any state and makes
  a crash the loss of exactly one variant.
* ``dask``: ``distributed``'s scheduler. Without an address, a ``LocalCluster`` of
  `workers` single-threaded worker processes, configured so that a worker that dies while
  running a variant fails that variant at once (``allowed-failures`` 0; one task per worker
  thread) instead of retrying it on the next worker; with ``scheduler``, the running
  cluster at that address, whose own configuration decides about retries.
"""
from __future__ import annotations

import multiprocessing as mp
import signal
import sys
from multiprocessing.connection import wait
from typing import Any, Callable, Dict, Iterable, List, Optional, Tuple

from .run_variant import run_variant, run_variant_to_pipe
from .variants import Variant

__all__ = ["ENGINES", "Task", "run_local", "run_dask", "dask_config", "died_message"]

ENGINES = ("local", "dask")
Task = Tuple[Variant, Dict[str, Any]]
OnResult = Callable[[Variant, Dict[str, Any]], None]
OnReady = Optional[Callable[[int], None]]


def died_message(exitcode: Optional[int]) -> str:
    """What became of a worker process, for the error column."""
    if exitcode is not None and exitcode < 0:
        try:
            how = f"killed by signal {signal.Signals(-exitcode).name}"
        except ValueError:
            how = f"killed by signal {-exitcode}"
    else:
        how = f"exit code {exitcode}"
    return f"the worker process died while running this variant ({how})"


def _crashed(error: str) -> Dict[str, Any]:
    return {"status": "crashed", "error": error, "summary": None, "log_npz": None, "variant_wall_time": None}


def _context():
    if sys.platform != "win32" and "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(["surfctl.sweeps.run_variant"])
        return ctx
    return mp.get_context("spawn")


def run_local(tasks: Iterable[Task], workers: int, on_result: OnResult, on_ready: OnReady = None) -> None:
    """Run every task in at most `workers` processes at once, one process per task."""
    if on_ready is not None:
        on_ready(workers)
    ctx = _context()
    pending: List[Task] = list(tasks)
    pending.reverse()  # pop() from the end takes them in order
    running: Dict[Any, Tuple[Any, Variant]] = {}  # the parent's end of the pipe -> (process, variant)
    try:
        while pending or running:
            while pending and len(running) < workers:
                variant, kwargs = pending.pop()
                receive, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=run_variant_to_pipe, name=f"surfctl-variant-{variant.id}",
                                   args=(send, kwargs["scenario"], kwargs["overrides"], kwargs["keep_log"],
                                         kwargs.get("kill_at_step")), daemon=True)
                proc.start()
                send.close()  # only the child holds the sending end: its death is an EOF here
                running[receive] = (proc, variant)
            for conn in wait(list(running)):
                proc, variant = running.pop(conn)
                try:
                    result = conn.recv()
                except (EOFError, OSError):
                    proc.join()
                    result = _crashed(died_message(proc.exitcode))
                else:
                    proc.join()
                finally:
                    conn.close()
                on_result(variant, result)
    finally:
        for conn, (proc, _variant) in running.items():  # interrupted: leave no orphan behind
            proc.kill()
            proc.join()
            conn.close()


def dask_config() -> Dict[str, Any]:
    """The scheduler settings of the sweep's LocalCluster (see the module's docstring)."""
    return {"distributed.scheduler.allowed-failures": 0, "distributed.scheduler.worker-saturation": 1.0}


def run_dask(tasks: Iterable[Task], workers: int, on_result: OnResult, scheduler: Optional[str] = None,
             on_ready: OnReady = None) -> None:
    """Run every task on a Dask cluster: the one at `scheduler`, or a new LocalCluster of `workers` processes."""
    import logging

    import dask
    from distributed import Client, LocalCluster, as_completed

    tasks = list(tasks)
    with dask.config.set(dask_config()):
        if scheduler:
            cluster = None
            client = Client(scheduler)
        else:
            # On the loopback interface: a cluster for this sweep alone, reachable from nowhere else.
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=logging.ERROR)
            client = Client(cluster)
        try:
            if on_ready is not None:
                # nthreads() lists every registered worker; scheduler_info() lists only the first few
                # unless told otherwise (in distributed releases that cap it), so it would undercount.
                on_ready(len(client.nthreads()))
            futures = {}
            for variant, kwargs in tasks:
                fut = client.submit(run_variant, kwargs["scenario"], kwargs["overrides"], kwargs["keep_log"],
                                    kwargs.get("kill_at_step"), key=f"surfctl-variant-{variant.id}", pure=False)
                futures[fut] = variant
            for fut in as_completed(futures):
                variant = futures[fut]
                try:
                    result = fut.result()
                except Exception as exc:  # noqa: BLE001 - KilledWorker and the like: a row, not the end
                    result = _crashed(_dask_failure(exc))
                on_result(variant, result)
                fut.release()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()


def _dask_failure(exc: BaseException) -> str:
    name = type(exc).__name__
    if name == "KilledWorker":
        return f"the worker process died while running this variant (dask KilledWorker: {exc})"
    return f"{name}: {exc}"
