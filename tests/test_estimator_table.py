"""The estimator tables: numbers that mathematics fixes.

Hand-made posterior samples whose r, MAPE, coverage and sd are known exactly; a bound file
with known CRBs (ratio, range, the Gaussian r ceiling); the verdict against the paper's r;
the config's digests (adding an estimator or a seed leaves the others' digests alone).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

WORKFLOWS = Path(__file__).resolve().parent.parent / "workflows"
sys.path.insert(0, str(WORKFLOWS))

from pipeline import config as study_config  # noqa: E402
from pipeline import estimator_table, estimators, runner  # noqa: E402

NAMES = ["rho0", "rho_p", "cs", "s", "gamma0", "ps", "pe", "ce", "n"]


def _samples() -> tuple[np.ndarray, np.ndarray]:
    """Four cases, nine parameters; case i's samples are mean_i + sd · (−1, 0, +1) (sd 0.5 ·
    (d+1)), so each posterior sd (ddof 1) is exactly sd, and the posterior mean is truth + e
    with e = (+0.1, −0.1, +0.1, −0.1) · (d + 1)."""
    truth = np.array([[1.0], [2.0], [3.0], [4.0]]) * np.arange(1, 10)[None, :]
    err = np.array([[0.1], [-0.1], [0.1], [-0.1]]) * np.arange(1, 10)[None, :]
    sd = 0.5 * np.arange(1, 10)
    offsets = np.array([-1.0, 0.0, 1.0])
    samples = (truth + err)[:, None, :] + offsets[None, :, None] * sd[None, None, :]
    return samples, truth


def test_metrics_of_hand_made_samples():
    from r2pvae.evaluate import evaluate_samples

    samples, truth = _samples()
    m = evaluate_samples(samples, truth, NAMES, np.ones(9))
    for d, name in enumerate(NAMES):
        k = d + 1
        assert m["posterior_sd_mean"][name] == pytest.approx(0.5 * k)
        assert m["posterior_sd_rms"][name] == pytest.approx(0.5 * k)
        assert m["rmse"][name] == pytest.approx(0.1 * k)
        # MAPE: mean of 0.1 k / (i k) over i = 1..4, in percent
        assert m["mape_percent"][name] == pytest.approx(100 * 0.1 * np.mean(1 / np.arange(1, 5)))
        # pred = k (i + 0.1 (−1)^(i+1)): r of (1.1, 1.9, 3.1, 3.9) with (1, 2, 3, 4)
        pred, t = np.array([1.1, 1.9, 3.1, 3.9]), np.arange(1.0, 5.0)
        assert m["pearson_r"][name] == pytest.approx(np.corrcoef(pred, t)[0, 1])
    levels = np.asarray(m["levels"])
    i50 = int(np.argmin(np.abs(levels - 0.5)))
    # the central 50 % interval of (−sd, 0, +sd) is ±sd/2 about the mean: the truth, 0.1 k
    # away, lies inside (0.1 k < 0.25 k)
    assert all(m["coverage"][n][i50] == 1.0 for n in NAMES)


def _bound_file(tmp_path: Path, crb_centre: list[float], crb_other: list[float],
                fisher: np.ndarray) -> Path:
    box = {n: [0.0, 2.0 * (d + 1)] for d, n in enumerate(NAMES)}  # width 2 k
    entry = {"crb": list(crb_centre), "van_trees": [0.1] * 9, "fisher": fisher.tolist()}
    data = {"parameters": NAMES, "box": box, "grid": [16, 122], "step": 1e-3,
            "points": [[0.5] * 9, [0.3] * 9],
            "per_point": [{"noisy_marginal": entry},
                          {"noisy_marginal": {**entry, "crb": list(crb_other)}}],
            "mean": {"noisy_marginal": entry}}
    path = tmp_path / "bound.json"
    path.write_text(json.dumps(data))
    return path


def test_ratio_to_a_known_bound_and_the_r_ceiling(tmp_path):
    from r2pvae.evaluate import evaluate_samples

    samples, truth = _samples()
    m = evaluate_samples(samples, truth, NAMES, np.ones(9))
    f = np.diag(np.arange(1.0, 10.0) * 12.0)  # F_kk = 12 k: r² = F/(F + 12) = k/(k+1)
    path = _bound_file(tmp_path, [0.125] * 9, [0.5] * 9, f)
    bound = estimator_table.read_bound(path)
    paper = [0.9] * 9
    rows = estimator_table.rows(m, NAMES, bound.box, bound, paper, [1.0] * 9)
    for d, row in enumerate(rows):
        k = d + 1
        assert row["sd_box"] == pytest.approx(0.5 * k / (2.0 * k))  # 0.25 box widths
        assert row["crb"] == pytest.approx(0.125)
        assert row["sd_over_crb"] == pytest.approx(2.0)
        assert row["crb_points"] == (pytest.approx(0.125), pytest.approx(0.5))
        assert row["r_ceiling"] == pytest.approx(math.sqrt(k / (k + 1)))
    lines = estimator_table.markdown(rows, {})
    assert lines[2].startswith("| rho0 |") and "| 0.250 | 0.125 | 0.125–0.5 | 2 |" in lines[2]


def test_r_ceiling_without_information_is_zero_and_correlated_information_is_shared():
    assert estimator_table.gaussian_r_ceiling(np.zeros((3, 3)), 1 / 12) == pytest.approx(0.0)
    # one direction informed: F = a u uᵀ with u = (1, 1)/√2; posterior covariance is
    # v (I − c u uᵀ) with c = a v / (1 + a v); each coordinate's r² = c / 2
    a, v = 36.0, 1 / 12
    u = np.array([1.0, 1.0]) / math.sqrt(2)
    r = estimator_table.gaussian_r_ceiling(a * np.outer(u, u), v)
    assert r == pytest.approx(np.full(2, math.sqrt(a * v / (1 + a * v) / 2)))


def test_verdict_needs_every_goal_r_above_the_paper_and_every_coverage_in_band():
    def row(name, r, paper, band=True, ceiling=0.9):
        return {"parameter": name, "r": r, "paper_r": paper, "in_band_50": band,
                "in_band_90": True, "r_ceiling": ceiling}

    good = [row("cs", 0.5, 0.473), row("s", 0.5, 0.474), row("n", 0.2, 0.188)]
    assert estimator_table.verdict(good)["met"]
    assert not estimator_table.verdict([*good[:2], row("n", 0.18, 0.188)])["met"]
    off = estimator_table.verdict([*good, row("rho0", 0.99, 0.997, band=False)])
    assert not off["met"] and off["beats_paper"] == {"cs": True, "s": True, "n": True}
    assert estimator_table.verdict([row("n", 0.1, 0.188, ceiling=0.05)])["bound_allows"] == \
        {"n": False}


def test_binomial_band_of_the_table_is_the_exact_one():
    from scipy.stats import binom

    from r2pvae.metrics import binomial_band

    lo, hi = binomial_band(500, [0.5, 0.9])
    # the smallest k with P(X ≤ k) ≥ 0.025 (0.975), X ~ Binomial(500, p), over 500
    for i, p in enumerate((0.5, 0.9)):
        assert lo[i] == pytest.approx(binom.ppf(0.025, 500, p) / 500)
        assert hi[i] == pytest.approx(binom.ppf(0.975, 500, p) / 500)


def _config(**estimator_section):
    doc = {"name": "t", "train": {"experiments": ["r2p_noisy"], "set": {"a": 1}}}
    if estimator_section:
        doc["estimators"] = estimator_section
    return study_config.from_mapping(doc)


def test_adding_estimators_or_seeds_keeps_every_other_digest():
    plain = _config()
    one = _config(experiments=["r2p_noisy_flow"], noise_draws=2)
    two = _config(experiments=["r2p_noisy_flow", "r2p_noisy"], seeds=[0, 1], noise_draws=2)
    g = runner.digests(plain)["generate"]
    # the paper experiments' digest is the plain study's train digest, with or without
    assert one.paper_train_digest(g) == two.paper_train_digest(g) == runner.digests(plain)["train"]
    assert runner.digests(one)["train"] != runner.digests(plain)["train"]
    assert estimators.run_digest(one, g, "r2p_noisy_flow", 0) == \
        estimators.run_digest(two, g, "r2p_noisy_flow", 0)
    assert estimators.run_digest(two, g, "r2p_noisy_flow", 1) != \
        estimators.run_digest(two, g, "r2p_noisy_flow", 0)
    more = _config(experiments=["r2p_noisy_flow"], noise_draws=3)
    assert estimators.run_digest(more, g, "r2p_noisy_flow", 0) != \
        estimators.run_digest(one, g, "r2p_noisy_flow", 0)
    assert [n for n, _ in estimators.evaluations(two)] == [
        "est_r2p_noisy_flow_s0", "est_r2p_noisy_flow_s1", "est_r2p_noisy_flow_ensemble",
        "est_r2p_noisy_s0", "est_r2p_noisy_s1", "est_r2p_noisy_ensemble"]


@pytest.mark.parametrize("section, key", [
    ({"experiments": ["r2p_clean"]}, "estimators.experiments"),
    ({"experiments": ["r2p_noisy"], "seeds": [0, 0]}, "estimators.seeds"),
    ({"experiments": ["r2p_noisy"], "noise_draws": -1}, "estimators.noise_draws"),
    ({"experiments": ["r2p_noisy"], "bogus": 1}, "estimators.bogus"),
])
def test_bad_estimator_section_names_the_key(section, key):
    with pytest.raises(study_config.StudyConfigError, match=key):
        _config(**section)
