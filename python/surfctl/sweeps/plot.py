"""sweep.png: each claim's value against each varied key, one panel per (claim, key) pair.

A point is one run: a green dot where its claim passed, a red cross where it failed. A failed
claim without a value (a stage that did not complete) is a red cross at the top edge of the
panel labelled "no value"; a passed claim that has no value column (``task_complete``) is a
green dot there. Refused and crashed variants have no claim values: they are drawn at the
bottom edge of every panel, at their varied value, as a grey square labelled "refused" or a
black X labelled "crashed". The title counts the variants (ran, passed, refused,
crashed), each panel's title counts its claim's passes and failures, and a legend names the
markers. A key whose values are all numbers is a numeric axis; any other key (a plant type, an
array) gets one position per distinct value, in the sweep's order.
"""
from __future__ import annotations

import json
import math
import numbers
from pathlib import Path
from typing import Any, Dict, List, Sequence

import numpy as np

__all__ = ["plot_sweep", "sweep_figure", "MARKERS"]

#: How each kind of point is drawn: (legend label, marker, colour).
MARKERS = {
    "pass": ("claim passed", "o", "tab:green"),
    "fail": ("claim failed", "x", "tab:red"),
    "no value": ("claim failed, no value", "x", "tab:red"),
    "pass, no value": ("claim passed, no value", "o", "tab:green"),
    "refused": ("variant refused", "s", "tab:gray"),
    "crashed": ("variant crashed", "X", "black"),
}
#: Heights in axes fractions: failed claims without a value (top edge); refused and crashed variants (bottom).
_EDGE_Y = {"no value": 0.94, "pass, no value": 0.94, "refused": 0.06, "crashed": 0.18}
_EDGE_TEXT = {"no value": "no value", "refused": "refused", "crashed": "crashed"}  # a claim passed needs no word


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def _has_value(v: Any) -> bool:
    return _is_number(v) and math.isfinite(v)  # a NaN (an empty cell of results.csv read by pandas) is no value


def _text(v: Any) -> str:
    return v if isinstance(v, str) else json.dumps(v)


def _edge_points(ax: Any, xs: Sequence[Any], kind: str) -> None:
    """Points without a value at a panel's edge (x in data, y in axes fractions), each x labelled once."""
    label, marker, colour = MARKERS[kind]
    edge = ax.get_xaxis_transform()
    y = _EDGE_Y[kind]
    ax.plot(xs, [y] * len(xs), linestyle="none", marker=marker, color=colour, transform=edge, label=label, zorder=3)
    for x in sorted(set(xs), key=str) if kind in _EDGE_TEXT else ():
        ax.annotate(_EDGE_TEXT[kind], (x, y), xycoords=edge, xytext=(5, 0), textcoords="offset points", fontsize=6,
                    color=colour, va="center")


def _counts_title(rows: Sequence[Dict[str, Any]]) -> str:
    ran = [r for r in rows if r["status"] == "ran"]
    passed = sum(1 for r in ran if r.get("passed"))
    refused = sum(1 for r in rows if r["status"] == "refused")
    crashed = sum(1 for r in rows if r["status"] == "crashed")
    return (f"{len(rows)} variants: {len(ran)} ran, {passed} of them passed every claim, "
            f"{refused} refused, {crashed} crashed")


def sweep_figure(rows: Sequence[Dict[str, Any]], varied_keys: Sequence[str], claim_names: Sequence[str]):
    """The figure of sweep.png (matplotlib, Agg), not saved: :func:`plot_sweep` saves and closes it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    ran = [r for r in rows if r["status"] == "ran"]
    others = [r for r in rows if r["status"] in ("refused", "crashed")]
    claims = [c for c in claim_names if any(r.get(f"claim.{c}") in ("pass", "fail") for r in ran)]
    keys = list(varied_keys) or ["(none)"]
    n_rows, n_cols = max(len(claims), 1), len(keys)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(max(3.2 * n_cols + 0.8, 6.4), 1.9 * n_rows + 1.4), squeeze=False)
    used = set()
    for j, key in enumerate(keys):
        all_values = [r.get(key) for r in rows] if key != "(none)" else [0] * len(rows)
        numeric = all(_is_number(v) for v in all_values)
        labels: List[str] = []
        if not numeric:
            for v in all_values:
                if _text(v) not in labels:
                    labels.append(_text(v))

        def x_of(r: Dict[str, Any]) -> Any:
            v = r.get(key) if key != "(none)" else 0
            return v if numeric else labels.index(_text(v))

        for i in range(n_rows):
            ax = axes[i][j]
            claim = claims[i] if claims else None
            ax.margins(x=0.12, y=0.3)  # room at the edges for the points without a value and their labels
            if claim is None or not any(_has_value(r.get(claim)) for r in ran):
                ax.set_yticks([])  # nothing on this panel has a value: a y scale would mean nothing
            if claim is not None:
                status = {r["id"]: r.get(f"claim.{claim}") for r in ran}
                for kind in ("pass", "fail"):
                    pts = [(x_of(r), r[claim]) for r in ran if status[r["id"]] == kind and _has_value(r.get(claim))]
                    if pts:
                        label, marker, colour = MARKERS[kind]
                        ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=16 if kind == "pass" else 22,
                                   marker=marker, color=colour, label=label, zorder=3)
                        used.add(kind)
                for kind, edge_kind in (("pass", "pass, no value"), ("fail", "no value")):
                    missing = [x_of(r) for r in ran if status[r["id"]] == kind and not _has_value(r.get(claim))]
                    if missing:
                        _edge_points(ax, missing, edge_kind)
                        used.add(edge_kind)
                n_pass = sum(1 for s in status.values() if s == "pass")
                n_fail = sum(1 for s in status.values() if s == "fail")
                ax.set_title(f"{claim}: {n_pass} pass, {n_fail} fail", fontsize=7)
                if j == 0:
                    ax.set_ylabel(claim.replace("_", " "), fontsize=7)
            for kind in ("refused", "crashed"):
                xs = [x_of(r) for r in others if r["status"] == kind]
                if not xs:
                    continue
                _edge_points(ax, xs, kind)
                used.add(kind)
            if claim is None:
                ax.text(0.5, 0.5, "no run produced claim values", ha="center", va="center", transform=ax.transAxes,
                        fontsize=8)
            if not numeric:
                ax.set_xticks(range(len(labels)))
                ax.set_xticklabels(labels, fontsize=7, rotation=20)
                ax.set_xlim(-0.5, len(labels) - 0.5)
            ax.tick_params(labelsize=7)
            if i == n_rows - 1:
                ax.set_xlabel(key, fontsize=8)
            ax.grid(alpha=0.3)
    height = fig.get_figheight()
    handles = [Line2D([], [], linestyle="none", marker=MARKERS[k][1], color=MARKERS[k][2], label=MARKERS[k][0])
               for k in MARKERS if k in used]
    if handles:
        fig.legend(handles=handles, loc="upper center", ncol=min(len(handles), 3), fontsize=7, frameon=False,
                   bbox_to_anchor=(0.5, 1 - 0.32 / height))
    fig.suptitle(_counts_title(rows), fontsize=9, y=1 - 0.08 / height, va="top")
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.8 / height))  # room for the title and the legend (in inches)
    return fig


def plot_sweep(rows: Sequence[Dict[str, Any]], varied_keys: Sequence[str], claim_names: Sequence[str],
               path: Path) -> Path:
    fig = sweep_figure(rows, varied_keys, claim_names)
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
