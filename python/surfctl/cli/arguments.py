"""What the ``surfctl`` command checks before it does any work, and its exit codes (docs/cli.md).

Every command reads its arguments, the scenario and the output paths first, and only then
runs anything; a bad argument is an :class:`InputError` whose message names it, and the
command exits :data:`EXIT_INPUT` having written nothing. The rules for the output paths:

* ``run --out DIR``: DIR is a directory, new or existing; an existing *file* is refused, and
  so is a directory that already holds results (a run's ``summary.json`` or ``log.npz``, a
  sweep's ``sweep.json``) unless ``--force`` says to write over them. A DIR that does not exist
  must be creatable: its nearest existing parent a writable directory.
* ``sweep --out DIR``: as for ``run``, except that the same sweep's directory is how a sweep
  resumes (the sweep itself refuses a directory of another scenario's sweep); a run's results
  are refused.
* ``replay --out FILE``: an ``.html`` file (an existing one is written over: it is a page made
  from a log), in a writable directory.
"""
from __future__ import annotations

import argparse
import os
import socket
import sys
import tempfile
import traceback
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, Optional, Sequence

from ..errors import ScenarioError

__all__ = ["EXIT_OK", "EXIT_FAILED", "EXIT_INPUT", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "RUN_RESULTS",
           "InputError", "positive_int", "positive_float", "nonnegative_int", "check_run_out", "check_sweep_out",
           "check_replay_out", "check_scheduler", "reading_input", "report_internal_error"]

#: Ran, and every claim passed (for a sweep: every variant ran and passed).
EXIT_OK = 0
#: Ran, and a claim failed (for a sweep: a variant failed, crashed or was refused).
EXIT_FAILED = 1
#: A usage or input error: nothing was run, nothing written.
EXIT_INPUT = 2
#: An internal error (a bug): a short message on stderr, the traceback in a file it names.
EXIT_INTERNAL = 3
#: Interrupted (Ctrl-C).
EXIT_INTERRUPTED = 130

#: The files whose presence makes a directory hold the results of a run or a sweep.
RUN_RESULTS = ("summary.json", "log.npz")
SWEEP_RESULTS = ("sweep.json",)


class InputError(ValueError):
    """A bad argument or input file; the message names the argument (exit :data:`EXIT_INPUT`)."""


@contextmanager
def reading_input(prefix: str = "") -> Iterator[None]:
    """Inside: reading the arguments and input files, so a ValueError or OSError is an input error (exit 2).

    Outside, once the work has started, the same exceptions are internal errors (exit 3): a
    file that cannot be written after the checks passed, or a bug, is not the input's fault.
    `prefix` ("replay 'x': ") names the argument in messages that do not name it themselves.
    """
    try:
        yield
    except (InputError, ScenarioError):
        raise
    except (ValueError, OSError) as exc:
        raise InputError(f"{prefix}{exc}") from None


def _number(parse, lowest, strict: bool, what: str):
    def convert(text: str):
        try:
            v = parse(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"got {text!r}, expected {what}") from None
        if v != v or v in (float("inf"), float("-inf")) or (v <= lowest if strict else v < lowest):
            raise argparse.ArgumentTypeError(f"got {text!r}, expected {what}")
        return v

    return convert


#: argparse types: a count of at least 1, a count of at least 0, a finite number > 0.
positive_int = _number(int, 0, True, "an integer >= 1")
nonnegative_int = _number(int, 0, False, "an integer >= 0")
positive_float = _number(float, 0.0, True, "a finite number > 0")


def _check_creatable(path: Path, option: str) -> None:
    """`path` does not exist: its nearest existing parent must be a directory this process may write in."""
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{option} {str(path)!r}: cannot be created: {str(parent)!r} is a file, not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{option} {str(path)!r}: cannot be created: the directory {str(parent)!r} is not writable")


def _check_directory(out: Path, option: str) -> None:
    if out.exists() and not out.is_dir():
        raise InputError(f"{option} {str(out)!r}: an existing file; expected a directory for the results")
    if not out.exists():
        _check_creatable(out, option)
    elif not os.access(out, os.W_OK | os.X_OK):
        raise InputError(f"{option} {str(out)!r}: the directory is not writable")


def _results_in(out: Path, names) -> Optional[str]:
    return next((n for n in names if (out / n).exists()), None) if out.is_dir() else None


def check_run_out(out: Path, force: bool) -> None:
    """``surfctl run --out``: a directory that does not hold results yet, or any with ``--force``."""
    _check_directory(out, "--out")
    held = _results_in(out, RUN_RESULTS + SWEEP_RESULTS)
    if held and not force:
        raise InputError(f"--out {str(out)!r}: already holds results ({held}); give a new --out, or --force to "
                         "write this run's files over them")


def check_sweep_out(out: Path) -> None:
    """``surfctl sweep --out``: a directory that holds no single run's results (a sweep's resumes)."""
    _check_directory(out, "--out")
    held = _results_in(out, RUN_RESULTS)
    if held and not _results_in(out, SWEEP_RESULTS):
        raise InputError(f"--out {str(out)!r}: holds the results of a run ({held}), not of a sweep; give a new --out")


def check_replay_out(out: Path) -> None:
    """``surfctl replay --out``: an .html file in a directory that exists or can be made."""
    if out.suffix.lower() != ".html":
        raise InputError(f"--out {str(out)!r}: expected an .html file (the replay page), e.g. replay.html")
    if out.is_dir():
        raise InputError(f"--out {str(out)!r}: a directory; expected the .html file to write")
    if out.exists():
        if not os.access(out, os.W_OK):
            raise InputError(f"--out {str(out)!r}: the file is not writable")
    else:
        _check_creatable(out, "--out")


def check_scheduler(address: str, timeout: float = 5.0) -> None:
    """``sweep --scheduler``: a TCP address that accepts a connection now, so that a typo or a stopped
    scheduler is exit 2 before the sweep writes its directory, not a Dask timeout once it runs."""
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    host, colon, port = rest.rstrip("/").rpartition(":")
    if scheme not in ("tcp", "tls") or not colon or not host or not port.isdigit():
        raise InputError(f"--scheduler {address!r}: expected tcp://HOST:PORT (e.g. tcp://10.0.0.5:8786)")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout).close()
    except OSError as exc:
        raise InputError(f"--scheduler {address!r}: cannot connect ({exc.strerror or exc}); is the Dask "
                         "scheduler running there?") from None


def report_internal_error(exc: BaseException, out_dir: Optional[Path] = None,
                          argv: Optional[Sequence[str]] = None) -> Path:
    """Write the traceback of an unexpected exception to a file and say where, in two lines on stderr.

    The file is ``surfctl-error.txt`` in the command's output directory when that exists (it sits
    beside what the command wrote), else a new file in the system's temporary directory.
    """
    text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    text = f"surfctl {' '.join(sys.argv[1:] if argv is None else argv)}\n\n{text}"
    path: Optional[Path] = None
    if out_dir is not None and out_dir.is_dir():
        try:
            path = out_dir / "surfctl-error.txt"
            path.write_text(text, encoding="utf-8")
        except OSError:
            path = None
    if path is None:
        fd, name = tempfile.mkstemp(prefix="surfctl-error-", suffix=".txt")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        path = Path(name)
    print(f"surfctl: internal error: {type(exc).__name__}: {exc}", file=sys.stderr)
    print(f"surfctl: this is a bug in surfctl, not in the input; the traceback is in {path} (exit 3)",
          file=sys.stderr)
    return path
