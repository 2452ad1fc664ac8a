"""The progress bar: one redrawn line with rate and ETA on a terminal, plain lines (never a
carriage return) anywhere else, including a CI job's pseudo-terminal."""
import io

import pytest

from surfctl.run.progress import ProgressBar, format_duration, is_interactive


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def _drive(bar, total=20):
    for done in range(total + 1):
        bar(done, total)
    bar.close(total)


def test_a_terminal_gets_one_redrawn_line_with_rate_and_eta(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.setenv("TERM", "xterm-256color")
    out = _Terminal()
    bar = ProgressBar(stream=out, delay=0.0, unit="run")
    assert bar.interactive
    _drive(bar)
    text = out.getvalue()
    assert text.count("\r") >= 20 and text.count("\n") == 1  # the check below can fail: here it would
    assert "ETA" in text and "runs/" in text and text.endswith("run 20/20 in 0.0 s\033[K\n")


@pytest.mark.parametrize("stream,env", [
    (io.StringIO(), {}),                       # a pipe or a file
    (_Terminal(), {"CI": "true"}),             # a CI runner's pseudo-terminal
    (_Terminal(), {"TERM": "dumb"}),
])
def test_anything_else_gets_plain_lines(monkeypatch, stream, env):
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    assert not is_interactive(stream)
    bar = ProgressBar(stream=stream, delay=0.0)
    _drive(bar, total=100)
    text = stream.getvalue()
    assert "\r" not in text and "\033" not in text
    lines = text.splitlines()
    assert len(lines) == 11 and lines[-1].startswith("  step 100/100 (100 %)")  # one per tenth
    assert all("ETA" in line for line in lines)


def test_durations_read_like_a_person_writes_them():
    assert [format_duration(s) for s in (4.4, 65, 3725)] == ["4 s", "1 min 05 s", "1 h 02 min"]


def test_a_bar_closed_early_says_how_far_it_got(monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    out = _Terminal()
    bar = ProgressBar(stream=out, delay=0.0, unit="run")
    bar(5, 20)
    bar.close(5)  # interrupted at a quarter
    last = out.getvalue().split("\r")[-1]
    assert last.startswith("  [" + "#" * 8 + "." * 22 + "] run 5/20 in ")
