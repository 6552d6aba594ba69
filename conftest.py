"""Workspace-wide test set-up: the Numba warm-up, and the `--shift-expected-ulps` audit.

* Warm-up: the solver's kernels compile on first call (about a minute cold, seconds from
  Numba's cache). Doing it once at the start of the session, with its time printed, keeps
  that cost out of whichever test happens to run first, so per-test durations mean something.
* `--shift-expected-ulps N` moves the expected value of every `pytest.approx` and
  `numpy.testing.assert_allclose` by N units in the last place (exact zeros stay zero). A
  suite that passes with N = ±1 depends on no last bit of a computed float: another CPU's
  libm may round a result differently, and no test may notice
  (`python -m pytest --shift-expected-ulps 1 ...`).
"""

from __future__ import annotations

import os
import time
from typing import Any

import numpy as np
import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--shift-expected-ulps", type=int, default=0, metavar="N",
        help="move every pytest.approx / assert_allclose expected value by N ulps (audit)",
    )
    parser.addoption(
        "--no-warmup", action="store_true", help="skip compiling the hydro kernels up front",
    )


def _shift(value: Any, ulps: int) -> Any:
    """`value` with every float moved by `ulps` units in the last place."""
    if isinstance(value, dict):
        return {k: _shift(v, ulps) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return type(value)(_shift(v, ulps) for v in value)
    is_array = isinstance(value, np.ndarray) and value.dtype.kind == "f"
    if is_array or isinstance(value, float | np.floating):
        moved = np.asarray(value, dtype=np.float64)
        towards = np.inf if ulps > 0 else -np.inf
        for _ in range(abs(ulps)):
            # an exact zero (void, a wall's velocity) is no rounded value: it stays zero
            moved = np.where(np.isfinite(moved) & (moved != 0), np.nextafter(moved, towards),
                             moved)
        return moved if is_array else float(moved)
    return value


def _install_shift(ulps: int) -> None:
    approx, allclose = pytest.approx, np.testing.assert_allclose

    def shifted_approx(expected: Any, *args: Any, **kwargs: Any) -> Any:
        return approx(_shift(expected, ulps), *args, **kwargs)

    def shifted_allclose(actual: Any, desired: Any, *args: Any, **kwargs: Any) -> None:
        allclose(actual, _shift(desired, ulps), *args, **kwargs)

    pytest.approx = shifted_approx
    np.testing.assert_allclose = shifted_allclose


def _warm_up_hydro(config: pytest.Config) -> None:
    """Run a 4 × 12 flyer plate (multi-material, porosity, strength, tension) and a tiny Sod
    tube (single-material path) once, so their kernels are compiled or loaded from cache."""
    if os.environ.get("NUMBA_DISABLE_JIT") == "1" or config.getoption("--no-warmup"):
        return
    try:
        from hydro import load_scene, run
    except ImportError:  # a session without hydro installed (radiography or r2pvae alone)
        return
    start = time.perf_counter()
    grid = {"grid.nr": 4, "grid.nz": 12}
    run(load_scene("flyer_plate", {**grid, "time.end": 4e-7, "time.outputs": [4e-7]}))
    run(load_scene("sod_z", {"grid.nz": 20, "time.end": 0.01, "time.outputs": [0.01]}))
    reporter = config.pluginmanager.get_plugin("terminalreporter")
    if reporter is not None:
        reporter.write_line(
            f"hydro kernels compiled (or loaded from Numba's cache) in "
            f"{time.perf_counter() - start:.1f} s, before the first test"
        )


def pytest_configure(config: pytest.Config) -> None:
    ulps = config.getoption("--shift-expected-ulps")
    if ulps:
        _install_shift(ulps)


def pytest_sessionstart(session: pytest.Session) -> None:
    _warm_up_hydro(session.config)


def pytest_report_header(config: pytest.Config) -> list[str]:
    ulps = config.getoption("--shift-expected-ulps")
    return [f"expected values of approx/assert_allclose shifted by {ulps} ulps"] if ulps else []
