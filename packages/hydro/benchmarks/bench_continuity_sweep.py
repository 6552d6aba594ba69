"""Benchmark: the continuity sweep over every parameter and the parameter box.

Run as `python packages/hydro/benchmarks/bench_continuity_sweep.py [NR [SPEED ...]]`
(default 16 × 122, all three speeds); prints one markdown section. For each of the nine
aluminium parameters, `hydro.sensitivity` multiplies it by 1 + 1e-9, 1 + 1e-6 and 1 + 1e-3
at the parameter box's centre and at its all-minimum and all-maximum corners, and reports at
4, 8 and 12 µs the RMS and largest change of the aluminium partial density for the 1e-9 step
and the ratios of successive responses (≈ 1000 each where the map is continuous and smooth
on that scale). The bar: at 1e-9, RMS ≤ 1e-6 g/cm³, max ≤ 1e-4 g/cm³, first ratio in
[100, 10000]. At 64 × 488 the sweep takes ~1 h of one core; its last result is kept in
packages/hydro/docs/continuity_sweep_64x488.md.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from hydro import load_scene, sensitivity
from hydro.scenes.flyer_plate import inferred_parameters, overrides, parameter_box

TIMES = (4e-6, 8e-6, 12e-6)


def _box_point(where: str) -> dict[str, float]:
    """Aluminium values at the box's centre ("centre") or a corner ("min", "max")."""
    box = parameter_box()
    pick = {"min": lambda lo, hi: lo, "max": lambda lo, hi: hi,
            "centre": lambda lo, hi: 0.5 * (lo + hi)}[where]
    return {name: pick(*box[name]) for name in inferred_parameters()}


def _within(result, t: int) -> bool:
    return bool(result.rms[0, t] <= 1e-6 and result.max[0, t] <= 1e-4
                and 100.0 <= result.ratio[0, t] <= 1e4)


def full_sweep(nr: int, speeds: tuple[str, ...]) -> None:
    """The whole sweep (module doc) as one markdown table, and the count within the bar."""
    nz = round(nr * 122 / 16)
    start = time.perf_counter()
    rows, good, total = [], np.zeros(len(TIMES), dtype=int), 0
    for velocity in speeds:
        for where in ("centre", "min", "max"):
            scene = load_scene("flyer_plate", {**overrides(velocity, _box_point(where)),
                                               "grid.nr": nr, "grid.nz": nz})
            for parameter in inferred_parameters():
                result = sensitivity(scene, parameter, (1e-9, 1e-6, 1e-3), times=TIMES)
                cells = []
                for t in range(len(TIMES)):
                    ok = _within(result, t)
                    good[t] += ok
                    cells.append(f"{result.rms[0, t]:.2g} / {result.max[0, t]:.2g} / "
                                 f"{result.ratio[0, t]:.3g} / {result.ratio[1, t]:.3g}"
                                 f"{'' if ok else ' ✗'}")
                total += 1
                rows.append(f"| {velocity} | {where} | {parameter} | " + " | ".join(cells) + " |")
                print(rows[-1], file=sys.stderr, flush=True)
    print(f"## Continuity, the whole sweep at {nr} × {nz}\n")
    print("Per case and output time: RMS and max of the aluminium partial density's response "
          "to a 1e-9 relative step (g/cm³), then the ratios of the 1e-6 to the 1e-9 response "
          "and of the 1e-3 to the 1e-6 one (≈ 1000 each where the map is smooth on that "
          "scale); ✗ outside the bar (RMS ≤ 1e-6, max ≤ 1e-4, first ratio in [100, 10000]). "
          f"Within the bar at {', '.join(f'{t * 1e6:g}' for t in TIMES)} µs: "
          f"{' / '.join(str(int(g)) for g in good)} of {total}. "
          f"Wall {time.perf_counter() - start:.0f} s.\n")
    print("| speed | box point | parameter | " + " | ".join(f"{t * 1e6:g} µs" for t in TIMES)
          + " |")
    print("|---|---|---|" + "---|" * len(TIMES))
    print("\n".join(rows))


def main() -> None:
    nr = int(sys.argv[1]) if len(sys.argv) > 1 else 16
    full_sweep(nr, tuple(sys.argv[2:]) or ("low", "medium", "high"))


if __name__ == "__main__":
    main()
