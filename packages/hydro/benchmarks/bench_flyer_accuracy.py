"""What accuracy costs in time on the paper's flyer plate.

Run as `python packages/hydro/benchmarks/bench_flyer_accuracy.py`; prints one markdown section
and draws packages/hydro/docs/figures/flyer_accuracy.png.

For the high (5e5 cm/s) and the low (5e4 cm/s) impact speed, the aluminium's partial density
(g/cm³: its mass per cell volume) at 12 µs on 16 × 122, 32 × 244 and 64 × 488 is compared with a
128 × 976 reference run, the reference averaged conservatively onto each coarse grid (the mass
of each block of fine cells over the block's volume, with the cylindrical volumes r Δr Δz).
L1 is the volume-weighted mean absolute difference over the whole grid, L∞ the largest cell
difference. Wall time is that of `hydro.run` after compilation (one thread). Two more CFL numbers
(0.25 and 0.75 against the scene's 0.5) are run at 32 × 244, and the first-order (donor-cell,
`[solver] remap_order = 1`) remap against the default van Leer second order at 32 × 244 and
64 × 488.

The two 128 × 976 references take tens of minutes on a shared core; they are cached as netCDF
under out/flyer_bench/ at the repository root (git-ignored, delete to rerun) or
$HYDRO_BENCH_CACHE.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
CACHE = Path(os.environ.get("HYDRO_BENCH_CACHE", ROOT / "out" / "flyer_bench"))
FIGURE = ROOT / "packages" / "hydro" / "docs" / "figures" / "flyer_accuracy.png"
REFERENCE = (128, 976)
GRIDS = ((16, 122), (32, 244), (64, 488))
CFL_GRID = (32, 244)
CFLS = (0.25, 0.75)
FIRST_ORDER_GRIDS = ((32, 244), (64, 488))
END = 12.0e-6  # s


def simulate(velocity: str, nr: int, nz: int, cfl: float = 0.5, order: int = 2):
    """(aluminium partial density at END (nz, nr), wall s, steps) of the flyer plate, with
    remap order `order` (1 donor cell, 2 van Leer)."""
    from hydro import load_scene, run
    from hydro.scenes.flyer_plate import overrides

    over = {**overrides(velocity), "grid.nr": nr, "grid.nz": nz, "time.cfl": cfl,
            "time.end": END, "time.outputs": [END], "solver.remap_order": order}
    start = time.perf_counter()
    ds = run(load_scene("flyer_plate", over))
    wall = time.perf_counter() - start
    rho = ds["partial_density"].sel(material="aluminum").isel(time=-1).values
    return rho, wall, int(ds.attrs["steps"])


def reference(velocity: str) -> np.ndarray:
    """The 128 × 976 aluminium partial density at END (cached)."""
    path = CACHE / f"reference_{velocity}_{REFERENCE[0]}x{REFERENCE[1]}.npz"
    if path.exists():
        return np.load(path)["rho"]
    rho, wall, steps = simulate(velocity, *REFERENCE)
    CACHE.mkdir(parents=True, exist_ok=True)
    np.savez(path, rho=rho, wall=wall, steps=steps)
    return rho


def reference_cost(velocity: str) -> tuple[float, int]:
    """(wall s, steps) the cached reference took."""
    data = np.load(CACHE / f"reference_{velocity}_{REFERENCE[0]}x{REFERENCE[1]}.npz")
    return float(data["wall"]), int(data["steps"])


def cell_volumes(nr: int, nz: int) -> np.ndarray:
    """Cylindrical cell volumes per radian r_c Δr Δz (cm³), (nz, nr), on the scene's grid."""
    r_faces = np.linspace(0.0, 1.6, nr + 1)
    r_c = 0.5 * (r_faces[1:] + r_faces[:-1])
    return np.broadcast_to(r_c * (1.6 / nr) * (12.2 / nz), (nz, nr))


def coarsen(fine: np.ndarray, nr: int, nz: int) -> np.ndarray:
    """Conservative average of a fine (Nz, Nr) density onto nr × nz (mass / volume)."""
    big_z, big_r = fine.shape
    fz, fr = big_z // nz, big_r // nr
    if fz * nz != big_z or fr * nr != big_r:
        raise ValueError(f"grid {nr} x {nz} does not divide the reference {big_r} x {big_z}")
    vol = cell_volumes(big_r, big_z)
    mass = (fine * vol).reshape(nz, fz, nr, fr).sum(axis=(1, 3))
    return mass / vol.reshape(nz, fz, nr, fr).sum(axis=(1, 3))


def errors(coarse: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """(L1 volume-weighted mean, L∞) of coarse − averaged reference, g/cm³."""
    nz, nr = coarse.shape
    diff = np.abs(coarse - coarsen(ref, nr, nz))
    vol = cell_volumes(nr, nz)
    return float((diff * vol).sum() / vol.sum()), float(diff.max())


def measure() -> list[dict]:
    """Every row of the table: velocity, grid, cfl, L1, L∞, wall, steps (or the error)."""
    from hydro.solver import SolverError

    simulate("high", 8, 61)  # compile / load the cache outside the timings
    rows = []
    for velocity in ("high", "low"):
        ref = reference(velocity)
        cases = ([(g, 0.5, 2) for g in GRIDS] + [(CFL_GRID, c, 2) for c in CFLS]
                 + [(g, 0.5, 1) for g in FIRST_ORDER_GRIDS])
        for (nr, nz), cfl, order in cases:
            row = {"velocity": velocity, "nr": nr, "nz": nz, "cfl": cfl, "order": order,
                   "error": None}
            try:
                rho, row["wall"], row["steps"] = simulate(velocity, nr, nz, cfl, order)
                row["l1"], row["linf"] = errors(rho, ref)
            except SolverError as exc:  # a failed run is a result: say so in the table
                row["error"] = str(exc)
            rows.append(row)
    return rows


def plot(rows: list[dict]) -> None:
    """L1 and L∞ against wall time, CFL 0.5 rows, both speeds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    fig, ax = plt.subplots(figsize=(6, 4))
    for velocity, marker in (("high", "o"), ("low", "s")):
        sel = [r for r in rows if r["velocity"] == velocity and r["cfl"] == 0.5
               and r["order"] == 2 and r["error"] is None]
        wall = [r["wall"] for r in sel]
        ax.loglog(wall, [r["l1"] for r in sel], marker=marker, label=f"{velocity}: L1")
        ax.loglog(wall, [r["linf"] for r in sel], marker=marker, ls="--",
                  label=f"{velocity}: L∞")
        for r in sel:
            ax.annotate(f"{r['nr']}×{r['nz']}", (r["wall"], r["l1"]), fontsize=7)
    ax.set_xlabel("wall time (s, one thread)")
    ax.xaxis.set_minor_formatter(NullFormatter())  # decade labels only: minor ones overlap
    ax.set_ylabel("aluminium density error at 12 µs (g/cm³)")
    first = [r for r in rows if r["order"] == 1 and r["error"] is None]
    if first:
        ax.scatter([r["wall"] for r in first], [r["l1"] for r in first], marker="x",
                   color="k", label="first-order remap: L1")
    ax.set_title("flyer plate: error against 128 × 976 vs cost", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURE, dpi=80)
    plt.close(fig)


def main() -> None:
    rows = measure()
    plot(rows)
    print("## Hydro: flyer-plate accuracy against cost\n")
    print("L1 (volume-weighted mean) and L∞ error of the aluminium density at 12 µs against a "
          f"{REFERENCE[0]} × {REFERENCE[1]} reference (conservatively averaged onto each grid), "
          "with the wall time of each run (one thread, after compilation); the scene's CFL "
          f"0.5 unless stated; plot: packages/hydro/docs/figures/{FIGURE.name}.\n")
    print("| speed | grid | CFL | remap | L1 (g/cm³) | L∞ (g/cm³) | wall (s) | steps |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        order = "2nd order" if r["order"] == 2 else "1st order"
        head = f"| {r['velocity']} | {r['nr']} × {r['nz']} | {r['cfl']} | {order} | "
        if r["error"] is not None:
            print(head + f"run failed: {r['error']} | | | |")
            continue
        print(head + f"{r['l1']:.3g} | {r['linf']:.3g} | {r['wall']:.1f} | {r['steps']} |")
    for velocity in ("high", "low"):
        wall, steps = reference_cost(velocity)
        print(f"| {velocity} | {REFERENCE[0]} × {REFERENCE[1]} (reference) | 0.5 | 2nd order "
              f"| 0 | 0 | {wall:.0f} | {steps} |")
    print("\nTarget: a table from which to choose the dataset resolution; "
          "the recommendation is in packages/hydro/docs/flyer_plate.md.")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
