"""Threads of one run: the row loops of the step's kernels, shared among Numba's threads.

The kernels that cost most per step (`row_kernel`; docs/solver.md "Threads") write their
outermost loop over grid rows as `numba.prange`. Every iteration writes only its own row of
cells, faces or nodes and reads only what earlier kernels wrote, and there is no
floating-point reduction across rows (the only reduction is an integer count), so the fields
are bit-identical for any number of threads: a thread count is a speed choice, never a
numerical one.

Each row kernel is compiled in two variants, each with its own Numba cache entry: the serial
one (`prange` is a plain `range` there: the code, compile time and bits of a plain loop) and
the threaded one (`parallel=` the options of `_options`). A run with one thread, the default,
calls only serial variants and never starts Numba's thread pool — so a process that has run
the solver can still fork workers (GNU OpenMP, Numba's usual pool on Linux, aborts a forked
child that uses it after its parent did), and the threaded variants cost no compile time
until a run asks for threads. Inside compiled code a row kernel calls the same variant of the
row kernels it uses.

A run takes its thread count from the scene's `[solver] threads` (default 1: the dataset
generator already runs one process per core) and sets it only for the time of the run
(`using`).
"""

from __future__ import annotations

import functools
import threading
import types
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import numba
from numba import njit

_local = threading.local()


def _threaded() -> bool:
    """True inside `using(n)` with n > 1, in this Python thread."""
    return getattr(_local, "threaded", False)


def _options() -> dict:
    """Numba's parallel options of a threaded variant: the explicit `prange` loops and their
    integer reductions only; no array expression or NumPy call becomes a parallel loop and no
    two loops are fused (a fused pair could read a row another thread has not yet written).
    A new dict every time: Numba consumes the one it is given."""
    return {"prange": True, "reduction": True, "fusion": False, "numpy": False,
            "setitem": False, "comprehension": False, "stencil": False, "inplace_binop": False}


class RowKernel:
    """A kernel with row loops over threads: its serial and threaded Numba variants, compiled
    on first use. Calling it runs the variant of the current run (`using`)."""

    def __init__(self, func: Callable) -> None:
        functools.update_wrapper(self, func)
        self.py_func = func
        self._variants: dict[bool, Callable] = {}

    def variant(self, threaded: bool) -> Callable:
        """The Numba dispatcher of the serial (False) or threaded (True) variant."""
        if threaded not in self._variants:
            self._variants[threaded] = _compile(self.py_func, threaded)
        return self._variants[threaded]

    @property
    def serial(self) -> Callable:
        return self.variant(False)

    @property
    def threaded(self) -> Callable:
        return self.variant(True)

    def __call__(self, *args, **kwargs):
        return self.variant(_threaded())(*args, **kwargs)


def _compile(func: Callable, threaded: bool) -> Callable:
    """`func` under Numba as the given variant: a copy whose globals name the same variant of
    every row kernel it calls, each variant under a name of its own (`__serial`,
    `__threaded`), so that each has its own cache file: a cache entry does not record the
    parallel flag."""
    env = dict(func.__globals__)
    for name in func.__code__.co_names:  # the globals its code reads
        value = env.get(name)
        if isinstance(value, RowKernel):
            env[name] = value.variant(threaded)
    clone = types.FunctionType(func.__code__, env, func.__name__, func.__defaults__,
                               func.__closure__)
    clone.__qualname__ = func.__qualname__ + ("__threaded" if threaded else "__serial")
    clone.__module__ = func.__module__
    clone.__doc__ = func.__doc__
    if threaded:
        return njit(cache=True, error_model="numpy", parallel=_options())(clone)
    return njit(cache=True, error_model="numpy")(clone)


def row_kernel(func: Callable) -> RowKernel:
    """Decorator: `func` (whose outermost row loops are `prange`) as a `RowKernel`."""
    return RowKernel(func)


def available() -> int:
    """The most threads a run can use: Numba's pool size (`NUMBA_NUM_THREADS`, by default the
    machine's cores)."""
    return int(numba.config.NUMBA_NUM_THREADS)


@contextmanager
def using(threads: int) -> Iterator[None]:
    """Run the block on `threads` threads: one runs the serial variants (no thread pool);
    more run the threaded ones with Numba's count set to `threads`, restored afterwards."""
    if not 1 <= threads <= available():
        raise ValueError(f"threads = {threads}: between 1 and {available()} (NUMBA_NUM_THREADS) "
                         "on this machine")
    before_flag = _threaded()
    before = None
    if threads > 1:  # one thread: serial variants, the pool is never touched
        before = numba.get_num_threads()
        numba.set_num_threads(threads)
    _local.threaded = threads > 1
    try:
        yield
    finally:
        _local.threaded = before_flag
        if before is not None:
            numba.set_num_threads(before)
