"""Whether a run's kernels are in Numba's cache, and what compiling them costs when not.

Numba compiles a kernel on its first call and keeps it in `__pycache__` (`cache=True`); a
first run on a fresh checkout spends most of its time there, before the first step. `hydro.run`
with a progress bar asks `compile_note` first and prints its line, so that the bar does not
sit at 0 % in silence. The check reads Numba's cache index of a few kernels of the variant
(an index whose source stamp is stale counts as missing, as Numba treats it).
"""

from __future__ import annotations

#: Cold compile, in CPU seconds, of each variant's kernels on the development machine (2-core
#: x86_64, Numba 0.68; `packages/hydro/benchmarks/bench_solver.py` measures it): the first
#: flyer-plate run (multi-material, porosity, strength) and the first shock tube (one material).
COMPILE_SECONDS = {"multi": 80, "single": 30}
#: A first run on several threads with an empty cache compiles about this much longer
#: (bench_compile.py: 155 against 92 CPU s for the flyer plate's kernels with the row kernels
#: compiled parallel, in one sitting); with the serial kernels already cached, less.
THREADED_FACTOR = 1.7


def _single_kernels() -> list:
    from hydro.solver.lagrange.lagrange_directional import accelerate_directional, pdv_directional
    from hydro.solver.remap.remap import cell_fluxes_r, cell_update_z

    return [pdv_directional, accelerate_directional, cell_fluxes_r, cell_update_z]


def _multi_kernels() -> list:
    from hydro.solver.lagrange.mixed_lagrange import mix_cells, pdv_mixed
    from hydro.solver.remap.interface import reconstruct
    from hydro.solver.remap.mixed_remap import material_fluxes_r, material_update

    return [pdv_mixed, mix_cells, reconstruct, material_fluxes_r, material_update]


def _cached(kernel, threaded: bool = False) -> bool:
    """True if Numba's cache holds a compiled version of `kernel` for its current source (a
    row kernel: the variant a run on one thread, or on several, compiles)."""
    from hydro.solver.threads import RowKernel

    if isinstance(kernel, RowKernel):
        kernel = kernel.variant(threaded)
    try:
        return bool(kernel._cache._cache_file._load_index())
    except (AttributeError, OSError):  # no cache (NUMBA_DISABLE_JIT, unusual Numba): say so
        return False


def kernels_cached(multi: bool, threaded: bool = False) -> bool:
    """Whether the kernels of the multi-material (or single-material) step are cached, in the
    variant of a one-thread run or (`threaded`) of a run on several threads."""
    return all(_cached(k, threaded) for k in (_multi_kernels() if multi else _single_kernels()))


def compile_note(multi: bool, threaded: bool = False) -> str | None:
    """The line to print before a run whose kernels must compile first, else None."""
    if kernels_cached(multi, threaded):
        return None
    seconds = COMPILE_SECONDS["multi" if multi else "single"]
    if threaded:
        return (f"compiling the threaded solver kernels, first run on several threads only, "
                f"~{THREADED_FACTOR * seconds:.0f} s")
    return f"compiling solver kernels, first run only, ~{seconds} s"
