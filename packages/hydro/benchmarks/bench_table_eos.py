"""Tabulated vs analytic Mie–Grüneisen aluminium: how far the table moves a run.

Run as `python packages/hydro/benchmarks/bench_table_eos.py [--quick]`; prints markdown tables
(the numbers of docs/materials.md, "Tabulated EoS").

The aluminium of the scenes is tabulated by the writer (`hydro.materials.tabulate`, written to
and read back from a Sesame file, so the reader is in the loop) at NR = NT = 24, 48 and 96:
ρ uniform over [2.0, 4.8] g/cm³ with ρ0 a node, T geometric over [0.003, 3] eV with T0 a
node (`grid_through`; so the reference state is a node). Then

* the interpolation error itself: max |P̃ − P| / K0 and max |c̃²/c² − 1| over 2000 random
  states inside the table, and the orders log2(e_N / e_2N);
* the exact solution: the impedance match of the steel flyer on the aluminium at 5e5 cm/s
  (`hydro.materials.impedance_match`) with the tabulated aluminium vs the analytic one;
* (a) the 1-D planar impact `impact_steel_aluminium` (nz = 300, 1 µs): L1 over the grid of
  |ρ_table − ρ_analytic| relative to L1 of ρ_analytic (bulk density), same for the pressure,
  and the plateau pressure against the impedance match;
* (b) the flyer plate (16 × 122, 5e5 cm/s) with the aluminium's solid EoS tabulated under
  P–α: the volume-weighted L1 of the aluminium partial density (g/cm³) between the tabulated
  and the analytic run at 4, 8 and 12 µs, relative to the L1 of the analytic field.

The run-to-run differences have a floor that is not the table's: the solver is not an exactly
continuous function of its inputs late in the flyer run (docs/solver.md), so a change of the
EoS by 1e-12 already moves the field there. `--floor` measures it: the analytic aluminium
with cs changed by a relative 1e-12, 1e-9 and 1e-6 (a smooth map would answer in proportion;
a map with jumps answers with a floor that grows with how many jumps the change crosses).
"""

from __future__ import annotations

import argparse
import itertools
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

N_TABLE = (24, 48, 96)
RHO_RANGE = (2.0, 4.8)  # g/cm³
T_RANGE = (0.003, 3.0)  # eV
FLYER_TIMES = (4.0e-6, 8.0e-6, 12.0e-6)  # s
FLOOR_STEPS = (1.0e-12, 1.0e-9, 1.0e-6)  # relative changes of cs for the noise floor


def aluminium():
    from hydro.materials import MieGruneisen
    from hydro.scenes import builtin_scene_text

    raw = tomllib.loads(builtin_scene_text("flyer_plate"))["materials"]["aluminum"]["eos"]
    return MieGruneisen(**{k: v for k, v in raw.items() if k != "model"})


def write_table(al, n: int, folder: Path) -> Path:
    """Tabulate `al` on n × n nodes into folder/al{n}.ses."""
    from hydro.materials import tabulate, write_sesame
    from hydro.materials.sesame import grid_through

    rho = grid_through(al.rho0, *RHO_RANGE, n)
    t = grid_through(al.t0, *T_RANGE, n, geometric=True)
    path = folder / f"al{n}.ses"
    write_sesame(path, tabulate(al, rho, t, material_id=3719))
    return path


def table_eos_spec(path: Path) -> dict:
    return {"model": "table", "path": str(path), "material_id": 3719}


def interpolation_errors(al, paths: dict[int, Path]) -> list[tuple[int, float, float]]:
    from hydro.materials import TabulatedEos

    rng = np.random.default_rng(2026)
    rho = rng.uniform(2.05, 4.75, 2000)
    t = np.exp(rng.uniform(np.log(0.004), np.log(2.9), 2000))
    e = al.energy_from_temperature(rho, t)
    p, c2 = al.pressure(rho, e), al.sound_speed_squared(rho, e)
    rows = []
    for n, path in paths.items():
        eos = TabulatedEos.from_file(path, 3719)
        rows.append((n, float(np.abs(eos.pressure(rho, e) - p).max() / al.bulk_modulus),
                     float(np.abs(eos.sound_speed_squared(rho, e) / c2 - 1.0).max())))
    return rows


def impedance(al, paths: dict[int, Path]) -> list[tuple[str, float, float]]:
    from hydro.materials import Material, TabulatedEos, impedance_match
    from hydro.scene import load_scene

    steel = load_scene("impact_steel_aluminium").materials["steel"]
    rows = []
    exact = impedance_match(steel, Material("aluminum", al), 5.0e5)
    rows.append(("analytic", exact.p, exact.up))
    for n, path in paths.items():
        m = impedance_match(steel, Material("aluminum", TabulatedEos.from_file(path, 3719)), 5.0e5)
        rows.append((f"table {n}", m.p, m.up))
    return rows


def impact_run(eos_spec: dict | None, nz: int = 300):
    from hydro import load_scene, run

    over = {"grid.nz": nz}
    if eos_spec is not None:
        over["materials.aluminum.eos"] = eos_spec
    start = time.perf_counter()
    ds = run(load_scene("impact_steel_aluminium", over))
    return ds, time.perf_counter() - start


def _l1(a: np.ndarray, b: np.ndarray, weight: np.ndarray | float = 1.0) -> float:
    return float((weight * np.abs(a - b)).sum() / (weight * np.abs(b)).sum())


def flyer_run(eos_spec: dict | None, nr: int = 16, nz: int = 122, cs_scale: float = 1.0):
    from hydro import load_scene, run
    from hydro.scenes.flyer_plate import overrides

    over = {**overrides("high"), "grid.nr": nr, "grid.nz": nz, "time.end": FLYER_TIMES[-1],
            "time.outputs": list(FLYER_TIMES)}
    if eos_spec is not None:
        over["materials.aluminum.eos"] = eos_spec
    if cs_scale != 1.0:
        over["materials.aluminum.eos.cs"] = 5.206e5 * cs_scale
    start = time.perf_counter()
    ds = run(load_scene("flyer_plate", over))
    wall = time.perf_counter() - start
    rho = ds["partial_density"].sel(material="aluminum").values  # (time, z, r)
    r = ds.r.values
    return rho, r, wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the flyer plate")
    parser.add_argument("--floor", action="store_true", help="also the 1e-12 cs noise floor")
    args = parser.parse_args()
    al = aluminium()
    with tempfile.TemporaryDirectory() as tmp:
        paths = {n: write_table(al, n, Path(tmp)) for n in N_TABLE}

        print("### Interpolation error (2000 random states in the table)\n")
        print("| N × N | max abs(P̃ − P)/K0 | max abs(c̃²/c² − 1) |")
        print("|---|---|---|")
        rows = interpolation_errors(al, paths)
        for n, ep, ec in rows:
            print(f"| {n} × {n} | {ep:.2e} | {ec:.2e} |")
        for a, b in itertools.pairwise(rows):
            print(f"| order {a[0]} → {b[0]} | {np.log2(a[1] / b[1]):.2f} | "
                  f"{np.log2(a[2] / b[2]):.2f} |")
        print()

        print("### Impedance match, steel on aluminium at 5e5 cm/s\n")
        print("| aluminium | P (dyne/cm²) | up (cm/s) | rel. diff P |")
        print("|---|---|---|---|")
        imp = impedance(al, paths)
        for name, p, up in imp:
            print(f"| {name} | {p:.10e} | {up:.10e} | {p / imp[0][1] - 1.0:.2e} |")

        print("\n### (a) impact_steel_aluminium, nz = 300, 1 µs\n")
        ref, wall = impact_run(None)
        print("| aluminium | L1 ρ (rel.) | L1 P (rel.) | wall (s) |")
        print("|---|---|---|---|")
        print(f"| analytic | – | – | {wall:.1f} |")
        for n, path in paths.items():
            ds, wall = impact_run(table_eos_spec(path))
            print(f"| table {n} | {_l1(ds.density.values[-1], ref.density.values[-1]):.2e} | "
                  f"{_l1(ds.pressure.values[-1], ref.pressure.values[-1]):.2e} | {wall:.1f} |")
        if args.quick:
            return

        print("\n### (b) flyer plate 16 × 122, aluminium solid tabulated under P–α\n")
        rho_a, r, wall_a = flyer_run(None)
        weight = r[None, :]  # cylindrical volume ∝ r Δr Δz (uniform cells)
        cases = [(f"table {n}", table_eos_spec(p), 1.0) for n, p in paths.items()]
        if args.floor:
            cases += [(f"analytic, cs × (1 + {d:g})", None, 1.0 + d) for d in FLOOR_STEPS]
        head = " | ".join(f"L1 at {t * 1e6:g} µs" for t in FLYER_TIMES)
        print(f"| aluminium | {head} | wall (s) |")
        print("|---|" + "---|" * len(FLYER_TIMES) + "---|")
        print("| analytic | " + " | ".join("–" for _ in FLYER_TIMES) + f" | {wall_a:.1f} |")
        for name, spec, scale in cases:
            rho, _, wall = flyer_run(spec, cs_scale=scale)
            cols = " | ".join(f"{_l1(rho[k], rho_a[k], weight):.2e}"
                              for k in range(len(FLYER_TIMES)))
            print(f"| {name} | {cols} | {wall:.1f} |")


if __name__ == "__main__":
    main()
