"""The variants of a sweep: a grid over some keys, random samples of others, fixed overrides.

    variants = make_variants(fixed=[("simulation.max_duration", 2.0)],
                             vary=[("task.desired_force", [2, 3]), ("surface.stiffness", [100, 150])],
                             sample=[("controller.k1", 10.0, 30.0)], samples=4, seed=1)

Every combination of the grid's values (the first key varies slowest) is taken with each of
the `samples` random draws (the same draws for every grid point, so grid points are compared
on equal terms); without `sample` the variants are the grid, without `vary` the draws.
A draw is uniform in [LO, HI]: a float, or an integer when both bounds are integers. The
draws come from Python's ``random.Random(seed)``, whose ``random()`` sequence Python keeps the
same across versions, so a seed names the same variants on every machine. The `samples` draws
are distinct: a draw equal to an earlier one is drawn again (with integer keys repeats are
common: 8 draws of an integer in [1, 8] repeat some), so `samples` draws are `samples`
variants; more draws than the ranges hold distinct points are refused.

A variant's id is a hash of its overrides (keys and values), not its position: growing a grid
keeps the ids of the variants it had, which is what lets a sweep resume into the same
directory (docs/sweeps.md).
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import random
from dataclasses import dataclass
from typing import Any, List, Sequence, Tuple

from ..scenario.overrides import Override, override_text, parse_key, parse_value

__all__ = ["Variant", "make_variants", "parse_vary", "parse_sample", "split_values", "variant_id", "distinct_points"]


@dataclass(frozen=True)
class Variant:
    """One scenario variant: its id, position in the sweep, and the overrides applied to the scenario."""

    id: str
    index: int
    varied: Tuple[Override, ...]      #: the grid's and the draws' values, in key order
    overrides: Tuple[Override, ...]   #: the fixed overrides, then the varied ones: what the run applies

    def set_arguments(self) -> List[str]:
        """The ``--set KEY=VALUE`` arguments of ``surfctl run`` that run this variant alone."""
        out: List[str] = []
        for o in self.overrides:
            out += ["--set", override_text(o)]
        return out


def variant_id(overrides: Sequence[Override]) -> str:
    """12 hex digits of a SHA-256 of the overrides sorted by key (values as JSON: floats exactly)."""
    canonical = json.dumps(sorted([k, v] for k, v in overrides), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()[:12]


def split_values(text: str) -> List[str]:
    """``"1,[2, 3],'a,b'"`` -> ``["1", "[2, 3]", "'a,b'"]``: commas inside brackets or quotes do not split."""
    parts, depth, quote, current = [], 0, "", ""
    for ch in text:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(current)
            current = ""
            continue
        current += ch
    parts.append(current)
    return [p.strip() for p in parts]


def parse_vary(text: str) -> Tuple[str, List[Any]]:
    """``"task.desired_force=2,3"`` -> ``("task.desired_force", [2, 3])``."""
    key, sep, values = text.partition("=")
    key = key.strip()
    if not sep or not values.strip():
        raise ValueError(f"--vary {text!r}: expected KEY=V1,V2,... (e.g. task.desired_force=2,3)")
    parse_key(key)
    out = [parse_value(key, v) for v in split_values(values)]
    if any(v == "" for v in out):
        raise ValueError(f"--vary {text!r}: an empty value (two commas in a row?)")
    return key, out


def parse_sample(text: str) -> Tuple[str, Any, Any]:
    """``"controller.k1=10:30"`` -> ``("controller.k1", 10, 30)``."""
    key, sep, bounds = text.partition("=")
    key = key.strip()
    lo_text, colon, hi_text = bounds.partition(":")
    if not sep or not colon:
        raise ValueError(f"--sample {text!r}: expected KEY=LO:HI (e.g. controller.k1=10:30)")
    parse_key(key)
    lo, hi = parse_value(key, lo_text), parse_value(key, hi_text)
    for v in (lo, hi):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"--sample {text!r}: bounds must be numbers, got {v!r}")
    if not lo <= hi:
        raise ValueError(f"--sample {text!r}: expected LO <= HI")
    return key, lo, hi


def _draw(rng: random.Random, lo: Any, hi: Any) -> Any:
    r = rng.random()
    if isinstance(lo, int) and isinstance(hi, int):
        return min(hi, lo + int(r * (hi - lo + 1)))
    return float(lo) + (float(hi) - float(lo)) * r


def distinct_points(sample: Sequence[Tuple[str, Any, Any]]) -> float:
    """How many different draws the sample ranges hold: HI - LO + 1 per integer key, one for a float
    range of zero width, infinitely many otherwise; the product over the keys."""
    total = 1.0
    for _key, lo, hi in sample:
        if isinstance(lo, int) and isinstance(hi, int):
            total *= hi - lo + 1
        elif lo != hi:
            return math.inf
    return total


def _distinct_draws(sample: Sequence[Tuple[str, Any, Any]], samples: int, seed: int) -> List[Tuple[Override, ...]]:
    available = distinct_points(sample)
    if samples > available:
        ranges = ", ".join(f"{k}={lo}:{hi}" for k, lo, hi in sample)
        raise ValueError(f"--samples {samples}: the --sample ranges ({ranges}) hold only {int(available)} distinct "
                         f"draw(s); expected --samples <= {int(available)} (or a --vary grid of every value)")
    rng = random.Random(seed)
    draws: List[Tuple[Override, ...]] = []
    seen = set()
    while len(draws) < samples:
        draw = tuple((k, _draw(rng, lo, hi)) for k, lo, hi in sample)
        if draw not in seen:  # drawn again rather than run twice or lost
            seen.add(draw)
            draws.append(draw)
    return draws


def make_variants(fixed: Sequence[Override] = (), vary: Sequence[Tuple[str, Sequence[Any]]] = (),
                  sample: Sequence[Tuple[str, Any, Any]] = (), samples: int = 0, seed: int = 0) -> List[Variant]:
    """The sweep's variants in order (see the module's docstring); a ValueError for a key given twice."""
    keys = [k for k, _ in fixed] + [k for k, _ in vary] + [k for k, _, _ in sample]
    repeated = sorted({k for k in keys if keys.count(k) > 1})
    if repeated:
        raise ValueError(f"key given more than once across --set, --vary and --sample: {', '.join(repeated)}")
    for key, values in vary:
        if not values:
            raise ValueError(f"--vary {key}: no values")
    if sample and samples < 1:
        raise ValueError("--sample needs --samples N with N >= 1")
    if samples and not sample:
        raise ValueError("--samples needs at least one --sample KEY=LO:HI")
    draws = _distinct_draws(sample, samples, seed) if sample else [()]
    grid = list(itertools.product(*[[(k, v) for v in values] for k, values in vary])) or [()]
    variants: List[Variant] = []
    seen = set()
    for point in grid:
        for draw in draws:
            varied = tuple(point) + tuple(draw)
            overrides = tuple(fixed) + varied
            vid = variant_id(overrides)
            if vid in seen:  # a value listed twice in --vary: one run is enough (the sweep says so)
                continue
            seen.add(vid)
            variants.append(Variant(id=vid, index=len(variants), varied=varied, overrides=overrides))
    return variants
