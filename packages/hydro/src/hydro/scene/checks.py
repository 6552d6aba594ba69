"""Typed accessors for raw TOML tables that raise `SceneError` naming the dotted key."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from hydro.scene.errors import MISSING, SceneError


def reject_unknown(table: Mapping[str, Any], allowed: Iterable[str], path: str) -> None:
    """Fail on the first key of `table` that is not in `allowed`."""
    allowed = set(allowed)
    for key in table:
        if key not in allowed:
            where = f"{path}.{key}" if path else key
            raise SceneError(
                where, table[key], f"unknown key (allowed: {', '.join(sorted(allowed))})"
            )


def table(parent: Mapping[str, Any], key: str, path: str, default: Any = MISSING) -> dict:
    """The sub-table `parent[key]`, required unless a default is given."""
    where = f"{path}.{key}" if path else key
    if key not in parent:
        if default is MISSING:
            raise SceneError(where, None, "missing table")
        return default
    value = parent[key]
    if not isinstance(value, Mapping):
        raise SceneError(where, value, "must be a table")
    return dict(value)


def number(
    parent: Mapping[str, Any],
    key: str,
    path: str,
    default: Any = MISSING,
    positive: bool = False,
    non_negative: bool = False,
) -> float:
    """A finite real number (int or float, not bool), optionally > 0 or ≥ 0."""
    where = f"{path}.{key}" if path else key
    if key not in parent:
        if default is MISSING:
            raise SceneError(where, None, "missing value")
        return default
    value = parent[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SceneError(where, value, "must be a number")
    value = float(value)
    if not math.isfinite(value):
        raise SceneError(where, value, "must be finite")
    if positive and value <= 0.0:
        raise SceneError(where, value, "must be positive")
    if non_negative and value < 0.0:
        raise SceneError(where, value, "must not be negative")
    return value


def tension_limit(parent: Mapping[str, Any], key_path: str) -> float | None:
    """`tension_limit` of a material table (dyne/cm²): None if absent, −inf for "none" or
    -inf (no cutoff), else a number ≤ 0 (a tension limit is a pressure, never positive)."""
    where = f"{key_path}.tension_limit"
    if "tension_limit" not in parent:
        return None
    value = parent["tension_limit"]
    if value == "none" or (isinstance(value, float) and value == -math.inf):
        return -math.inf
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
        raise SceneError(where, value, 'must be a pressure ≤ 0 (dyne/cm²) or "none"')
    if value > 0.0:
        raise SceneError(where, value, "a tension limit is a pressure ≤ 0 (dyne/cm²)")
    return float(value)


def integer(
    parent: Mapping[str, Any], key: str, path: str, default: Any = MISSING, minimum: int = 1
) -> int:
    """An integer ≥ `minimum`."""
    where = f"{path}.{key}" if path else key
    if key not in parent:
        if default is MISSING:
            raise SceneError(where, None, "missing value")
        return default
    value = parent[key]
    if isinstance(value, bool) or not isinstance(value, int):
        raise SceneError(where, value, "must be an integer")
    if value < minimum:
        raise SceneError(where, value, f"must be at least {minimum}")
    return value


def string(
    parent: Mapping[str, Any],
    key: str,
    path: str,
    default: Any = MISSING,
    choices: Iterable[str] | None = None,
) -> str:
    """A string, optionally one of `choices`."""
    where = f"{path}.{key}" if path else key
    if key not in parent:
        if default is MISSING:
            raise SceneError(where, None, "missing value")
        return default
    value = parent[key]
    if not isinstance(value, str):
        raise SceneError(where, value, "must be a string")
    if choices is not None:
        choices = tuple(choices)
        if value not in choices:
            raise SceneError(where, value, f"must be one of {', '.join(choices)}")
    return value


def interval(parent: Mapping[str, Any], key: str, path: str) -> tuple[float, float]:
    """A pair [lo, hi] of finite numbers with lo < hi."""
    where = f"{path}.{key}" if path else key
    if key not in parent:
        raise SceneError(where, None, "missing interval [lo, hi]")
    value = parent[key]
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise SceneError(where, value, "must be a pair [lo, hi]")
    lo = number({"lo": value[0]}, "lo", where)
    hi = number({"hi": value[1]}, "hi", where)
    if not lo < hi:
        raise SceneError(where, value, "needs lo < hi")
    return lo, hi
