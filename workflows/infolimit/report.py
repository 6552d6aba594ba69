"""Markdown tables of the information-limit results (bounds in box widths and prior sds)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .fisher import UNIFORM_PRIOR_SD
from .sensitivities import PARAMETERS


def _fmt(x: float) -> str:
    if not np.isfinite(x):
        return "∞"
    return f"{x:.3g}" if x >= 1e-3 else f"{x:.2e}"


def bounds_table(rows: Mapping[str, Mapping[str, Sequence[float]]],
                 kinds: Sequence[str] = ("crb", "van_trees")) -> str:
    """One row per (input, kind): bounds per parameter in box widths, then the same in uniform
    prior sds (÷ 1/√12) for the van Trees row. `rows[input][kind]` holds the nine bounds."""
    head = "| input | bound | " + " | ".join(PARAMETERS) + " |"
    lines = [head, "|" + "---|" * (len(PARAMETERS) + 2)]
    for name, entry in rows.items():
        for kind in kinds:
            values = np.asarray(entry[kind], np.float64)
            label = {"crb": "CRB", "van_trees": "van Trees",
                     "van_trees_prior_sd": "van Trees / prior sd"}.get(kind, kind)
            lines.append(f"| {name} | {label} | " + " | ".join(_fmt(v) for v in values) + " |")
    return "\n".join(lines)


def prior_sd(bounds: Sequence[float]) -> np.ndarray:
    """Bounds (box widths) in units of the uniform prior's sd 1/√12."""
    return np.asarray(bounds, np.float64) / UNIFORM_PRIOR_SD


def convergence_table(steps: Sequence[float], change: np.ndarray) -> str:
    """`change` (len(steps) − 1, 9): relative change of each derivative from step i to i + 1."""
    head = "| steps | " + " | ".join(PARAMETERS) + " |"
    lines = [head, "|" + "---|" * (len(PARAMETERS) + 1)]
    for i in range(len(steps) - 1):
        lines.append(f"| {steps[i]:g} → {steps[i + 1]:g} | "
                     + " | ".join(_fmt(v) for v in change[i]) + " |")
    return "\n".join(lines)


def sweep_table(speeds: Sequence[float], pairs: Sequence[tuple[int, int]],
                scores: Mapping[str, Sequence[float]], bounds: Sequence[Sequence[float]]) -> str:
    """Speed pairs ranked by the first score (larger better), with their van Trees bounds."""
    names = list(scores)
    order = np.argsort(-np.asarray(scores[names[0]]))
    head = ("| rank | speeds (cm/s) | " + " | ".join(names) + " | "
            + " | ".join(f"VT {p}" for p in PARAMETERS) + " |")
    lines = [head, "|" + "---|" * (2 + len(names) + len(PARAMETERS))]
    for rank, i in enumerate(order, 1):
        a, b = pairs[i]
        label = f"{speeds[a]:.3g} + {speeds[b]:.3g}" if a != b else f"{speeds[a]:.3g}"
        lines.append(f"| {rank} | {label} | "
                     + " | ".join(f"{scores[n][i]:.2f}" for n in names) + " | "
                     + " | ".join(_fmt(v) for v in bounds[i]) + " |")
    return "\n".join(lines)
