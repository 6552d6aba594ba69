"""Accuracy of the classical baseline (`radiography.inversion`) on synthetic cases.

1. A known field, ρ = exp(−r²/σ²) (σ = 0.5 cm, 64 cells on r ∈ [0, 1.6]), its projection
   √π σ exp(−x²/σ²) known in closed form, plus white noise of 1 % of its peak, 200 rows of
   independent noise: our Tikhonov inverse of the exact column-averaged matrix (radial
   penalty only, λ chosen on 200 validation rows) against PyAbel's basex (its `reg` chosen
   the same way) and three-point (no parameter), each against the truth on its own grid.
2. The fixture flyer-plate scene at the paper's 64 × 488 (steel flyer, wall, bottom; porous
   aluminium with a compressed zone of random depth and strength), 4 validation and 4 test
   cases per noise preset, the paper's density metrics over the whole field and both ROIs.

3. With `--limits`: in-population noise with groups of components switched off.
4. With `--tv`: noisy step fields at 16 × 24, validated Tikhonov against validated TV; TV's
   cost and convergence on one flyer frame at 64 × 488.

    python workflows/bench_baseline.py [--limits] [--tv]
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
from scipy.special import erf

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "workflows"))

from pipeline import baseline_stage  # noqa: E402

SIGMA, NR, R = 0.5, 64, 1.6
WEIGHTS = np.logspace(-8, 6, 29)


def known_field(rng: np.random.Generator, rows: int, noise: float) -> dict[str, np.ndarray]:
    from radiography import grid

    r_edges = np.linspace(0.0, R, NR + 1)
    x_edges = grid.detector_edges(r_edges)
    xa, xb = x_edges[:-1], x_edges[1:]
    peak = np.sqrt(np.pi) * SIGMA
    column_mean = peak * SIGMA * np.sqrt(np.pi) / 2 * (erf(xb / SIGMA) - erf(xa / SIGMA)) / (
        xb - xa)
    a, b = r_edges[:-1], r_edges[1:]
    cell_mean = SIGMA**2 * (np.exp(-(a**2) / SIGMA**2) - np.exp(-(b**2) / SIGMA**2)) / (
        b**2 - a**2)
    dr = R / NR
    x_point = dr * np.arange(NR)  # PyAbel's grid: column 0 on the axis
    return {
        "ours_in": column_mean + rng.normal(0.0, noise * peak, (rows, column_mean.size)),
        "ours_true": np.broadcast_to(cell_mean, (rows, NR)),
        "abel_in": peak * np.exp(-(x_point**2) / SIGMA**2)
        + rng.normal(0.0, noise * peak, (rows, NR)),
        "abel_true": np.broadcast_to(np.exp(-(x_point**2) / SIGMA**2), (rows, NR)),
        "r_edges": r_edges, "x_edges": x_edges, "dr": np.asarray(dr),
    }


def compare_with_pyabel() -> None:
    import abel

    from radiography.inversion import TikhonovAbel, rmse

    val = known_field(np.random.default_rng(0), 200, 0.01)
    test = known_field(np.random.default_rng(1), 200, 0.01)
    inv = TikhonovAbel(val["r_edges"], val["x_edges"])
    ours_val = [rmse(inv.invert(val["ours_in"], w, 0.0), val["ours_true"]) for w in WEIGHTS]
    lam = WEIGHTS[int(np.argmin(ours_val))]

    def basex(data, reg):
        return abel.basex.basex_transform(data, reg=reg, dr=float(val["dr"]), verbose=False,
                                          basis_dir=None)

    regs = np.logspace(-2, 4, 25)
    basex_val = [rmse(basex(val["abel_in"], g), val["abel_true"]) for g in regs]
    reg = regs[int(np.argmin(basex_val))]
    def three_point(data):
        return abel.dasch.three_point_transform(data, basis_dir=None, dr=float(val["dr"]))

    def ours_rmse(case, w):
        return rmse(inv.invert(case["ours_in"], w, 0.0), case["ours_true"])

    print("known field exp(-r²/0.25), 64 cells, noise 1 % of the peak projection, RMSE "
          "(g/cm³, peak 1) on 200 test rows:")
    print(f"  ours, Tikhonov λ = {lam:.3g} cm² (validation)  {ours_rmse(test, lam):.4f}")
    for w in (lam * 1e-3, lam * 1e3, 0.0):
        print(f"  ours, λ = {w:.3g} cm²  {ours_rmse(test, w):.4f}")
    print(f"  PyAbel basex, reg = {reg:.3g} (validation)  "
          f"{rmse(basex(test['abel_in'], reg), test['abel_true']):.4f}")
    print(f"  PyAbel three_point  {rmse(three_point(test['abel_in']), test['abel_true']):.4f}")
    clean = known_field(np.random.default_rng(2), 1, 0.0)
    print(f"  no noise: ours λ = 0  {ours_rmse(clean, 0.0):.2e}, basex reg = 0  "
          f"{rmse(basex(clean['abel_in'], 0.0), clean['abel_true']):.2e}, three_point  "
          f"{rmse(three_point(clean['abel_in']), clean['abel_true']):.2e}")


def _fixture():
    spec = importlib.util.spec_from_file_location(
        "synthetic", ROOT / "packages/radiography/tests/fixtures/synthetic.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def flyer_case(rng: np.random.Generator, nr: int = 64, nz: int = 488):
    """One frame: the fixture's steel, the sample compressed by 1 + c above depth z_s."""
    s = _fixture()
    re, ze, r, z = s.uniform_grid(nr, nz, 1.6, 12.2)
    steel = (s.box_fraction(re, ze, 0.0, 1.5, 10.1, 12.1) + s.box_fraction(re, ze, 1.5, 1.6, 0.0,
             10.0) + s.box_fraction(re, ze, 0.0, 1.6, 0.0, 0.5)
             - s.box_fraction(re, ze, 1.5, 1.6, 0.0, 0.5))
    z_s, c = rng.uniform(2.0, 9.0), rng.uniform(0.1, 0.4)
    al = s.RHO_AL_POROUS * s.box_fraction(re, ze, 0.0, 1.5, 0.5, 10.0) * np.where(
        z[:, None] > z_s, 1.0 + c, 1.0)
    pd = np.stack([s.RHO_STEEL * steel, al])[None]
    return s.schema_dataset(pd, r, z, ["steel", "aluminum"], [0.0])


def flyer_cases(preset: str, seeds: range, steel: str, disable: tuple[str, ...] = ()
                ) -> tuple[baseline_stage.Cases, dict]:
    import radiography
    from radiography import calibration, grid

    t, flat, dark, known, truth = [], [], [], [], []
    for seed in seeds:
        ds = flyer_case(np.random.default_rng(seed))
        rad = radiography.radiograph(ds, noise=preset, seed=seed,
                                     config={"disable": list(disable)})
        frame = rad["noisy"].values[0]
        p = {n: float(rad[n].values[0]) for n in ("background_level", "background_a",
                                                  "background_b", "scatter_kappa")}
        d = calibration.background_dark(frame, p["background_level"], p["background_a"],
                                        p["background_b"], p["scatter_kappa"])
        t.append(frame)
        dark.append(d)
        flat.append(d + 1.0 + np.nan_to_num(p["scatter_kappa"]))
        xi_st, xi_al = rad["mass_attenuation"].values
        rho_a_st = rad["areal_density"].values[0, 0]
        known.append(xi_st * rho_a_st if steel == "subtracted" else np.zeros_like(frame))
        truth.append(ds["partial_density"].values[0, 1])
    r_edges = grid.radial_edges(ds["r"].values)
    g = {"r": ds["r"].values, "z": ds["z"].values, "xi_al": float(xi_al),
         "r_edges": r_edges, "x_edges": grid.detector_edges(r_edges)}
    return baseline_stage.Cases(*map(np.stack, (t, flat, dark, known, truth))), g


def _row(preset: str, steel: str, disable: tuple[str, ...] = ()) -> str:
    from radiography.inversion import TikhonovAbel

    val, g = flyer_cases(preset, range(4), steel, disable)
    test, _ = flyer_cases(preset, range(100, 104), steel, disable)
    inverse = TikhonovAbel(g["r_edges"], g["x_edges"])
    mask = baseline_stage.roi_mask(g["z"], g["r"], "high")
    res = baseline_stage.evaluate_cases(inverse, g["xi_al"], val, test, g["z"], g["r"],
                                        ["whole", "roi_high", "roi_low"], WEIGHTS, mask)
    cells = [" / ".join(f"{e[m]:.3g}" for m in ("rmse", "mae", "linf"))
             for e in res["errors"].values()]
    return f"{res['weight_cm2']:.3g} | " + " | ".join(cells) + " |"


def flyer_table() -> None:
    print("\nflyer-plate fixture scene, 64 × 488, 4 validation / 4 test cases; errors of the "
          "aluminium density (g/cm³), RMSE / MAE / L∞; λ chosen on the validation split's "
          "high-speed ROI")
    print("| noise | steel | λ (cm²) | whole | ROI high | ROI low |")
    print("|---|---|---|---|---|---|")
    for preset in ("none", "in_population", "ood"):
        for steel in ("subtracted", "equivalent"):
            print(f"| {preset} | {steel} | " + _row(preset, steel))


def limits_table() -> None:
    """In-population noise with components switched off: what limits the baseline."""
    print("\nin_population, steel subtracted, components off:")
    print("| off | λ (cm²) | whole | ROI high | ROI low |")
    print("|---|---|---|---|---|")
    for off in (("gamma", "photon"), ("source_blur", "detector_blur", "scatter"),
                ("source_blur", "detector_blur", "scatter", "background")):
        print(f"| {', '.join(off)} | " + _row("in_population", "subtracted", off))


def tv_small() -> None:
    """Step fields at 16 × 24 with 2 % noise: validated Tikhonov against validated TV."""
    from radiography import abel, grid
    from radiography.inversion import TikhonovAbel, choose_weight, rmse
    from radiography.tv import TVAbel

    r_edges = np.linspace(0.0, 1.6, 17)
    inv = TikhonovAbel(r_edges, grid.detector_edges(r_edges))
    r_c, z_c = grid.centres(r_edges), np.linspace(0.0, 3.0, 24)

    def case(seed):
        rng = np.random.default_rng(seed)
        z_s, c = rng.uniform(0.8, 2.2), rng.uniform(0.2, 0.5)
        rho = 2.0 * (r_c[None, :] < 1.2) * np.where(z_c[:, None] > z_s, 1.0 + c, 1.0)
        b = abel.project(rho, inv.matrix)
        noise = np.random.default_rng(seed + 1000).normal(0.0, 0.02 * b.max(), b.shape)
        return b + noise, rho

    val, test = [case(s) for s in range(4)], [case(s) for s in range(100, 104)]
    lam, _ = choose_weight(inv, val, np.logspace(-6, 1, 15))
    tv = TVAbel(inv, start_weight=lam)
    alpha, _ = choose_weight(tv, val, np.logspace(-4, 0, 9))
    areal, truth = np.stack([c[0] for c in test]), np.stack([c[1] for c in test])
    print(f"\nstep fields 16 × 24, 2 % noise, 4 validation / 4 test: Tikhonov λ = {lam:.3g} "
          f"RMSE {rmse(inv.invert(areal, lam), truth):.3f}; TV α = {alpha:.3g} "
          f"RMSE {rmse(tv.invert(areal, alpha), truth):.3f} g/cm³")


def tv_flyer_frame() -> None:
    """One in-population validation frame of the flyer scene at 64 × 488: TV's cost and
    convergence (ROI-high RMSE) against the Tikhonov start at λ = 1e3 cm²."""
    import time

    from radiography.inversion import TikhonovAbel, rmse
    from radiography.tv import TVAbel

    val, g = flyer_cases("in_population", range(1), "subtracted")
    inv = TikhonovAbel(g["r_edges"], g["x_edges"])
    mask = baseline_stage.roi_mask(g["z"], g["r"], "high")
    b, truth = baseline_stage.areal(val, g["xi_al"]), val.truth[:, mask]
    print(f"flyer frame 64 × 488, ROI-high RMSE: Tikhonov λ = 1e3  "
          f"{rmse(inv.invert(b, 1e3)[:, mask], truth):.3f}")
    for iterations, alpha in ((1000, 10.0), (300, 30.0), (300, 100.0), (300, 300.0)):
        start = time.perf_counter()
        out = TVAbel(inv, 1e3, iterations, tol=1e-6).invert(b, alpha)
        print(f"  TV α = {alpha:g}, {iterations} iterations  {rmse(out[:, mask], truth):.3f} "
              f"({time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    compare_with_pyabel()
    flyer_table()
    if "--limits" in sys.argv:
        limits_table()
    if "--tv" in sys.argv:
        tv_small()
        tv_flyer_frame()
