"""Shared helpers of the hydro tests.

`assert_close_tree` compares two scene objects (nested dataclasses, tuples, dicts, floats,
arrays) to round-off instead of bit for bit: a stored scene TOML was computed on another CPU,
whose libm may round the last digit differently (0.922535557449813 vs 0.9225355574498137).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import pytest

#: relative tolerance for values that went through a few dozen libm calls: ~4,500 ulps of a
#: double, far below any physical tolerance of a scene (its cell sizes, amplitudes, energies)
ROUNDOFF_RTOL = 1e-12


def close_tree_mismatch(a: Any, b: Any, rtol: float = ROUNDOFF_RTOL, path: str = "") -> str | None:
    """The dotted path of the first leaf where `a` and `b` differ beyond `rtol`, else None.

    Floats (and float arrays) compare with `math.isclose(rel_tol=rtol)` (zero matches only
    zero); strings, ints, bools and None must be equal; containers must have the same keys
    and lengths.
    """
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        if type(a) is not type(b):
            return f"{path}: {type(a).__name__} vs {type(b).__name__}"
        for f in dataclasses.fields(a):
            if f.name == "toml":  # the resolved text carries the digits themselves
                continue
            found = close_tree_mismatch(getattr(a, f.name), getattr(b, f.name), rtol,
                                        f"{path}.{f.name}")
            if found:
                return found
        return None
    if isinstance(a, Mapping):
        if not isinstance(b, Mapping) or set(a) != set(b):
            return f"{path}: keys {sorted(a)} vs {sorted(b) if isinstance(b, Mapping) else b}"
        for key in a:
            found = close_tree_mismatch(a[key], b[key], rtol, f"{path}.{key}")
            if found:
                return found
        return None
    if isinstance(a, tuple | list):
        if not isinstance(b, tuple | list) or len(a) != len(b):
            return f"{path}: {a!r} vs {b!r}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            found = close_tree_mismatch(x, y, rtol, f"{path}[{i}]")
            if found:
                return found
        return None
    if isinstance(a, float | np.floating) and isinstance(b, float | int | np.floating):
        return None if math.isclose(a, b, rel_tol=rtol) else f"{path}: {a!r} vs {b!r}"
    if isinstance(a, np.ndarray) and a.dtype.kind == "f":
        ok = a.shape == np.shape(b) and np.allclose(a, b, rtol=rtol, atol=0.0)
        return None if ok else f"{path}: arrays differ beyond rtol={rtol}"
    if isinstance(a, np.ndarray):
        return None if np.array_equal(a, b) else f"{path}: arrays differ"
    return None if a == b else f"{path}: {a!r} vs {b!r}"


def shift_floats(tree: Any, ulps: int) -> Any:
    """`tree` with every float moved by `ulps` units in the last place (for the tests of
    `close_tree_mismatch` itself: a stored value off by one ulp must still match)."""
    if dataclasses.is_dataclass(tree) and not isinstance(tree, type):
        changes = {f.name: shift_floats(getattr(tree, f.name), ulps)
                   for f in dataclasses.fields(tree) if f.init}
        return dataclasses.replace(tree, **changes)
    if isinstance(tree, Mapping):
        return type(tree)({k: shift_floats(v, ulps) for k, v in tree.items()})
    if isinstance(tree, tuple | list):
        return type(tree)(shift_floats(v, ulps) for v in tree)
    if isinstance(tree, float) and tree != 0.0 and math.isfinite(tree):
        step = math.inf if ulps > 0 else -math.inf
        for _ in range(abs(ulps)):
            tree = math.nextafter(tree, step)
        return tree
    return tree


@pytest.fixture
def shift_tree_floats() -> Callable[[Any, int], Any]:
    """`shift_tree_floats(tree, ulps)`: see `shift_floats`."""
    return shift_floats


@pytest.fixture
def close_tree() -> Callable[..., str | None]:
    """`close_tree(a, b, rtol=1e-12)`: see `close_tree_mismatch`."""
    return close_tree_mismatch


@pytest.fixture
def assert_close_tree() -> Callable[..., None]:
    """`assert_close_tree(a, b, rtol=1e-12)`: fail naming the first leaf that differs."""

    def check(a: Any, b: Any, rtol: float = ROUNDOFF_RTOL) -> None:
        found = close_tree_mismatch(a, b, rtol)
        assert found is None, f"differs at {found}"

    return check
