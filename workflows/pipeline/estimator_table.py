"""The estimator tables of the report: accuracy, calibration and posterior width against the
information limit, per parameter, for noisy radiographs at high + low.

Per parameter: Pearson r and MAPE of the posterior mean (the paper's R2P-VAE on noisy
radiographs beside them), central-interval coverage at 0.5 and 0.9 (outside the 95 % binomial
band of the test-set size: marked `*`), the mean posterior sd in box widths (sd ÷ (hi − lo)
of the paper's box), the Cramér–Rao bound (box widths) and their ratio, the van Trees bound,
and the r that the Fisher information allows in the linear-Gaussian approximation: with prior
variance v = 1/12 (uniform on the box) and information F, the posterior covariance is
(F + I/v)⁻¹ and the posterior mean's correlation with the truth r = sqrt(1 − [(F + I/v)⁻¹]_kk / v).
The bounds come from `workflows/estimator_bound.py` (file `estimators.bound`); nothing here is
computed from hydro runs.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

#: variance of the uniform prior on the box, in box widths²
PRIOR_VAR = 1.0 / 12.0
#: the bound's kind set beside the estimators: blur, scatter and background unknown per frame
BOUND_KIND = "noisy_marginal"
#: the parameters whose r the acceptance compares with the paper's
GOAL_PARAMETERS = ("cs", "s", "n")


@dataclass(frozen=True)
class Bound:
    """Bounds per parameter (box widths) and the box (lo, hi) in CGS."""

    parameters: tuple[str, ...]
    box: dict[str, tuple[float, float]]
    crb: np.ndarray
    van_trees: np.ndarray
    fisher: np.ndarray | None
    where: str
    crb_points: np.ndarray | None = None  # (points, parameters): the CRB at each point

    def r_ceiling(self) -> np.ndarray | None:
        """sqrt(1 − [(F + I/v)⁻¹]_kk / v): the r the information allows (linear-Gaussian)."""
        if self.fisher is None:
            return None
        return gaussian_r_ceiling(self.fisher, PRIOR_VAR)


def gaussian_r_ceiling(fisher: np.ndarray, prior_var: float) -> np.ndarray:
    """Correlation of the posterior mean with the truth in a linear-Gaussian model with
    Fisher information `fisher` and an isotropic Gaussian prior of variance `prior_var`."""
    f = np.asarray(fisher, np.float64)
    post = np.linalg.inv(f + np.eye(len(f)) / prior_var)
    return np.sqrt(np.clip(1.0 - np.diag(post) / prior_var, 0.0, 1.0))


def read_bound(path: Path, kind: str = BOUND_KIND) -> Bound:
    """The bound file's bounds of `kind` (`estimator_bound.py` output): the CRB at the box
    centre (the first point) with its range over all points, and the van Trees bound and the
    Fisher information of E_prior F, averaged over the points."""
    data = json.loads(Path(path).read_text())
    entry = data["mean"][kind]
    per_point = data.get("per_point") or []
    n_points = len(data["points"])
    lhs = f" + {n_points - 1} Latin-hypercube points" if n_points > 1 else ""
    where = (f"{kind.replace('_', ' ')} radiographs at high + low, grid {data['grid'][0]} × "
             f"{data['grid'][1]}, step {data['step']:g} box widths; CRB at the box centre "
             f"(range over the centre{lhs}); van Trees and \"r allowed\" from E_prior F, the "
             f"mean Fisher information over those {n_points} points")
    fisher = np.asarray(entry["fisher"]) if "fisher" in entry else None
    points = np.asarray([p[kind]["crb"] for p in per_point]) if per_point else None
    crb = points[0] if points is not None else np.asarray(entry["crb"])
    return Bound(tuple(data["parameters"]), {k: tuple(v) for k, v in data["box"].items()},
                 crb, np.asarray(entry["van_trees"]), fisher, where, points)


def default_box(names: list[str]) -> dict[str, tuple[float, float]]:
    """The paper's parameter box (hydro's), when no bound file gives it."""
    from hydro.scenes import flyer_plate

    box = flyer_plate.parameter_box()
    return {k: tuple(box[k]) for k in names}


def rows(metrics: dict[str, Any], names: list[str], box: dict[str, tuple[float, float]],
         bound: Bound | None, paper_r: list[float], paper_mape: list[float]
         ) -> list[dict[str, Any]]:
    """One row per parameter: every number of the table, unformatted."""
    levels = np.asarray(metrics["levels"])
    i50, i90 = (int(np.argmin(np.abs(levels - v))) for v in (0.5, 0.9))
    ceiling = bound.r_ceiling() if bound is not None else None
    out = []
    for d, name in enumerate(names):
        width = box[name][1] - box[name][0]
        sd = metrics["posterior_sd_mean"][name] / width if "posterior_sd_mean" in metrics \
            else float("nan")
        k = bound.parameters.index(name) if bound is not None else None
        crb = float(bound.crb[k]) if bound is not None else float("nan")
        spread = (bound.crb_points[:, k].min(), bound.crb_points[:, k].max()) \
            if bound is not None and bound.crb_points is not None else None
        vt = float(bound.van_trees[k]) if bound is not None else float("nan")
        cov50, cov90 = metrics["coverage"][name][i50], metrics["coverage"][name][i90]
        out.append({
            "parameter": name, "r": metrics["pearson_r"][name], "paper_r": paper_r[d],
            "mape": metrics["mape_percent"][name], "paper_mape": paper_mape[d],
            "coverage_50": cov50, "coverage_90": cov90,
            "in_band_50": metrics["band_lower"][i50] <= cov50 <= metrics["band_upper"][i50],
            "in_band_90": metrics["band_lower"][i90] <= cov90 <= metrics["band_upper"][i90],
            "sd_box": sd, "crb": crb, "crb_points": spread,
            "sd_over_crb": sd / crb if crb > 0 else float("nan"),
            "van_trees": vt,
            "r_ceiling": float(ceiling[k]) if ceiling is not None else float("nan"),
        })
    return out


def _num(value: float, fmt: str) -> str:
    return "—" if value is None or not np.isfinite(value) else format(value, fmt)


def markdown(table: list[dict[str, Any]], labels: dict[str, str]) -> list[str]:
    """The per-parameter table as Markdown lines."""
    lines = ["| parameter | r (paper) | MAPE % (paper) | coverage 0.5 | coverage 0.9 | "
             "mean sd (box widths) | CRB (centre) | CRB at the points | sd / CRB | van Trees | "
             "r allowed |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in table:
        mark50 = "" if row["in_band_50"] else "*"
        mark90 = "" if row["in_band_90"] else "*"
        pts = row.get("crb_points")
        spread = f"{pts[0]:.3g}–{pts[1]:.3g}" if pts is not None else "—"
        lines.append(
            f"| {labels.get(row['parameter'], row['parameter'])} | {row['r']:.3f} "
            f"({row['paper_r']:.3f}) | {row['mape']:.3g} ({row['paper_mape']:.3g}) | "
            f"{row['coverage_50']:.3f}{mark50} | {row['coverage_90']:.3f}{mark90} | "
            f"{_num(row['sd_box'], '.3f')} | {_num(row['crb'], '.3g')} | {spread} | "
            f"{_num(row['sd_over_crb'], '.3g')} | {_num(row['van_trees'], '.3f')} | "
            f"{_num(row['r_ceiling'], '.3f')} |")
    return lines


def verdict(table: list[dict[str, Any]]) -> dict[str, Any]:
    """Whether r beats the paper's for cs, s and n with coverage inside the band."""
    goal = [row for row in table if row["parameter"] in GOAL_PARAMETERS]
    beats = {row["parameter"]: bool(row["r"] > row["paper_r"]) for row in goal}
    band = all(row["in_band_50"] and row["in_band_90"] for row in table)
    reachable = {row["parameter"]: (None if not np.isfinite(row["r_ceiling"])
                                    else bool(row["r_ceiling"] > row["paper_r"])) for row in goal}
    return {"beats_paper": beats, "coverage_in_band": band, "bound_allows": reachable,
            "met": all(beats.values()) and band}


def figure(tables: dict[str, list[dict[str, Any]]], labels: dict[str, str], path: Path) -> Path:
    """r per parameter (paper's R2P-VAE on noisy radiographs as black bars) and mean posterior
    sd in box widths with the CRB, van Trees bound and prior sd, one marker per estimator."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [row["parameter"] for row in next(iter(tables.values()))]
    x = np.arange(len(names))
    fig, (ax_r, ax_sd) = plt.subplots(2, 1, figsize=(11.5, 7), sharex=True)
    first = next(iter(tables.values()))
    ax_r.bar(x, [row["paper_r"] for row in first], width=0.8, color="0.85", label="paper R2P-VAE")
    ax_r.plot(x, [row["r_ceiling"] for row in first], "k_", ms=22, mew=2,
              label="r allowed (Fisher, Gaussian approx.)")
    ax_sd.plot(x, [row["crb"] for row in first], "k_", ms=22, mew=2, label="CRB (centre)")
    ax_sd.plot(x, [row["van_trees"] for row in first], "kx", ms=8, label="van Trees")
    ax_sd.axhline(np.sqrt(PRIOR_VAR), color="0.5", ls=":", label="prior sd")
    offsets = np.linspace(-0.3, 0.3, len(tables))
    for off, (name, table) in zip(offsets, tables.items(), strict=True):
        ax_r.plot(x + off, [row["r"] for row in table], "o", ms=5, label=name)
        ax_sd.plot(x + off, [row["sd_box"] for row in table], "o", ms=5, label=name)
    ax_r.set_ylabel("Pearson r")
    ax_r.set_ylim(-0.1, 1.05)
    ax_sd.set_yscale("log")
    ax_sd.set_ylabel("mean posterior sd (box widths)")
    ax_sd.set_xticks(x, [labels.get(n, n) for n in names])
    for ax in (ax_r, ax_sd):
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
