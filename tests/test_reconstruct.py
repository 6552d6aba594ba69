"""The reconstruction stage's errors on constructed fields, whose answers are known by hand.

Truth T on a 4 × 3 grid; draws T + a and T − a (a constant a), the run at the posterior mean
T + b: the mean of the draws' runs is T (error 0), each draw is off by a everywhere (RMSE = MAE
= L∞ = a, spread = a), the posterior-mean run by b. A failed draw is left out of the averages.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "workflows"))

from pipeline import config as study_config
from pipeline.reconstruct_runs import RunTask, load, save
from pipeline.reconstruct_stage import (
    average,
    box_mask,
    case_errors,
    tasks_for,
    truncated_draws,
)

Z = np.array([1.5, 2.5, 3.5, 7.0])  # cm: three centres inside the high-speed ROI (1.25-6.0)
R = np.array([0.2, 0.8, 1.55])      # cm: two inside (0-1.5)


def _truth() -> np.ndarray:
    return np.arange(12.0).reshape(4, 3) / 10.0 + 1.0


def test_constant_offsets_give_the_hand_computed_errors():
    t, a, b = _truth(), 0.03, 0.01
    got = case_errors(t + b, [t + a, t - a], t, Z, R, "high")
    for region in ("whole", "roi_high"):
        for metric in ("rmse", "mae", "linf"):
            assert got["mean_field"][region][metric] == pytest.approx(0.0, abs=1e-15)
            assert got["samples"][region][metric] == pytest.approx(a, rel=1e-12)
            assert got["samples_sd"][region][metric] == pytest.approx(0.0, abs=1e-15)
            assert got["posterior_mean"][region][metric] == pytest.approx(b, rel=1e-12)
    assert got["spread"] == pytest.approx(a, rel=1e-12)


def test_the_roi_counts_only_the_cells_inside_the_box():
    """An error only in the cell outside the ROI (z = 7 cm) moves the whole-field numbers, not
    the ROI's: RMSE over 12 cells = e/√12, MAE e/12."""
    t = _truth()
    run = t.copy()
    run[3, 0] += 0.12
    got = case_errors(run, [run, run], t, Z, R, "high")["posterior_mean"]
    assert got["whole"]["rmse"] == pytest.approx(0.12 / np.sqrt(12), rel=1e-12)
    assert got["whole"]["mae"] == pytest.approx(0.01, rel=1e-12)
    assert got["whole"]["linf"] == pytest.approx(0.12, rel=1e-12)
    assert got["roi_high"] == {"rmse": 0.0, "mae": 0.0, "linf": 0.0}


def test_the_case_average_and_a_missing_method():
    t = _truth()
    one = case_errors(t + 0.02, [t + 0.04, t], t, Z, R, "high")
    two = case_errors(None, [t - 0.06, t], t, Z, R, "high")  # its posterior-mean run failed
    mean = average([one, two])
    assert mean["n_cases"] == 2
    assert mean["posterior_mean"]["whole"]["mae"] == pytest.approx(0.02)  # one case only
    assert mean["samples"]["whole"]["mae"] == pytest.approx((0.02 + 0.03) / 2)
    assert mean["mean_field"]["whole"]["linf"] == pytest.approx((0.02 + 0.03) / 2)


def test_tasks_and_their_files_resume(tmp_path):
    draws = np.arange(2 * 3 * 9, dtype=float).reshape(2, 3, 9)
    tasks = tasks_for("noisy", draws)
    assert [t.label for t in tasks[:4]] == ["mean", "0000", "0001", "0002"]
    assert tasks[0].parameters == tuple(draws[0].mean(axis=0))
    task = RunTask(1, "ood", "0002", tuple(draws[1, 2]))
    save(task, tmp_path, {"high": np.ones((4, 3), np.float32)}, "", 0.5)
    fields, error = load(task, tmp_path)
    assert error == "" and np.array_equal(fields["high"], np.ones((4, 3)))
    assert not list(tmp_path.rglob("*.tmp*"))


@pytest.mark.parametrize(("key", "value"), [("n_samples", 1), ("n_cases", -1),
                                            ("experiment", "d2p_low"), ("colour", 3),
                                            ("r2d_net", "unet"), ("r2d_set", 5)])
def test_a_bad_reconstruct_key_is_named(key, value):
    with pytest.raises(study_config.StudyConfigError, match=rf"reconstruct\.{key}"):
        study_config.load("demo", {f"reconstruct.{key}": value,
                                   "train.experiments": ["r2p_noisy"]})


def _centre_and_outside():
    from hydro.scenes.flyer_plate import parameter_box
    from r2pvae.parameters import PARAMETER_NAMES

    box = parameter_box()
    centre = np.array([0.5 * sum(box[n]) for n in PARAMETER_NAMES])
    outside = centre.copy()
    outside[PARAMETER_NAMES.index("ce")] = box["ce"][1] * 1.01
    return centre, outside


def test_the_box_keeps_its_corners_and_rejects_beyond():
    from hydro.scenes.flyer_plate import parameter_box
    from r2pvae.parameters import PARAMETER_NAMES

    box = parameter_box()
    low = np.array([box[n][0] for n in PARAMETER_NAMES])
    high = np.array([box[n][1] for n in PARAMETER_NAMES])
    centre, outside = _centre_and_outside()
    assert box_mask(np.stack([low, high, centre, outside])).tolist() == [True, True, True, False]


def test_truncated_draws_keep_the_first_in_box_draws_and_count_the_rest():
    """A sampler whose draws alternate inside / outside the box: half are accepted, and each
    case keeps its first n inside draws in order, from as many rounds as it takes."""
    centre, outside = _centre_and_outside()
    calls = []

    def sample(count, seed):
        calls.append(seed)
        draws = np.empty((2, count, 9))
        for c in range(2):
            for j in range(count):
                draws[c, j] = centre * (1 + 1e-6 * (seed * 100 + j)) if j % 2 == 0 else outside
        return draws

    draws, rate = truncated_draws(sample, 3, 2, seed=7)
    assert calls == [7]  # 2n = 6 draws, 3 inside: one round suffices
    assert rate == pytest.approx(0.5)
    assert [d.shape for d in draws] == [(3, 9), (3, 9)]
    np.testing.assert_allclose(draws[0][1], centre * (1 + 1e-6 * 702))
    assert box_mask(np.concatenate(draws)).all()
