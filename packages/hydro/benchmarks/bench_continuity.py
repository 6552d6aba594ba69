"""Benchmark: is the map aluminium parameter → density field continuous?

Run as `python packages/hydro/benchmarks/bench_continuity.py [NR]`; prints one markdown
section (the whole sweep over parameters and box points: `bench_continuity_sweep.py`).

For the flyer plate at NR × (NR · 122/16) (default 16 × 122) at each of the three
speeds, and for the 1-D column of the issue (`flyer_plate.planar_column`, 1 × 122, each
speed) and the elastic-plastic piston (von Mises strength, `yield_strength`),
`hydro.sensitivity` multiplies one aluminium parameter by 1 + 1e-9 and 1 + 1e-6 and
reports, at the output times, the RMS and largest change of the aluminium partial density
and the ratio of the two responses (≈ 1000 for a continuous, piecewise-smooth map). The
issue's bar: at 1e-9, RMS ≤ 1e-6 g/cm³ and max ≤ 1e-4 g/cm³; ratio in [100, 10000]. A second
table (`hydro.sensitivity.nonlinear_region`, gamma0 at the low and medium speed) says where
the flyer plate's response is not linear and what it is outside that region.
"""

from __future__ import annotations

import sys
import time

from hydro import load_scene, sensitivity
from hydro.scene import scene_from_document
from hydro.scenes.flyer_plate import overrides, planar_column
from hydro.sensitivity import nonlinear_region

PARAMETERS = ("gamma0", "ps")
TIMES = (4e-6, 8e-6, 12e-6)
STEPS = (1e-9, 1e-6)


def _rows(label: str, result) -> list[str]:
    rows = []
    for t, time_ in enumerate(result.times):
        ok = (result.rms[0, t] <= 1e-6 and result.max[0, t] <= 1e-4
              and 100.0 <= result.ratio[0, t] <= 1e4)
        rows.append(f"| {label} | {result.parameter} | {time_ * 1e6:g} | {result.rms[0, t]:.3g} "
                    f"| {result.max[0, t]:.3g} | {result.rms[1, t]:.3g} | "
                    f"{result.ratio[0, t]:.4g} | {'yes' if ok else 'no'} |")
    return rows


def _region_rows(label: str, region) -> list[str]:
    rows = []
    for t, time_ in enumerate(region.times):
        r0, r1, z0, z1 = region.extent[t]
        where = "none" if region.cell_share[t] == 0.0 else (
            f"r {r0:.2f}–{r1:.2f}, z {z0:.2f}–{z1:.2f}")
        rows.append(f"| {label} | {time_ * 1e6:g} | {100 * region.cell_share[t]:.2f} | "
                    f"{100 * region.volume_share[t]:.2f} | {where} | "
                    f"{region.rms_outside[t]:.3g} | {region.ratio_outside[t]:.4g} |")
    return rows


def main() -> None:
    nr = int(sys.argv[1]) if len(sys.argv) > 1 else 16
    nz = round(nr * 122 / 16)
    start = time.perf_counter()
    rows = []
    for velocity in ("low", "medium", "high"):
        column = scene_from_document(planar_column(velocity=velocity))
        rows += _rows(f"column 1 × 122, {velocity}",
                      sensitivity(column, "gamma0", STEPS, times=(0.3e-6, 2e-6, *TIMES)))
    piston = load_scene("elastic_plastic_piston")
    rows += _rows("elastic-plastic piston 1 × 400", sensitivity(
        piston, "materials.aluminum.strength.yield_strength", STEPS, material="aluminum"))
    for velocity in ("low", "medium", "high"):
        scene = load_scene("flyer_plate", {**overrides(velocity), "grid.nr": nr, "grid.nz": nz})
        for parameter in PARAMETERS:
            rows += _rows(f"flyer {nr} × {nz}, {velocity}",
                          sensitivity(scene, parameter, STEPS, times=TIMES))
    print("## Continuity of the parameter → density map\n")
    print("Aluminium partial density change for a relative parameter step of 1e-9 (RMS, max) "
          "and 1e-6 (RMS), and their ratio; 'bar' is RMS ≤ 1e-6, max ≤ 1e-4 g/cm³ and ratio "
          f"in [100, 10000]. Wall time {time.perf_counter() - start:.0f} s.\n")
    print("| scene | parameter | t (µs) | RMS 1e-9 | max 1e-9 | RMS 1e-6 | ratio | bar |")
    print("|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    regions = []
    for velocity in ("low", "medium"):
        scene = load_scene("flyer_plate", {**overrides(velocity), "grid.nr": nr, "grid.nz": nz,
                                           "time.outputs": [6e-6, 8e-6, 12e-6]})
        regions += _region_rows(f"flyer {nr} × {nz}, {velocity}",
                                nonlinear_region(scene, "gamma0"))
    print("\nWhere the response to gamma0 × (1 + 1e-9) is not 1e-3 × the response to 1e-6 (to "
          "10 %, above 1e-10 g/cm³), and the 1e-9 RMS and the ratio outside those cells.\n")
    print("| scene | t (µs) | cells (%) | volume (%) | where (cm) | RMS outside | ratio outside |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(regions))
    print(f"\n_Wall time with the region table: {time.perf_counter() - start:.0f} s._")


if __name__ == "__main__":
    main()
