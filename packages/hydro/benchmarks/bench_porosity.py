"""Benchmark: what P–α porosity costs in the flyer-plate step.

Run as `python packages/hydro/benchmarks/bench_porosity.py`; prints one markdown section.
The built-in flyer-plate scene at 32 × 244 (a quarter of the paper's cells; the whole run to
12 µs, since the share of crushed cells changes through it), steel strength stripped in both
variants so that only the porosity differs: with the aluminium's `porosity` table, and with it
removed (solid aluminium). One thread, after a warm-up step (compiled kernels). Reports steps,
wall time, ms per step, cell-steps per second and the P–α update's own time per step.
"""

from __future__ import annotations

import time
import tomllib

from hydro.scene import scene_from_document
from hydro.scenes import builtin_scene_text
from hydro.solver.build import build_simulation

NR, NZ = 32, 244
END = 12.0e-6
BAR = 3.0e6  # cell-steps/s: the bar for the paper's flyer plate on one core


def _run(porous: bool) -> dict[str, float]:
    doc = tomllib.loads(builtin_scene_text("flyer_plate"))
    doc["materials"]["steel"].pop("strength", None)
    if not porous:
        doc["materials"]["aluminum"].pop("porosity", None)
    doc["grid"].update(nr=NR, nz=NZ)
    sim = build_simulation(scene_from_document(doc))
    spent = [0.0]
    if sim.porosity is not None:
        update = sim.porosity.update

        def timed(*args, **kwargs):
            t = time.perf_counter()
            update(*args, **kwargs)
            spent[0] += time.perf_counter() - t

        sim.porosity.update = timed
    sim.step(END)  # compiled and warm
    spent[0], first = 0.0, sim.stats.steps
    start = time.perf_counter()
    sim.advance_to(END)
    wall = time.perf_counter() - start
    steps = sim.stats.steps - first
    return {"steps": steps, "wall": wall, "ms": 1e3 * wall / steps,
            "rate": NR * NZ * steps / wall, "update": 1e3 * spent[0] / steps}


def main() -> None:
    rows = {"porous aluminium (P–α)": _run(True), "solid aluminium (no porosity)": _run(False)}
    print("## P–α porosity in the flyer-plate step\n")
    print(f"The flyer plate (steel strength stripped) at {NR} × {NZ} to 12 µs on one thread, "
          "with and without the aluminium's P–α table: the step's cost and the update's own "
          "share.\n")
    print("| variant | steps | wall (s) | ms/step | cell-steps/s | P–α update (ms/step) |")
    print("|---|---|---|---|---|---|")
    for name, r in rows.items():
        print(f"| {name} | {r['steps']} | {r['wall']:.2f} | {r['ms']:.2f} | {r['rate']:.3g} | "
              f"{r['update']:.2f} |")
    ratio = rows["porous aluminium (P–α)"]["ms"] / rows["solid aluminium (no porosity)"]["ms"]
    print(f"\nPorosity costs {ratio:.2f}× per step. Target: the issue's bar of {BAR:.0e} "
          "cell-steps/s for the flyer plate on one core (the issue's 12 s at 64 × 488); "
          "a scene without `porosity` calls no P–α kernel (its update time is the empty "
          "Python loop over no porous material).")


if __name__ == "__main__":
    main()
