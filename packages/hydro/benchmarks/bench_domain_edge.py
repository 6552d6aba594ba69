"""Benchmark: how much the flyer plate's domain edge at r = 1.6 cm matters.

Run as `python packages/hydro/benchmarks/bench_domain_edge.py [NR]` (default 32; NZ = NR ·
122/16). For the high and low speeds it runs the scene with its case faces as `outflow`
sides (the scene before) and as `free` sides (the scene now), and with the grid
widened by void to r = 2.4 cm at the same cells (1.5 NR columns, outer side `outflow`), and
prints the aluminium partial density difference at 12 µs on the paper's cells (r < 1.6 cm):
L1 (volume weighted) and the RMS and L∞ over the paper's region of interest of that speed.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from hydro import load_scene, run
from hydro.scenes.flyer_plate import overrides

#: The paper's regions of interest for the density errors, (r, z) in cm.
ROI = {"high": {"r": (0.0, 1.5), "z": (1.25, 6.0)}, "low": {"r": (0.0, 1.5), "z": (7.75, 9.5)}}
OUTFLOW = {"boundaries.r_max": "outflow", "boundaries.z_min": "outflow",
           "boundaries.z_max": "outflow"}


def _aluminium(velocity: str, nr: int, nz: int, extra: dict) -> tuple[np.ndarray, float]:
    start = time.perf_counter()
    ds = run(load_scene("flyer_plate", {**overrides(velocity), "grid.nr": nr, "grid.nz": nz,
                                         **extra}))
    field = ds["partial_density"].sel(material="aluminum").isel(time=-1)
    return field.sel(r=slice(0.0, 1.6)), time.perf_counter() - start


def main() -> None:
    nr = int(sys.argv[1]) if len(sys.argv) > 1 else 32
    nz = round(nr * 122 / 16)
    print("## Flyer plate: the domain's edge at r = 1.6 cm\n")
    print("Aluminium partial density at 12 µs on the paper's cells (r < 1.6 cm) against the same "
          "grid widened by void to r = 2.4 cm (g/cm³): L1 volume weighted, RMSE and L∞ over the "
          "paper's ROI of the speed; the case faces as `outflow` sides (before) and as `free` "
          "sides (the scene now). Wall: the run on the paper's domain, one thread.\n")
    print("| speed | grid | side at r = 1.6 | L1 r < 1.6 | ROI RMSE | ROI L∞ | wall (s) |")
    print("|---|---|---|---|---|---|---|")
    for velocity in ("high", "low"):
        wide, _ = _aluminium(velocity, nr * 3 // 2, nz, {"grid.r": [0.0, 2.4],
                                                         "boundaries.r_max": "outflow"})
        z, r = wide.z.values, wide.r.values
        weight = np.broadcast_to(r[None, :], wide.shape)
        box = ROI[velocity]
        roi = ((z[:, None] >= box["z"][0]) & (z[:, None] <= box["z"][1])
               & (r[None, :] >= box["r"][0]) & (r[None, :] <= box["r"][1]))
        for label, extra in (("outflow", OUTFLOW), ("free", {})):
            field, wall = _aluminium(velocity, nr, nz, extra)
            diff = field.values - wide.values
            l1 = float((np.abs(diff) * weight).sum() / weight.sum())
            print(f"| {velocity} | {nr} × {nz} | {label} | {l1:.3g} | "
                  f"{np.sqrt(np.mean(diff[roi] ** 2)):.3g} | {np.abs(diff[roi]).max():.3g} | "
                  f"{wall:.1f} |")


if __name__ == "__main__":
    main()
