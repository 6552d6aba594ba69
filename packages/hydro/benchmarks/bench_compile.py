"""What the first run of a fresh checkout spends compiling the solver's kernels.

Run as `python packages/hydro/benchmarks/bench_compile.py [--baseline SRC ...]`; prints one
markdown section.

In a fresh interpreter with an empty Numba cache (`NUMBA_CACHE_DIR` a new temporary folder):
import hydro and run the built-in flyer plate on 8 × 61 to its end (multi-material, P–α,
strength, tension cutoffs: every kernel of that path), then the same in a second interpreter
with the cache now filled; then the single-material Sod tube the same way. Wall and CPU
seconds of each child. `--baseline SRC` (the `packages/hydro/src` folder of another checkout,
e.g. a worktree of an earlier commit; default: `HYDRO_BENCH_BASELINE`) measures that code too,
in the same sitting, with `PYTHONPATH` pointing at it.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

from baseline import describe, environment

CHILD = r"""
import json, resource, time
t = time.perf_counter()
import hydro
from hydro import load_scene, run
case = {case!r}
if case == "flyer_plate":
    from hydro.scenes.flyer_plate import overrides
    scene = load_scene("flyer_plate", {{**overrides("high"), "grid.nr": 8, "grid.nz": 61}})
else:
    scene = load_scene("sod_z", {{"grid.nz": 50}})
run(scene)
wall = time.perf_counter() - t
use = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({{"wall": wall, "cpu": use.ru_utime + use.ru_stime, "src": hydro.__file__}}))
"""


def first_run(case: str, cache: str, src: str | None) -> dict:
    env = environment(src, NUMBA_CACHE_DIR=cache, NUMBA_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-c", CHILD.format(case=case)], env=env, check=True,
                          capture_output=True, text=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def measure(src: str | None) -> dict:
    out = {}
    for case in ("flyer_plate", "sod"):
        with tempfile.TemporaryDirectory() as cache:
            out[case] = {"cold": first_run(case, cache, src), "warm": first_run(case, cache, src)}
    return out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--baseline", action="append", default=[], metavar="SRC",
                        help="repeatable; default: $HYDRO_BENCH_BASELINE if set")
    args = parser.parse_args()
    if not args.baseline and os.environ.get("HYDRO_BENCH_BASELINE"):
        args.baseline = [os.environ["HYDRO_BENCH_BASELINE"]]
    trees = [("this checkout", None)] + [(f"baseline {describe(s)}", s) for s in args.baseline]
    load = os.getloadavg()[0]
    results = [(name, measure(src)) for name, src in trees]
    print("## Hydro: compiling the kernels on a fresh checkout\n")
    print("Import plus the first run in a fresh interpreter with an empty Numba cache (cold: "
          "every kernel compiles) and again with the cache filled (warm): the flyer plate on "
          "8 × 61 (multi-material, P–α, strength: every kernel of that path) and the "
          f"single-material Sod tube. One thread; 1-minute load average {load:.2f} at the "
          "start.\n")
    print("| code | case | cold wall (s) | cold CPU (s) | warm wall (s) |")
    print("|---|---|---|---|---|")
    for name, res in results:
        for case, label in (("flyer_plate", "flyer plate"), ("sod", "Sod tube")):
            r = res[case]
            print(f"| {name} | {label} | {r['cold']['wall']:.1f} | {r['cold']['cpu']:.1f} "
                  f"| {r['warm']['wall']:.1f} |")


if __name__ == "__main__":
    main()
