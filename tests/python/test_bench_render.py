"""bench/render_table.py turns `bench/run.py --json` output into bench/README.md's table, and the
README holds one table between its markers."""
import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("render_table", ROOT / "bench" / "render_table.py")
render_table = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(render_table)

DATA = {"machine": {"cpu": "AMD EPYC", "cores": 2, "load_average": [1.25, 1.0, 0.5], "utc": "2026-12-25 15:00:00"},
        "quick": True, "repetitions": 3, "benchmarks_us": {},
        "rows": [{"what": "ForwardKinematics", "measured": "0.22 µs", "ours_us": None, "peer_us": None, "ratio": None},
                 {"what": "Pinocchio rnea | from Python", "measured": "0.93 µs", "ours_us": 0.38, "peer_us": 0.93,
                  "ratio": 0.38 / 0.93}]}


def test_the_table_has_a_row_per_measurement_and_says_where_and_when():
    text = render_table.render(DATA)
    assert text.splitlines()[0].startswith("`python bench/run.py --quick` at 2026-12-25 15:00:00 UTC on 2 × AMD EPYC")
    assert "load average 1.25 1.00 0.50" in text and "medians of 3 repetitions" in text
    assert "| ForwardKinematics | 0.22 µs |  |" in text
    assert "| Pinocchio rnea \\| from Python | 0.93 µs | 0.41 |" in text


def test_the_readme_table_is_replaced_between_its_markers(tmp_path):
    readme = f"intro\n{render_table.BEGIN}\nold table\n{render_table.END}\nafter\n"
    out = render_table.replace_table(readme, "new\n")
    assert out == f"intro\n{render_table.BEGIN}\nnew\n{render_table.END}\nafter\n"
    with pytest.raises(ValueError):
        render_table.replace_table("no markers", "new\n")
    path = tmp_path / "bench.json"
    path.write_text(json.dumps(DATA))
    target = tmp_path / "README.md"
    target.write_text(readme)
    assert render_table.main([str(path), "--readme", str(target)]) == 0
    assert "ForwardKinematics" in target.read_text() and "old table" not in target.read_text()


def test_bench_readme_has_one_rendered_table():
    text = (ROOT / "bench" / "README.md").read_text(encoding="utf-8")
    assert text.count(render_table.BEGIN) == 1 and text.count(render_table.END) == 1
    table = text.split(render_table.BEGIN, 1)[1].split(render_table.END, 1)[0]
    assert "`python bench/run.py" in table and "| what | measured | surfctl / peer |" in table
