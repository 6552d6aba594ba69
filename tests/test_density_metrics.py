"""The density-reconstruction metrics against hand computation, and the paper's ROI boxes."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "workflows"))

from pipeline.density_metrics import paper_rois, region_errors

# The paper's grid: 64 × 488 cells of 0.025 cm, r ∈ [0, 1.6], z ∈ [0, 12.2].
R_C = (np.arange(64) + 0.5) * 0.025
Z_C = (np.arange(488) + 0.5) * 0.025


def test_paper_boxes_are_the_papers():
    assert paper_rois() == {"high": {"r": (0.0, 1.5), "z": (1.25, 6.0)},
                            "low": {"r": (0.0, 1.5), "z": (7.75, 9.5)}}


def test_errors_per_region_by_hand():
    """Error +0.1 g/cm³ in the high-speed box only, plus 0.5 in one cell just below it.

    Cells whose centres lie in r ≤ 1.5: j = 0 … 59 (60); in 1.25 ≤ z ≤ 6.0: k = 50 … 239
    (190); in 7.75 ≤ z ≤ 9.5: k = 310 … 379 (70). The extra cell (k = 49, z = 1.2375) is
    outside every box.
    """
    true = np.full((488, 64), 2.0)
    pred = true.copy()
    pred[50:240, :60] += 0.1
    pred[49, 0] += 0.5
    e = region_errors(pred, true, Z_C, R_C)
    n_box, n_all = 60 * 190, 64 * 488
    assert e["roi_high"] == pytest.approx({"rmse": 0.1, "mae": 0.1, "linf": 0.1}, rel=1e-9)
    assert e["roi_low"] == {"rmse": 0.0, "mae": 0.0, "linf": 0.0}
    whole = {"rmse": np.sqrt((n_box * 0.01 + 0.25) / n_all),
             "mae": (n_box * 0.1 + 0.5) / n_all, "linf": 0.5}
    assert e["whole"] == pytest.approx(whole, rel=1e-9)


def test_the_low_box_counts_its_cells():
    true = np.zeros((488, 64))
    pred = np.zeros((488, 64))
    pred[310:380, :60] = -0.2  # exactly the low box: RMSE 0.2, and 0 in the high box
    pred[380, :] = 1.0  # first row above it (z = 9.5125): outside
    e = region_errors(pred, true, Z_C, R_C, ["roi_low", "roi_high"])
    assert e["roi_low"] == pytest.approx({"rmse": 0.2, "mae": 0.2, "linf": 0.2}, rel=1e-9)
    assert e["roi_high"]["linf"] == 0.0


@pytest.mark.parametrize(("regions", "match"), [
    (["roi_medium"], "unknown region 'roi_medium'"),
    (["high"], "unknown region 'high'"),
])
def test_unknown_region_is_named(regions, match):
    with pytest.raises(ValueError, match=match):
        region_errors(np.zeros((488, 64)), np.zeros((488, 64)), Z_C, R_C, regions)


def test_shape_mismatch_is_named():
    with pytest.raises(ValueError, match=r"\(\.\.\., 488, 64\)"):
        region_errors(np.zeros((488, 63)), np.zeros((488, 63)), Z_C, R_C)
