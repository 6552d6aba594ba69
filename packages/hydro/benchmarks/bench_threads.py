"""One flyer-plate run on one and on two threads (`[solver] threads`).

Run as `python packages/hydro/benchmarks/bench_threads.py`; prints one markdown section.

In a child interpreter with a pool of two Numba threads: compile (or load) the kernels on
8 × 61, then run the built-in `flyer_plate` at the high speed to 12 µs at 64 × 488 and at
128 × 976, each with `solver.threads` 1 and then 2 (`hydro.run`, wall time). The speed-up is
the ratio of the two walls; the 2-thread fields are compared with the 1-thread ones bit for
bit. The machine's 1-minute load average is read before each run: on a 2-core machine a
second busy process takes the second thread's core, and the speed-up says so.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

CHILD = r"""
import json, os, sys, time
import numpy as np
from hydro import load_scene, run
from hydro.scenes.flyer_plate import overrides

def scene(nr, nz, threads):
    return load_scene("flyer_plate", {**overrides("high"), "grid.nr": nr, "grid.nz": nz,
                                      "solver.threads": threads})

run(scene(8, 61, 1))
rows = []
for nr, nz in ((64, 488), (128, 976)):
    walls, loads, fields = {}, {}, {}
    for threads in (1, 2):
        loads[threads] = os.getloadavg()[0]
        start = time.perf_counter()
        ds = run(scene(nr, nz, threads))
        walls[threads] = time.perf_counter() - start
        fields[threads] = {k: np.asarray(v) for k, v in ds.data_vars.items() if "time" in v.dims}
        steps = int(ds.attrs["steps"])
    same = all(np.array_equal(fields[1][k], fields[2][k], equal_nan=True) for k in fields[1])
    rows.append({"nr": nr, "nz": nz, "steps": steps, "walls": walls, "loads": loads,
                 "identical": same})
print(json.dumps(rows))
"""

BAR = 1.6  # the speed-up asked for at 128 × 976 with 2 threads


def measure() -> list[dict]:
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    proc = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                          check=True, env=env)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    rows = measure()
    print("## Hydro: one flyer-plate run on two threads\n")
    print("The built-in flyer_plate at the high speed to 12 µs with `[solver] threads` 1 and 2 "
          "(`hydro run --threads N`), kernels compiled beforehand; the 1-minute load average "
          "of the machine before each run (2 cores: a load near 1 before a 2-thread run means "
          "another process holds a core).\n")
    print("| grid | steps | 1 thread (s) | 2 threads (s) | speed-up | load before 1 / 2 "
          "| fields 1 = 2 threads |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        w1, w2 = r["walls"]["1"], r["walls"]["2"]
        print(f"| {r['nr']} × {r['nz']} | {r['steps']} | {w1:.1f} | {w2:.1f} | {w1 / w2:.2f}× "
              f"| {r['loads']['1']:.2f} / {r['loads']['2']:.2f} "
              f"| {'bit-identical' if r['identical'] else 'DIFFER'} |")
    big = rows[-1]
    speedup = big["walls"]["1"] / big["walls"]["2"]
    print(f"\nBar: ≥ {BAR:g}× at 128 × 976 with 2 threads: "
          f"{'met' if speedup >= BAR else 'not met'} ({speedup:.2f}×). The dataset generator "
          "keeps one thread per worker (one process per core already).")


if __name__ == "__main__":
    main()
