"""The Markdown table of bench/README.md, from the JSON of `bench/run.py --json FILE`.

    python bench/render_table.py FILE                          # print the table
    python bench/render_table.py FILE --readme bench/README.md # replace the table in the README

The README's table sits between the lines ``<!-- bench table: begin -->`` and
``<!-- bench table: end -->``; ``--readme`` rewrites only what is between them.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Dict

BEGIN, END = "<!-- bench table: begin -->", "<!-- bench table: end -->"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|")


def render(data: Dict[str, Any]) -> str:
    """The caption line and the table (what | measured | surfctl / peer), one row per row of the JSON."""
    m = data["machine"]
    load = " ".join(f"{x:.2f}" for x in m["load_average"])
    command = "python bench/run.py" + (" --quick" if data.get("quick") else "")
    lines = [f"`{command}` at {m['utc']} UTC on {m['cores']} × {m['cpu']} (load average {load}); "
             f"Google Benchmark rows are medians of {data['repetitions']} repetitions.", "",
             "| what | measured | surfctl / peer |", "|---|---|---|"]
    for row in data["rows"]:
        ratio = f"{row['ratio']:.2f}" if row.get("ratio") is not None else ""
        lines.append(f"| {_cell(row['what'])} | {_cell(row['measured'])} | {ratio} |")
    return "\n".join(lines) + "\n"


def replace_table(readme: str, table: str) -> str:
    """`readme` with the text between the BEGIN and END lines replaced by `table`."""
    head, sep, rest = readme.partition(BEGIN + "\n")
    _, sep2, tail = rest.partition(END)
    if not sep or not sep2:
        raise ValueError(f"the README has no '{BEGIN}' ... '{END}' lines")
    return head + BEGIN + "\n" + table + END + tail


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("json", type=Path, help="the file of bench/run.py --json")
    parser.add_argument("--readme", type=Path, default=None, help="replace the table in this file")
    args = parser.parse_args(argv)
    table = render(json.loads(args.json.read_text(encoding="utf-8")))
    if args.readme is None:
        sys.stdout.write(table)
    else:
        args.readme.write_text(replace_table(args.readme.read_text(encoding="utf-8"), table), encoding="utf-8")
        print(f"wrote the table into {args.readme}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
