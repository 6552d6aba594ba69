"""The classical baseline on the study's test split: no learning, one weight from validation.

Per radiograph kind (`noisy`: in-population noise, `ood`) and speed, last stored time:

1. t = (T − dark)/(flat − dark) with dark and flat from the frame's drawn background and
   scatter (`radiography.calibration`; `clean` frames: dark 0, flat 1);
2. aluminium areal density ρ_A = (−ln t − known)/ξ_Al (`radiography.inversion.areal_density`).
   Two materials: with `steel="subtracted"` the steel's attenuation ξ_st A ρ_st from the
   shard's own steel density is `known` (an oracle: the steel geometry taken as known); with
   `steel="equivalent"` nothing is subtracted and the steel reads as aluminium of density
   ξ_st ρ_st / ξ_Al (exact inside the ROIs, which hold no steel);
3. ρ̂ = TikhonovAbel.invert(ρ_A, λ) with λ of `weights` chosen on the validation split
   (`radiography.inversion.choose_weight`): the smallest RMSE inside the speed's ROI (the
   whole field for a speed without one; in `equivalent` mode the whole field's error is
   dominated by the steel read as aluminium, which no weight can fix);
4. errors against the aluminium partial density (`density_metrics.region_errors`): the whole
   field and the ROI of that speed, as in the paper's density tables.

The `reconstruct` stage runs it (`evaluate_baseline(out, target=OUT/reconstruct/baseline)`)
and the report sets it beside the hydro reconstructions and the paper's rows.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .density_metrics import paper_rois, region_errors

#: normalised transmission is clipped to at least this before −ln (OOD noise reaches 0)
T_FLOOR = 1e-3
#: λ grid (cm²): 1e-8 … 1e6, two per decade (OOD noise at 64 × 488 wants ~1e4)
DEFAULT_WEIGHTS: tuple[float, ...] = tuple(float(w) for w in np.logspace(-8, 6, 29))


def roi_mask(z: np.ndarray, r: np.ndarray, speed: str) -> np.ndarray | None:
    """(nz, nr) cells whose centres lie in the paper's box for `speed`; None without a box."""
    box = paper_rois().get(speed)
    if box is None:
        return None
    inside_z = (z >= box["z"][0]) & (z <= box["z"][1])
    inside_r = (r >= box["r"][0]) & (r <= box["r"][1])
    return inside_z[:, None] & inside_r[None, :]


@dataclass(frozen=True)
class Cases:
    """Frames of one split: transmission T, flat, dark, known attenuation (N, nz, 2 nr) and
    true aluminium density (N, nz, nr) g/cm³."""

    transmission: np.ndarray
    flat: np.ndarray | float
    dark: np.ndarray | float
    known: np.ndarray | float
    truth: np.ndarray


def areal(cases: Cases, xi: float) -> np.ndarray:
    """Aluminium areal density (N, nz, 2 nr) g/cm² of every frame."""
    from radiography.inversion import areal_density

    return areal_density(cases.transmission, xi, cases.flat, cases.dark, cases.known,
                         floor=T_FLOOR)


def evaluate_cases(inverse: Any, xi: float, validation: Cases, test: Cases,
                   z: np.ndarray, r: np.ndarray, regions: Sequence[str],
                   weights: Sequence[float] = DEFAULT_WEIGHTS,
                   mask: np.ndarray | None = None) -> dict[str, Any]:
    """Weight chosen on `validation` (RMSE over `mask`, or every cell), errors on `test` per
    region (g/cm³), as a JSON document: `errors` pooled over every cell of every test case,
    `case_mean_errors` each case's errors averaged over the cases (the paper's tables, and the
    `reconstruct` stage's).

    inverse: a `radiography.inversion.TikhonovAbel` of the grid; xi: ξ_Al (cm²/g).
    """
    from radiography.inversion import choose_weight

    cases = zip(areal(validation, xi), validation.truth, strict=True)
    best, val_rmse = choose_weight(inverse, cases, weights, mask)
    pred = inverse.invert(areal(test, xi), best)
    per_case = [region_errors(p, t, z, r, regions) for p, t in zip(pred, test.truth,
                                                                   strict=True)]
    case_mean = {g: {m: float(np.mean([c[g][m] for c in per_case])) for m in per_case[0][g]}
                 for g in regions}
    return {"weight_cm2": best, "weights_cm2": [float(w) for w in weights],
            "validation_rmse": val_rmse.tolist(), "n_validation": int(validation.truth.shape[0]),
            "n_test": int(test.truth.shape[0]),
            "errors": region_errors(pred, test.truth, z, r, regions),
            "case_mean_errors": case_mean}


def read_cases(shards: Sequence[Path], split: str, kind: str, velocity: str,
               steel: str = "subtracted", spectrum: str = "20MeV") -> tuple[Cases, dict]:
    """The `split` frames (last time) of `kind` radiographs at `velocity` from the shards.

    Returns the cases and the grid {"r", "z" (cell centres), "r_edges", "x_edges", "xi_al"}.
    """
    import h5py

    from r2pvae.data.schema import SPLITS, density_path, noise_path, radiograph_path
    from radiography import abel, attenuation, calibration, grid

    if steel not in ("subtracted", "equivalent"):
        raise ValueError(f"steel: unknown {steel!r} (subtracted or equivalent)")
    xi_st, xi_al = attenuation.coefficients(["steel", "aluminum"], spectrum)
    parts: dict[str, list[np.ndarray]] = {k: [] for k in ("t", "flat", "dark", "known", "rho")}
    r = z = None
    for path in shards:
        with h5py.File(path, "r") as f:
            rows = np.flatnonzero(np.asarray(f["split"]) == SPLITS.index(split))
            r, z = np.asarray(f["coords/r"]), np.asarray(f["coords/z"])
            if rows.size == 0:
                continue
            t = np.asarray(f[radiograph_path(kind, velocity)][rows, -1], np.float64)
            parts["t"].append(t)
            parts["rho"].append(np.asarray(f[density_path("aluminum", velocity)][rows, -1]))
            if kind == "clean":
                dark, flat = np.zeros_like(t), np.ones_like(t)
            else:
                p = {n: np.asarray(f[noise_path(kind, velocity, n)][rows, -1])
                     for n in ("background_level", "background_a", "background_b",
                               "scatter_kappa")}
                dark = np.stack([calibration.background_dark(
                    t[i], p["background_level"][i], p["background_a"][i],
                    p["background_b"][i], p["scatter_kappa"][i]) for i in range(len(rows))])
                kappa = np.nan_to_num(p["scatter_kappa"])[:, None, None]
                flat = dark + 1.0 + kappa
            parts["dark"].append(dark)
            parts["flat"].append(flat)
            if steel == "subtracted":
                rho_st = np.asarray(f[density_path("steel", velocity)][rows, -1], np.float64)
                r_edges = grid.radial_edges(r)
                matrix = abel.chord_matrix_pixel(r_edges, grid.detector_edges(r_edges))
                parts["known"].append(xi_st * np.maximum(abel.project(rho_st, matrix), 0.0))
            else:
                parts["known"].append(np.zeros_like(t))
    if not parts["t"]:
        raise ValueError(f"read_cases: no {split!r} cases in {[str(s) for s in shards]}")
    stack = {k: np.concatenate(v) for k, v in parts.items()}
    r_edges = grid.radial_edges(r)
    cases = Cases(stack["t"], stack["flat"], stack["dark"], stack["known"],
                  stack["rho"].astype(np.float64))
    return cases, {"r": r, "z": z, "r_edges": r_edges,
                   "x_edges": grid.detector_edges(r_edges), "xi_al": float(xi_al)}


def evaluate_baseline(out: Path, kinds: Sequence[str] = ("noisy", "ood"),
                      steel: str = "subtracted", spectrum: str = "20MeV",
                      weights: Sequence[float] = DEFAULT_WEIGHTS,
                      target: Path | None = None) -> dict[str, Any]:
    """Every kind × speed of the study's shards; writes `metrics.json` in `target` (default
    `OUT/evaluate/baseline`; the `reconstruct` stage puts it in `OUT/reconstruct/baseline`)."""
    import h5py

    from radiography.inversion import TikhonovAbel

    from .generate_stage import shard_dir

    shards = sorted(shard_dir(out).glob("*.h5"))
    if not shards:
        raise ValueError(f"evaluate_baseline: no shards in {shard_dir(out)}")
    with h5py.File(shards[0], "r") as f:
        velocities = [v.decode() if isinstance(v, bytes) else str(v)
                      for v in f.attrs["velocities"]]
    rois = paper_rois()
    result: dict[str, Any] = {"method": "tikhonov_abel", "steel": steel, "spectrum": spectrum}
    for kind in kinds:
        for velocity in velocities:
            val, g = read_cases(shards, "validation", kind, velocity, steel, spectrum)
            test, _ = read_cases(shards, "test", kind, velocity, steel, spectrum)
            regions = ["whole", *([f"roi_{velocity}"] if velocity in rois else [])]
            inverse = TikhonovAbel(g["r_edges"], g["x_edges"])
            result[f"{kind}/{velocity}"] = evaluate_cases(
                inverse, g["xi_al"], val, test, g["z"], g["r"], regions, weights,
                roi_mask(g["z"], g["r"], velocity))
    target = target or out / "evaluate" / "baseline"
    target.mkdir(parents=True, exist_ok=True)
    (target / "metrics.json").write_text(json.dumps(result, indent=2))
    return result
