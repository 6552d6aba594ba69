"""Peak memory of a run above the interpreter with its imports loaded (the bar:
< 300 MB for the 64 × 488 flyer plate).

Each case runs in its own child interpreter: import hydro, run the scene once on a tiny grid
(so the Numba kernels are compiled or loaded from cache), read the peak resident set size, run
the full-size scene, read it again. The difference is what the run itself needs (arrays, output
dataset); tracemalloc's peak of the run is printed beside it.

Run: python packages/hydro/benchmarks/bench_memory.py  (prints one markdown section).
"""

from __future__ import annotations

import json
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time, tomllib, tracemalloc
from hydro import load_scene, run
from hydro.scene import scene_from_document
from hydro.scenes import builtin_scene_text
from hydro.solver import UnsupportedSceneError

def scene(case, small):
    grid = {"grid.nr": 8, "grid.nz": 61} if small else {}
    if case == "sod":
        over = {"grid.nr": 1, "grid.nz": 64} if small else {"grid.nr": 64, "grid.nz": 488}
        return load_scene("sod_z", {**over, "grid.r": [0.0, 1.0]}), "sod_z, ideal gas"
    full = load_scene("flyer_plate", grid)
    try:
        from hydro.solver.build import build_simulation
        build_simulation(full)
        return full, "flyer_plate, full physics"
    except UnsupportedSceneError:
        doc = tomllib.loads(full.toml)
        for material in doc["materials"].values():
            material.pop("porosity", None)
            material.pop("strength", None)
        return scene_from_document(doc), "flyer_plate without porosity and strength"

case = sys.argv[1]
run(scene(case, True)[0])
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
target, label = scene(case, False)
tracemalloc.start()
start = time.perf_counter()
ds = run(target)
wall = time.perf_counter() - start
_, traced = tracemalloc.get_traced_memory()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"label": label, "cells": target.grid.nr * target.grid.nz,
                  "base_mb": base / 1024, "delta_mb": (peak - base) / 1024,
                  "traced_mb": traced / 2**20, "wall": wall, "steps": int(ds.attrs["steps"])}))
"""

TARGET_MB = 300.0


def measure(case: str) -> dict:
    proc = subprocess.run(
        [sys.executable, "-c", CHILD, case], capture_output=True, text=True, check=True
    )
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    rows = []
    for case in ("sod", "flyer"):
        m = measure(case)
        verdict = "met" if m["delta_mb"] < TARGET_MB else "not met"
        rows.append(
            f"| {m['label']} | {m['cells']} | {m['steps']} | {m['base_mb']:.0f} "
            f"| {m['delta_mb']:.1f} | {m['traced_mb']:.1f} | {verdict} |"
        )
    print("## Solver memory: peak above the interpreter with its imports\n")
    print(
        "Peak resident set size (ru_maxrss) of a child interpreter before and after one run "
        "to the scene's end time at 64 × 488 cells, kernels compiled beforehand on a tiny "
        "grid; tracemalloc's peak of the same run (NumPy arrays and the output dataset).\n"
    )
    print(
        "| case | cells | steps | interpreter + imports + kernels (MB) | run peak above it (MB) "
        "| traced peak (MB) | < 300 MB |"
    )
    print("|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    print(f"\nTarget: under {TARGET_MB:.0f} MB above the interpreter with its imports loaded.")


if __name__ == "__main__":
    main()
