"""Threads of one run: the row loops of the step's kernels, shared among Numba's threads.

The kernels that cost most per step (`ROW_KERNELS` lists them in the solver docs) run their
outermost loop over grid rows with `numba.prange`. Every iteration writes only its own row
of cells, faces or nodes and reads only what earlier kernels wrote, and there is no
floating-point reduction across rows (the only reduction is an integer count), so the fields
are bit-identical for any number of threads: a thread count is a speed choice, never a
numerical one. With one thread a row kernel runs its rows in order, as a plain loop does,
for a few microseconds of scheduling per call.

A run takes its thread count from the scene's `[solver] threads` (default 1: the dataset
generator already runs one process per core) and sets Numba's count only for the time of
the run (`using`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

import numba
from numba import njit


def _options() -> dict:
    """Numba's parallel options for a row kernel: the explicit `prange` loops and their integer
    reductions only; no array expression or NumPy call is turned into a parallel loop, and no
    two loops are fused (a fused pair could read a row another thread has not yet written).
    A new dict every time: Numba consumes the one it is given."""
    return {"prange": True, "reduction": True, "fusion": False, "numpy": False,
            "setitem": False, "comprehension": False, "stencil": False, "inplace_binop": False}


def row_kernel(func: Callable) -> Callable:
    """`njit` (cached, NumPy error model) with `func`'s `prange` row loops over threads."""
    return njit(cache=True, error_model="numpy", parallel=_options())(func)


def available() -> int:
    """The most threads a run can use: Numba's pool size (`NUMBA_NUM_THREADS`, by default the
    machine's cores)."""
    return int(numba.config.NUMBA_NUM_THREADS)


@contextmanager
def using(threads: int) -> Iterator[None]:
    """Run the block with Numba's thread count set to `threads`, restored afterwards."""
    if not 1 <= threads <= available():
        raise ValueError(f"threads = {threads}: between 1 and {available()} (NUMBA_NUM_THREADS) "
                         "on this machine")
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        yield
    finally:
        numba.set_num_threads(before)
