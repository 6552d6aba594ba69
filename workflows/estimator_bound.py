"""The Cramér–Rao bound that the study's estimator tables set beside each posterior sd.

    python workflows/estimator_bound.py --out out/estimator_bound            # box centre
    python workflows/estimator_bound.py --lhs 4 --out out/estimator_bound    # + 4 LHS

Noisy radiographs at high + low, 12 µs (the input of `r2p_noisy.yaml`), at the study's grid:
the Fisher information of `workflows/information_limit.py` (`infolimit`), kinds `noisy`
(blur, scatter and background known: the `fixed` preset) and `noisy_marginal` (those eight
nuisances unknown per frame, cos² prior, Schur complement). Written to `OUT/bound.json`:
per point and kind the CRB sqrt(diag F⁻¹) and van Trees sqrt(diag (F + 4π² I)⁻¹) in box
widths (and F itself), and the same averaged over the points (CRB of the mean Fisher
information, i.e. E_prior F estimated by the points). The study's report reads this file
(`estimators.bound`).
Hydro runs are cached under `OUT/runs` (a rerun resumes).
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from infolimit import fisher
from infolimit import sensitivities as sens
from information_limit import FrameFisher
from tqdm import tqdm

from hydro.scenes import flyer_plate

KINDS = ("noisy", "noisy_marginal")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="estimator_bound.py", description=__doc__.split("\n")[0])
    p.add_argument("--out", type=Path, default=Path("out/estimator_bound"))
    p.add_argument("--nr", type=int, default=16)
    p.add_argument("--nz", type=int, default=122)
    p.add_argument("--step", type=float, default=1e-3, help="central-difference step (box widths)")
    p.add_argument("--lhs", type=int, default=0, help="Latin-hypercube points beside the centre")
    return p


def _bounds(f: np.ndarray) -> dict[str, list]:
    """CRB and van Trees (box widths) of a Fisher matrix, and the matrix itself."""
    return {"crb": fisher.crb(f).tolist(), "van_trees": fisher.van_trees(f).tolist(),
            "fisher": f.tolist()}


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    start = time.perf_counter()
    setup = sens.Setup(nr=args.nr, nz=args.nz)
    cache = sens.RunCache(args.out / "runs" / f"{args.nr}x{args.nz}", setup)
    ff = FrameFisher(0.017, setup.radiography, cache.dataset)
    named = flyer_plate.velocities()
    last = len(setup.times) - 1
    points = [sens.centre()]
    if args.lhs:
        points += list(sens.latin_hypercube(args.lhs, seed=0))
    per_point = []
    for i, u in enumerate(tqdm(points, desc="points", unit="point")):
        total = {k: np.zeros((9, 9)) for k in KINDS}
        for speed in ("high", "low"):
            def bar(it, s=speed, i=i):
                return tqdm(it, desc=f"point {i} {s}", unit="param", leave=False)

            jac = sens.jacobian(cache, named[speed], u, args.step, progress=bar)
            for k, f in ff.frame(jac, last, KINDS).items():
                total[k] += f
        per_point.append(total)
    result = {
        "command": " ".join(["python workflows/estimator_bound.py", *(argv or sys.argv[1:])]),
        "machine": f"{platform.node()} {platform.machine()}", "grid": [args.nr, args.nz],
        "input": "noisy radiograph, high + low, 12 µs", "step": args.step,
        "parameters": list(sens.PARAMETERS),
        "box": {k: list(sens.BOX[k]) for k in sens.PARAMETERS},
        "points": [p.tolist() for p in points], "units": "box widths",
        "per_point": [{k: _bounds(pp[k]) for k in KINDS} for pp in per_point],
        "mean": {k: _bounds(np.mean([pp[k] for pp in per_point], 0)) for k in KINDS},
        "hydro_runs_made": cache.runs, "wall_s": round(time.perf_counter() - start, 1),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "bound.json").write_text(json.dumps(result, indent=1))
    print(f"wrote {args.out / 'bound.json'}; {cache.runs} hydro runs, {result['wall_s']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
