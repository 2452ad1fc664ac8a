"""sweep.png: each claim's value against each varied key, one panel per (claim, key) pair.

A point is one run, green where its claim passed, red where it failed; refused and crashed
variants have no values and are left out (results.csv lists them). A key with numeric values
is a numeric axis; any other key (a plant type, an array) gets one position per distinct
value, in the sweep's order.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, List, Sequence

__all__ = ["plot_sweep"]

_COLOURS = {"pass": "tab:green", "fail": "tab:red"}


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def plot_sweep(rows: Sequence[Dict[str, Any]], varied_keys: Sequence[str], claim_names: Sequence[str],
               path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ran = [r for r in rows if r["status"] == "ran"]
    claims = [c for c in claim_names if any(_is_number(r.get(c)) for r in ran)]
    keys = list(varied_keys) or ["(none)"]
    n_rows, n_cols = max(len(claims), 1), len(keys)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(3.2 * n_cols + 0.8, 1.9 * n_rows + 0.8), squeeze=False)
    for j, key in enumerate(keys):
        values = [r.get(key) for r in ran]
        numeric = key != "(none)" and all(_is_number(v) for v in values)
        labels: List[str] = []
        if not numeric:
            for v in values:
                text = json.dumps(v) if not isinstance(v, str) else v
                if text not in labels:
                    labels.append(text)
        for i, claim in enumerate(claims):
            ax = axes[i][j]
            for status, colour in _COLOURS.items():
                pts = [(r.get(key), r[claim]) for r in ran
                       if r.get(f"claim.{claim}") == status and _is_number(r.get(claim))]
                if not pts:
                    continue
                xs = [p[0] if numeric else labels.index(json.dumps(p[0]) if not isinstance(p[0], str) else p[0])
                      for p in pts]
                ax.scatter(xs, [p[1] for p in pts], s=14, color=colour, label=status)
            if not numeric:
                ax.set_xticks(range(len(labels)))
                ax.set_xticklabels(labels, fontsize=7, rotation=20)
            ax.tick_params(labelsize=7)
            if j == 0:
                ax.set_ylabel(claim.replace("_", " "), fontsize=7)
            if i == len(claims) - 1:
                ax.set_xlabel(key, fontsize=8)
            ax.grid(alpha=0.3)
        if not claims:
            axes[0][j].text(0.5, 0.5, "no run produced claim values", ha="center", va="center")
    fig.suptitle(f"{len(ran)} runs of {len(rows)} variants: claim values (green pass, red fail)", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.3 / fig.get_figheight()))  # room for the title
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
