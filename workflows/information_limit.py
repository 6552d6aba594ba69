"""The information limit of the flyer-plate radiographs.

    python workflows/information_limit.py                      # everything, ~10 min on 1 core
    python workflows/information_limit.py --lhs 4              # E[F] over centre + 4 points
    python workflows/information_limit.py --out out/infolimit --figures docs/figures

Central-difference sensitivities of the aluminium density, the clean radiograph and the
noisy-radiograph mean to the nine aluminium parameters (normalised to the paper's box), their
step-size convergence, the Fisher information under the radiograph noise model (nuisance
noise parameters known: the `fixed` preset), Cramér–Rao and van Trees bounds for the paper's
six D2P inputs and for noisy radiographs, and a sweep of speed pairs. Hydro runs are cached
under `OUT/runs` (a rerun resumes); results go to `OUT/results.json` and `OUT/report.md`,
figures to `--figures`. See docs/information_limit.md.
"""

from __future__ import annotations

import argparse
import itertools
import json
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from infolimit import figures, fisher, report
from infolimit import sensitivities as sens
from tqdm import tqdm

from hydro.scenes import flyer_plate
from radiography.config import RadiographConfig

#: The paper's six D2P inputs (packages/r2pvae configs d2p_*): speeds, and all output times
#: (the time series) or the last one (12 µs).
INPUTS: dict[str, tuple[tuple[str, ...], bool]] = {
    "low": (("low",), False),
    "medium": (("medium",), False),
    "high": (("high",), False),
    "high time series": (("high",), True),
    "high + medium": (("high", "medium"), False),
    "high + low": (("high", "low"), False),
}
#: Observables with a noise model: density with i.i.d. Gaussian σ_ρ; the clean radiograph with
#: the Poisson noise only (no blur, scatter, background); the noisy radiograph (full model).
#: `noisy_marginal`: the noisy radiograph with the blur, scatter and background of each frame
#: unknown (cos² prior on their in-population ranges), marginalised by the Schur complement.
KINDS = ("density", "clean_poisson", "noisy", "noisy_marginal")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="information_limit.py", description=__doc__.split("\n")[0])
    p.add_argument("--out", type=Path, default=Path("out/infolimit"), help="results and cache")
    p.add_argument("--figures", type=Path, default=Path("docs/figures"), help="PNG directory")
    p.add_argument("--nr", type=int, default=16)
    p.add_argument("--nz", type=int, default=122)
    p.add_argument("--steps", type=float, nargs="+", default=[1e-2, 1e-3, 1e-4, 1e-5],
                   help="steps of the convergence check (box widths), largest first")
    p.add_argument("--convergence-speeds", nargs="+", default=["high", "low"],
                   choices=["low", "medium", "high"], help="speeds of the convergence check")
    p.add_argument("--step", type=float, default=1e-3, help="the step used for the bounds")
    p.add_argument("--sweep", type=float, nargs="+",
                   default=[5e4, 1e5, 2e5, 3.5e5, 5e5, 1e6], help="speeds (cm/s) of the sweep")
    p.add_argument("--lhs", type=int, default=0,
                   help="Latin-hypercube points beside the centre over which E[F] is averaged")
    p.add_argument("--density-sigma", type=float, default=0.017,
                   help="σ_ρ (g/cm³) of the i.i.d. Gaussian read of the density (D2P inputs)")
    return p


class FrameFisher:
    """Per-frame Fisher matrices at a point, with the noise covariance factored once per frame."""

    def __init__(self, density_sigma: float, radiography_config: dict,
                 dataset: Callable[[float, np.ndarray], Any]) -> None:
        self.density_sigma = density_sigma
        self.config = radiography_config
        self.dataset = dataset  # (speed, u) → the hydro output (for the nuisance derivatives)
        self._nuisance: dict[tuple, np.ndarray] = {}
        cfg = RadiographConfig.from_mapping(radiography_config)
        self.scale = cfg.gain * cfg.source_intensity
        self.rates = fisher.noise_rates(sens.NOISE_PRESET, radiography_config)
        self._factors: dict[tuple, tuple] = {}

    def factor(self, key: tuple, clean: np.ndarray) -> tuple:
        """Banded Cholesky factor of the frame's noise covariance (units of I0²), noise sd."""
        if key not in self._factors:
            cov = fisher.noise_covariance(clean / self.scale, self.rates, self.scale)
            self._factors[key] = (fisher.BandedCholesky(cov), np.sqrt(np.diag(cov)))
        return self._factors[key]

    def frame(self, jac: sens.Jacobian, t: int, kinds: tuple[str, ...] = KINDS
              ) -> dict[str, np.ndarray]:
        """{kind: F (9, 9)} of output time index t of one Jacobian, for `kinds` (of `KINDS`)."""
        key = (jac.velocity, tuple(jac.u), t)
        factor, _ = self.factor(key, jac.values["clean"][t])
        d = {obs: jac.derivative[obs][:, t].reshape(9, -1) for obs in sens.OBSERVABLES}
        out = {}
        if "density" in kinds:
            out["density"] = fisher.gaussian_fisher(d["density"], sigma=self.density_sigma)
        if "clean_poisson" in kinds:
            out["clean_poisson"] = d["clean"] @ factor.solve(d["clean"].T)
        if "noisy" in kinds:
            out["noisy"] = d["noisy_mean"] @ factor.solve(d["noisy_mean"].T)
        if "noisy_marginal" in kinds:
            if key not in self._nuisance:
                d_eta, _ = sens.nuisance_jacobian(self.dataset(jac.velocity, jac.u), t,
                                                  radiography_config=self.config)
                self._nuisance[key] = d_eta.reshape(len(d_eta), -1)
            d_all = np.vstack([d["noisy_mean"], self._nuisance[key]])
            full = d_all @ factor.solve(d_all.T)
            out["noisy_marginal"] = fisher.efficient_fisher(full, 9,
                                                            fisher.COS2_PRIOR_INFORMATION)
        return out

    def noise_sd(self, jac: sens.Jacobian, t: int) -> np.ndarray:
        """Per-pixel noise sd (units of I0) of the frame, image-shaped."""
        key = (jac.velocity, tuple(jac.u), t)
        _, sd = self.factor(key, jac.values["clean"][t])
        return sd.reshape(jac.values["clean"][t].shape)


def _frames(jac: sens.Jacobian, series: bool) -> list[int]:
    return list(range(len(jac.times))) if series else [len(jac.times) - 1]


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    start = time.perf_counter()
    setup = sens.Setup(nr=args.nr, nz=args.nz)
    cache = sens.RunCache(args.out / "runs" / f"{args.nr}x{args.nz}", setup)
    ff = FrameFisher(args.density_sigma, setup.radiography, cache.dataset)
    centre = sens.centre()
    named = flyer_plate.velocities()
    last = len(setup.times) - 1

    def jac(velocity: float, u: np.ndarray, step: float, what: str) -> sens.Jacobian:
        return sens.jacobian(cache, velocity, u, step, progress=lambda it: tqdm(
            it, desc=f"{what} v={velocity:g} h={step:g}", unit="param", leave=False))

    # 1. step-size convergence at the box centre, paper speeds, every output time
    steps = sorted(args.steps, reverse=True)
    conv: dict[str, dict] = {}
    conv_bounds: dict[str, dict] = {}
    jacobians: dict[tuple[float, float], sens.Jacobian] = {}
    for name in tqdm(args.convergence_speeds, desc="convergence", unit="speed"):
        v = named[name]
        js = [jac(v, centre, h, "convergence") for h in steps]
        for h, j in zip(steps, js, strict=True):
            jacobians[(v, h)] = j
        conv[name] = {obs: sens.convergence(js, obs).tolist() for obs in sens.OBSERVABLES}
    for h in steps if {"high", "low"} <= set(args.convergence_speeds) else ():
        # bounds of the noisy high + low input with each step
        f = sum(ff.frame(jacobians[(named[s], h)], last, ("noisy",))["noisy"]
                for s in ("high", "low"))
        fd = sum(ff.frame(jacobians[(named[s], h)], last, ("density",))["density"]
                 for s in ("high", "low"))
        conv_bounds[f"{h:g}"] = {"noisy_crb": fisher.crb(f).tolist(),
                                 "density_crb": fisher.crb(fd).tolist()}

    # 2. Jacobians at the chosen step: sweep speeds at the centre, paper speeds at LHS points
    speeds = sorted(set(args.sweep) | set(named.values()))
    for v in tqdm(speeds, desc="sweep speeds", unit="speed"):
        if (v, args.step) not in jacobians:
            jacobians[(v, args.step)] = jac(v, centre, args.step, "sweep")
    points = [centre, *list(sens.latin_hypercube(args.lhs, seed=0))] if args.lhs else [centre]
    point_jacs: dict[str, list[sens.Jacobian]] = {}
    for name in ("low", "medium", "high"):
        point_jacs[name] = [jacobians[(named[name], args.step)]]
        for i, u in enumerate(points[1:]):
            point_jacs[name].append(jac(named[name], u, args.step, f"point {i + 1}"))

    # 3. bounds for the paper's six inputs (+ noisy and clean+Poisson radiographs)
    table: dict[str, dict] = {}
    for label, (names, series) in tqdm(INPUTS.items(), desc="inputs", unit="input"):
        per_point = []
        for p in range(len(points)):
            total = {k: np.zeros((9, 9)) for k in KINDS}
            for name in names:
                j = point_jacs[name][p]
                for t in _frames(j, series):
                    for k, f in ff.frame(j, t).items():
                        total[k] += f
            per_point.append(total)
        table[label] = {}
        for k in KINDS:
            f_centre = per_point[0][k]
            f_mean = np.mean([pp[k] for pp in per_point], axis=0)
            table[label][k] = {"crb": fisher.crb(f_centre).tolist(),
                               "van_trees": fisher.van_trees(f_mean).tolist(),
                               "fisher_centre": f_centre.tolist(), "fisher_mean": f_mean.tolist()}

    # 4. sweep of speed pairs (noisy radiograph and density at 12 µs, centre)
    sweep_speeds = sorted(args.sweep)
    frame = {v: ff.frame(jacobians[(v, args.step)], last) for v in sweep_speeds}
    pairs = list(itertools.combinations_with_replacement(range(len(sweep_speeds)), 2))
    sweep: dict[str, dict] = {}
    for k in ("noisy", "noisy_marginal", "density"):
        d_opt, log_sum, bounds = [], [], []
        for a, b in pairs:
            f = frame[sweep_speeds[a]][k] + (frame[sweep_speeds[b]][k] if b != a else 0.0)
            vt = fisher.van_trees(f)
            d_opt.append(fisher.d_criterion(f))
            log_sum.append(-float(np.sum(np.log(vt))))
            bounds.append(vt.tolist())
        sweep[k] = {"pairs": pairs, "d_criterion": d_opt, "neg_sum_log_vt": log_sum,
                    "van_trees": bounds}

    # 5. figures
    args.figures.mkdir(parents=True, exist_ok=True)
    panels, units = [], []
    ds = cache.dataset(named["high"], centre)
    dz = float(ds["z"][1] - ds["z"][0])
    z0, z1 = float(ds["z"][0]) - dz / 2, float(ds["z"][-1]) + dz / 2
    rmax = float(ds["r"][-1] + (ds["r"][1] - ds["r"][0]) / 2)
    for name in ("high", "low"):
        j = jacobians[(named[name], args.step)]
        panels.append((f"ρ_Al, {name}", j.derivative["density"][:, last], (0, rmax, z0, z1)))
        units.append("∂ρ/∂u (g/cm³ per box width)")
        snr = j.derivative["noisy_mean"][:, last] / ff.noise_sd(j, last)[None]
        panels.append((f"radiograph, {name}", snr, (-rmax, rmax, z0, z1)))
        units.append("∂μ/∂u ÷ noise sd (per box width)")
    fig_maps = figures.sensitivity_maps(panels, args.figures / "information_limit_maps.png",
                                        units)
    fig_conv = figures.convergence(
        steps, {f"{obs}, {name}": np.asarray(conv[name][obs])
                for name in args.convergence_speeds for obs in ("density", "noisy_mean")},
        args.figures / "information_limit_convergence.png")
    n = len(sweep_speeds)
    matrix = np.full((n, n), np.nan)
    for (a, b), score in zip(pairs, sweep["noisy"]["d_criterion"], strict=True):
        matrix[b, a] = score
    paper = ((sweep_speeds.index(named["high"]), sweep_speeds.index(named["low"]))
             if {named["low"], named["high"]} <= set(sweep_speeds) else None)
    fig_sweep = figures.sweep(sweep_speeds, matrix, args.figures / "information_limit_sweep.png",
                              "log det(F + J_prior), noisy radiographs", paper)

    wall = time.perf_counter() - start
    results = {
        "command": " ".join(["python workflows/information_limit.py", *(argv or sys.argv[1:])]),
        "machine": f"{platform.node()} {platform.machine()} {platform.processor()}",
        "wall_s": wall, "hydro_runs_made": cache.runs, "grid": [args.nr, args.nz],
        "times_s": list(setup.times), "steps": steps, "step": args.step,
        "density_sigma": args.density_sigma, "points": [p.tolist() for p in points],
        "parameters": list(sens.PARAMETERS), "convergence": conv,
        "convergence_bounds": conv_bounds, "inputs": table, "sweep_speeds": sweep_speeds,
        "sweep": sweep, "figures": [str(fig_maps), str(fig_conv), str(fig_sweep)],
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "results.json").write_text(json.dumps(results, indent=1))
    (args.out / "report.md").write_text(_report(results))
    print(f"wrote {args.out / 'results.json'}, {args.out / 'report.md'}; "
          f"{cache.runs} hydro runs, {wall:.0f} s")
    return 0


def _report(r: dict) -> str:
    out = [f"command: `{r['command']}`; {r['hydro_runs_made']} hydro runs made; "
           f"wall {r['wall_s']:.0f} s", ""]
    for name, per_obs in r["convergence"].items():
        for obs, change in per_obs.items():
            out += [f"### convergence, {name}, {obs}", "",
                    report.convergence_table(r["steps"], np.asarray(change)), ""]
    out += ["### CRB (box widths) of high + low at each step", "",
            report.bounds_table({f"h = {h}": {"noisy": b["noisy_crb"], "density": b["density_crb"]}
                                 for h, b in r["convergence_bounds"].items()},
                                kinds=("noisy", "density")), ""]
    for kind in KINDS:
        rows = {}
        for label, entry in r["inputs"].items():
            e = entry[kind]
            rows[label] = {"crb": e["crb"], "van_trees": e["van_trees"],
                           "van_trees_prior_sd": report.prior_sd(e["van_trees"])}
        out += [f"### bounds, {kind} (box widths; last row per input in prior sds)", "",
                report.bounds_table(rows, kinds=("crb", "van_trees", "van_trees_prior_sd")), ""]
    for kind, s in r["sweep"].items():
        out += [f"### sweep, {kind}", "",
                report.sweep_table(r["sweep_speeds"], s["pairs"],
                                   {"log det J": s["d_criterion"],
                                    "−Σ log VT": s["neg_sum_log_vt"]}, s["van_trees"]), ""]
    return "\n".join(out)


if __name__ == "__main__":
    sys.exit(main())
