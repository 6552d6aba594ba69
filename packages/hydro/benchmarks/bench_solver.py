"""Benchmark of the Lagrange-remap solver on the flyer-plate grid (64 × 488).

Run as `python packages/hydro/benchmarks/bench_solver.py`; prints one markdown section.
Measures, on one thread: cell-steps per second of the time step on a planar and a cylindrical
ideal-gas shock tube laid on the 64 × 488 grid (single material: no interface code runs), on the
same grid holding the same tube as three materials (the single-material scene's two regions
made two ideal gases, plus a void strip: the multi-material path on the same flow), and on the
three-material flyer-plate scene (steel, aluminium without porosity or strength, void; the
porosity and strength tables are stripped from a copy of the scene document), the same with
the steel's von Mises strength kept (what the deviatoric stress costs; without a `strength`
table the step calls none of it); and the time to the end of the first step in a fresh
interpreter with an empty Numba cache (cold: compiles every kernel) and with the cache filled
(warm).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

NR, NZ = 64, 488
STEPS = 300
#: the bar for the single-material path (set as 'within 2x of CloverLeaf's 4.8e7'; that
#: figure was wrong: CloverLeaf_ref's Fortran kernels run this grid at 9-10e6 here)
TARGET = 2.4e7
FIRST_BAR = 3.0e6  # the first bar (multi-material case)
MULTI_AIM = 1.0e7  # the aim for the multi-material path

_SETUP = f"""
from hydro import load_scene
from hydro.solver import SingleMaterialSimulation
def tube(geometry):
    boundaries = {{"r_min": "axis"}} if geometry == "cylindrical" else {{}}
    over = {{"grid.nr": {NR}, "grid.nz": {NZ}, "grid.r": [0.0, 1.6], "grid.z": [0.0, 12.2],
            "grid.geometry": geometry, "regions.high.r": [0.0, 1.6],
            "regions.low.r": [0.0, 1.6], "regions.high.z": [0.0, 6.1],
            "regions.low.z": [6.1, 12.2], "time.end": 1.0e3, "time.outputs": [1.0e3],
            **{{f"boundaries.{{k}}": v for k, v in boundaries.items()}}}}
    scene = load_scene("sod_z", over)
    return SingleMaterialSimulation(scene, scene.materials["gas"])
def tube_three_materials():
    from hydro.solver.multi import MultiMaterialSimulation
    over = {{"grid.nr": {NR}, "grid.nz": {NZ}, "grid.r": [0.0, 1.6], "grid.z": [0.0, 12.2],
            "grid.geometry": "cylindrical", "boundaries.r_min": "axis",
            "materials.other": {{"eos": {{"model": "ideal_gas", "gamma": 1.4, "cv": 1.0}}}},
            "regions.high.r": [0.0, 1.6], "regions.low.r": [0.0, 1.6],
            "regions.high.z": [0.0, 6.1], "regions.low.z": [6.1, 12.0],
            "regions.low.material": "other", "time.end": 1.0e3, "time.outputs": [1.0e3]}}
    return MultiMaterialSimulation(load_scene("sod_z", over))  # z > 12.0: void
def flyer_plate(strength=False):
    import tomllib
    from hydro.scene import scene_from_document
    from hydro.scenes import builtin_scene_text
    from hydro.solver.multi import MultiMaterialSimulation
    doc = tomllib.loads(builtin_scene_text("flyer_plate"))
    for material in doc["materials"].values():
        material.pop("porosity", None)
        if not strength:
            material.pop("strength", None)
    doc["time"].update(end=1.0e3, outputs=[1.0e3])
    return MultiMaterialSimulation(scene_from_document(doc))
def flyer_plate_strength():
    return flyer_plate(strength=True)
"""


def _first_step_seconds(cache_dir: str) -> float:
    code = ("import time; t = time.perf_counter()\n" + _SETUP
            + "tube('planar').step(1e9); print(time.perf_counter() - t)")
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir, "NUMBA_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True,
                         capture_output=True, text=True)
    return float(out.stdout.strip().splitlines()[-1])


def _throughput(case: str) -> tuple[float, float]:
    namespace: dict = {}
    exec(_SETUP, namespace)
    sim = namespace[case]() if case in namespace else namespace["tube"](case)
    for _ in range(10):
        sim.step(1e9)
    best = float("inf")
    for _ in range(3):  # best of three: the machine is shared
        start = time.perf_counter()
        for _ in range(STEPS // 3):
            sim.step(1e9)
        best = min(best, (time.perf_counter() - start) / (STEPS // 3))
    return best, NR * NZ / best


def main() -> None:
    with tempfile.TemporaryDirectory() as cache:
        cold = _first_step_seconds(cache)
        warm = _first_step_seconds(cache)
    cases = {"planar": "Sod tube, planar, 1 material",
             "cylindrical": "Sod tube, cylindrical, 1 material",
             "tube_three_materials": "Sod tube, cylindrical, 2 gases + void (multi-material)",
             "flyer_plate": "flyer plate, cylindrical, steel + aluminium + void",
             "flyer_plate_strength": "the same flyer plate, steel with von Mises strength"}
    rows = [(label, *_throughput(case)) for case, label in cases.items()]
    print("## Hydro solver: Lagrange-remap speed, single- and multi-material\n")
    print(f"Time step of the solver on the {NR} × {NZ} flyer-plate grid (one thread, best of "
          "three blocks after compilation): the single-material path (no interface code), "
          "the same shock tube run as several materials with void, and the three-material "
          "flyer plate (Mie–Grüneisen steel and aluminium without porosity and strength, "
          "void), the same with the steel's von Mises strength; and the time to the end of "
          "the first step in a fresh interpreter with an empty (cold) and a filled (warm) "
          "Numba cache.\n")
    print("| case | ms per step | cell-steps/s/core |")
    print("|---|---|---|")
    for label, seconds, rate in rows:
        print(f"| {label} | {seconds * 1e3:.2f} | {rate:.3g} |")
    print(f"| first step, cold cache (compile) | {cold * 1e3:.0f} | |")
    print(f"| first step, warm cache | {warm * 1e3:.0f} | |")
    single, multi = rows[1][1], rows[2][1]
    plain, stressed = rows[3][1], rows[4][1]
    print(f"\nThe same tube costs {multi / single:.1f}× more per cell-step on the "
          f"multi-material path; the steel's strength costs the flyer plate "
          f"{stressed / plain:.2f}× per step (a scene without strength runs no stress code). "
          "Targets: multi-material flyer plate at least "
          f"{FIRST_BAR:.2g} cell-steps/s/core (aim {MULTI_AIM:.2g}); single-material path "
          f"toward {TARGET:.2g} (the bar; CloverLeaf_ref's Fortran kernels, "
          "-O3 -march=native, one thread, run this grid at 9–10e6 on this kind of machine). "
          "Measured on a 2-core "
          "machine shared with other jobs, so rates vary by up to ~2× between runs.")


if __name__ == "__main__":
    main()
