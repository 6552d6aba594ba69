"""Speed of the paper's flyer plate at its resolution.

Run as `python packages/hydro/benchmarks/bench_flyer_speed.py [--baseline SRC]`; prints one
markdown section. `--baseline SRC` (the `packages/hydro/src` folder of another checkout, e.g. a
worktree of the commit a speed change started from; default: the environment variable
`HYDRO_BENCH_BASELINE`, so `nox -s bench` can pass it) times that code's run too, in the same
sitting, and gives the ratio of the walls.

In a child interpreter (one Numba thread): import hydro, run the scene once on 8 × 61 so every
kernel is compiled or loaded from the cache, read the peak resident set size, then run the
built-in `flyer_plate` (64 × 488, high speed 5e5 cm/s, P–α aluminium, von Mises steel, void,
12 µs) with `hydro.run` and time it; the peak RSS after minus before is the run's memory. Then
the same simulation again with every Numba kernel that the solver modules call wrapped in a
`time.perf_counter` pair (each module's global dispatcher replaced by a timing wrapper after
compilation), to say where the time goes: seconds per kernel summed over the run, and the
rest of `step` (Python between the calls, the wrappers' own cost included) as "Python
dispatch". The profiled run is slower than the timed one by the wrappers' overhead.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

from baseline import describe, environment

CHILD = r"""
import json, resource, sys, time
import numba
numba.set_num_threads(1)
from hydro import load_scene, run
from hydro.scenes.flyer_plate import overrides
from hydro.solver.build import build_simulation

def scene(nr, nz):
    return load_scene("flyer_plate", {**overrides("high"), "grid.nr": nr, "grid.nz": nz})

run(scene(8, 61))
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
target = scene(64, 488)
start = time.perf_counter()
ds = run(target)
wall = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
steps = int(ds.attrs["steps"])
del ds

# ---- profile: wrap every compiled kernel the solver modules hold -------------------------
from numba.core.registry import CPUDispatcher
try:  # a baseline tree from before the row kernels has none
    from hydro.solver.threads import RowKernel
    kernel_types = (CPUDispatcher, RowKernel)
except ImportError:
    kernel_types = (CPUDispatcher,)
totals, counts = {}, {}

def timed(name, kernel):
    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        out = kernel(*args, **kwargs)
        totals[name] = totals.get(name, 0.0) + time.perf_counter() - t0
        counts[name] = counts.get(name, 0) + 1
        return out
    return wrapper

wrapped = {}
for modname, module in list(sys.modules.items()):
    if not modname.startswith("hydro.solver") or module is None:
        continue
    for attr, value in list(vars(module).items()):
        if isinstance(value, kernel_types):
            name = value.py_func.__name__
            if id(value) not in wrapped:
                wrapped[id(value)] = timed(name, value)
            setattr(module, attr, wrapped[id(value)])

sim = build_simulation(target)
step_total = 0.0
original_step = sim.step
def step(t_target):
    global step_total
    t0 = time.perf_counter()
    dt = original_step(t_target)
    step_total += time.perf_counter() - t0
    return dt
sim.step = step
t0 = time.perf_counter()
sim.advance_to(target.time.end)
profiled = time.perf_counter() - t0
print(json.dumps({"wall": wall, "steps": steps, "cells": 64 * 488,
                  "delta_mb": (peak - base) / 1024, "base_mb": base / 1024,
                  "profiled": profiled, "step_total": step_total,
                  "kernels": totals, "calls": counts, "profile_steps": sim.stats.steps}))
"""

BAR_S = 12.0  # the bar: at most 12 s wall on one core
TARGET_S = 5.0
MEMORY_MB = 300.0
TOP = 15  # kernels listed


def measure(src: str | None = None) -> dict:
    """Run the child (on the code under `src` if given) and return its JSON result."""
    env = environment(src, NUMBA_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                          check=True, env=env)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--baseline", default=os.environ.get("HYDRO_BENCH_BASELINE"),
                        metavar="SRC", help="default: $HYDRO_BENCH_BASELINE")
    args = parser.parse_args()
    base = measure(args.baseline) if args.baseline else None
    m = measure()
    rate = m["cells"] * m["steps"] / m["wall"]
    verdict = "met" if m["wall"] <= BAR_S else "not met"
    print("## Hydro: the flyer plate at the paper's resolution (64 × 488, 12 µs)\n")
    print("One `hydro.run` of the built-in flyer_plate scene at the high speed (P–α aluminium, "
          "von Mises steel, void, cylindrical) after compilation, one thread: wall time, steps, "
          "cell-steps per second and the peak resident memory of the run above the "
          "interpreter with its imports and compiled kernels; then a profile by kernel from a "
          "second run with every solver kernel wrapped in perf_counter.\n")
    print("| quantity | value | bar / target |")
    print("|---|---|---|")
    print(f"| wall time | {m['wall']:.1f} s | ≤ {BAR_S:g} s / {TARGET_S:g} s: {verdict} |")
    print(f"| steps | {m['steps']} | about 1,100 expected by the issue |")
    print(f"| cell-steps | {m['cells'] * m['steps']:.3g} | about 3.4e7 expected |")
    print(f"| cell-steps/s | {rate:.3g} | ≥ 3e6 |")
    print(f"| ms per step | {m['wall'] / m['steps'] * 1e3:.1f} | |")
    mem = "met" if m["delta_mb"] < MEMORY_MB else "not met"
    print(f"| peak memory above imports | {m['delta_mb']:.0f} MB "
          f"(interpreter {m['base_mb']:.0f} MB) | < {MEMORY_MB:g} MB: {mem} |")
    if base is not None:
        print(f"| baseline {describe(args.baseline)}: wall, steps, ms per step | "
              f"{base['wall']:.1f} s, "
              f"{base['steps']}, {base['wall'] / base['steps'] * 1e3:.1f} | |")
        print(f"| this checkout / baseline, wall | {m['wall'] / base['wall']:.2f} | "
              "≤ 0.45 (the speed issue) |")
    total = m["step_total"]
    kernels = sorted(m["kernels"].items(), key=lambda kv: -kv[1])
    print(f"\nProfile ({m['profile_steps']} steps, {m['profiled']:.1f} s with the wrappers; "
          f"share of the time inside `step`):\n")
    print("| kernel | calls per step | ms per step | share |")
    print("|---|---|---|---|")
    for name, seconds in kernels[:TOP]:
        per = m["calls"][name] / m["profile_steps"]
        print(f"| {name} | {per:.1f} | {seconds / m['profile_steps'] * 1e3:.2f} | "
              f"{seconds / total:.1%} |")
    rest = sum(s for _, s in kernels[TOP:])
    inside = sum(s for _, s in kernels)
    print(f"| {len(kernels) - TOP} other kernels | | {rest / m['profile_steps'] * 1e3:.2f} | "
          f"{rest / total:.1%} |")
    print(f"| Python dispatch between kernels | | "
          f"{(total - inside) / m['profile_steps'] * 1e3:.2f} | {(total - inside) / total:.1%} |")
    print(f"\nTarget: ≤ {BAR_S:g} s (3e6 cell-steps/s), aim {TARGET_S:g} s; "
          f"memory < {MEMORY_MB:g} MB above the interpreter with its imports.")


if __name__ == "__main__":
    main()
