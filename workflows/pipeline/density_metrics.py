"""Density-reconstruction errors as the paper's tables give them: whole field and ROIs.

RMSE = √(mean e²), MAE = mean |e|, L∞ = max |e| of e = ρ̂ − ρ (g/cm³) over the cells of a
region (`r2pvae.metrics.density_errors`). Regions: `whole` (every cell) and `roi_<speed>` for
each box of `paper_tables.yaml` `density_roi` ((r, z) in cm; a cell counts when its centre
lies inside, bounds included).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .report_stage import paper_tables


def paper_rois() -> dict[str, dict[str, tuple[float, float]]]:
    """speed → {"r": (lo, hi), "z": (lo, hi)} in cm, the paper's boxes (`density_roi`)."""
    boxes = paper_tables()["density_roi"]
    return {speed: {axis: (float(box[axis][0]), float(box[axis][1])) for axis in ("r", "z")}
            for speed, box in boxes.items()}


def region_errors(pred: np.ndarray, true: np.ndarray, z: np.ndarray, r: np.ndarray,
                  regions: Sequence[str] = ("whole", "roi_high", "roi_low"),
                  ) -> dict[str, dict[str, float]]:
    """region → {"rmse", "mae", "linf"} (g/cm³) of (..., nz, nr) fields on centres z, r (cm).

    A region is `whole` or `roi_<speed>` with a box in `density_roi`; any other name raises
    `ValueError` naming it.
    """
    from r2pvae.metrics import density_errors

    pred, true = np.asarray(pred, np.float64), np.asarray(true, np.float64)
    if pred.shape != true.shape or pred.shape[-2:] != (len(z), len(r)):
        raise ValueError(f"region_errors: pred {pred.shape} and true {true.shape} must both "
                         f"be (..., nz, nr) = (..., {len(z)}, {len(r)})")
    rois = paper_rois()
    out = {}
    for name in regions:
        if name == "whole":
            out[name] = density_errors(pred, true)
            continue
        speed = name.removeprefix("roi_")
        if not name.startswith("roi_") or speed not in rois:
            known = ", ".join(["whole", *(f"roi_{s}" for s in rois)])
            raise ValueError(f"region_errors: unknown region {name!r} (known: {known})")
        box = {axis: list(bounds) for axis, bounds in rois[speed].items()}
        out[name] = density_errors(pred, true, np.asarray(z), np.asarray(r), box)
    return out
