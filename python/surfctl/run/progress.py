"""A text progress bar for long runs and sweeps (no dependency).

On a terminal it redraws one line (bar, percentage, rate, ETA). Anywhere else — a CI log, a
pipe, a file, a terminal that says it is dumb, or any run with the ``CI`` environment
variable set (CI runners often hand their jobs a pseudo-terminal whose output still ends up
in a log file) — it writes plain lines, one per tenth of the work, never a carriage return.
"""
from __future__ import annotations

import os
import sys
import time as _time
from typing import Optional

__all__ = ["ProgressBar", "is_interactive", "format_duration"]


def is_interactive(stream) -> bool:
    """Whether `stream` is a terminal a person watches: redrawing a line there is safe."""
    if not bool(getattr(stream, "isatty", lambda: False)()):
        return False
    if os.environ.get("TERM", "") == "dumb":
        return False
    return not os.environ.get("CI")


def format_duration(seconds: float) -> str:
    """``42 s``, ``3 min 05 s``, ``1 h 02 min``."""
    s = int(round(max(seconds, 0.0)))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


class ProgressBar:
    """A progress bar on stderr: ``bar(done, total)`` as work advances, ``close()`` at the end.

    `unit` names what is counted ("step", "run"); `delay` keeps short jobs quiet (nothing is
    shown before it has passed, unless the job is done). `note` (set by the caller) is
    appended to the line, e.g. a count of failures.
    """

    def __init__(self, stream=None, width: int = 30, delay: float = 1.0, unit: str = "step",
                 interactive: Optional[bool] = None):
        self.stream = stream or sys.stderr
        self.width, self.delay, self.unit = width, delay, unit
        self.start = _time.perf_counter()
        self.shown = False
        self.interactive = is_interactive(self.stream) if interactive is None else interactive
        self.last_decile = -1
        self.note = ""
        self.total = 0

    def _rate_and_eta(self, done: int, total: int, elapsed: float) -> str:
        rate = done / elapsed if elapsed > 0 else 0.0
        per = f"{rate:,.0f} {self.unit}s/s" if rate >= 10 else f"{rate * 60:,.1f} {self.unit}s/min"
        eta = format_duration((total - done) / rate) if rate > 0 and total > done else "-"
        return f"{per}, ETA {eta}"

    def __call__(self, done: int, total: int) -> None:
        elapsed = _time.perf_counter() - self.start
        self.total = total
        if elapsed < self.delay and done < total:
            return
        frac = min(1.0, done / total) if total else 1.0
        tail = self._rate_and_eta(done, total, elapsed) + (f"  {self.note}" if self.note else "")
        if not self.interactive:
            decile = int(10 * frac)
            if decile == self.last_decile:
                return
            self.last_decile = decile
            self.stream.write(f"  {self.unit} {done}/{total} ({100 * frac:.0f} %), {tail}\n")
            self.stream.flush()
            return
        filled = int(round(self.width * frac))
        self.stream.write(f"\r  [{'#' * filled}{'.' * (self.width - filled)}] {100 * frac:5.1f}%  {self.unit} "
                          f"{done}/{total}  {tail}\033[K")
        self.stream.flush()
        self.shown = True

    def close(self, done: Optional[int] = None) -> None:
        """End the bar's line (terminal only: the plain lines are complete already)."""
        if not (self.shown and self.interactive):
            return
        if done is not None:  # where it ended: the whole bar only if all of it was done
            elapsed = _time.perf_counter() - self.start
            frac = min(1.0, done / self.total) if self.total else 1.0
            filled = int(round(self.width * frac))
            self.stream.write(f"\r  [{'#' * filled}{'.' * (self.width - filled)}] {self.unit} {done}/{self.total} in "
                              f"{elapsed:.1f} s" + (f"  {self.note}" if self.note else "") + "\033[K")
        self.stream.write("\n")
        self.stream.flush()
