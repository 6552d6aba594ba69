"""Figures: parity plots with r, calibration (coverage) plot, posterior histograms."""

from __future__ import annotations

import os
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from r2pvae.metrics import DEFAULT_LEVELS, binomial_band, coverage, pearson_r
from r2pvae.parameters import PARAMETER_LABELS


def _grid(n: int, size: float = 2.6):
    cols = min(n, 3) if n <= 9 else 4
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(size * cols, size * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    return fig, axes.ravel()


def _label(name: str) -> str:
    return PARAMETER_LABELS.get(name, name)


def parity_plot(pred: np.ndarray, true: np.ndarray, names: Sequence[str],
                path: str | os.PathLike) -> None:
    """Point estimate vs truth per parameter, identity line, Pearson r in each panel."""
    r = pearson_r(pred, true)
    fig, axes = _grid(len(names))
    for d, (ax, name) in enumerate(zip(axes, names, strict=False)):
        ax.scatter(true[:, d], pred[:, d], s=4, alpha=0.6)
        lims = [min(true[:, d].min(), pred[:, d].min()), max(true[:, d].max(), pred[:, d].max())]
        ax.plot(lims, lims, "k--", lw=0.8)
        ax.set_title(f"{_label(name)}   r = {r[d]:.3f}", fontsize=9)
        ax.set_xlabel("true", fontsize=8)
        ax.set_ylabel("estimate", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def calibration_plot(samples: np.ndarray, true: np.ndarray, names: Sequence[str],
                     path: str | os.PathLike, levels: Sequence[float] = DEFAULT_LEVELS) -> None:
    """Empirical vs nominal central-interval coverage per parameter and overall, with the
    95% binomial band of a calibrated posterior on this many cases."""
    per, overall = coverage(samples, true, levels)
    lo, hi = binomial_band(true.shape[0], levels)
    fig, axes = _grid(len(names) + 1)
    lev = np.asarray(levels)
    for d, ax in enumerate(axes[:len(names) + 1]):
        y = per[:, d] if d < len(names) else overall
        ax.fill_between(lev, lo, hi, color="0.85", label="95% band")
        ax.plot([0, 1], [0, 1], "k--", lw=0.8)
        ax.plot(lev, y, "o-", ms=3, color="C2" if d == len(names) else "C0")
        ax.set_title(_label(names[d]) if d < len(names) else "overall", fontsize=9)
        ax.set_xlabel("nominal", fontsize=8)
        ax.set_ylabel("coverage", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def posterior_histograms(samples: np.ndarray, true: np.ndarray | None, names: Sequence[str],
                         path: str | os.PathLike, bins: int = 50) -> None:
    """Histogram of (S, D) posterior samples per parameter, true value as a vertical line."""
    fig, axes = _grid(len(names))
    for d, (ax, name) in enumerate(zip(axes, names, strict=False)):
        ax.hist(samples[:, d], bins=bins, density=True, color="C0", alpha=0.8)
        if true is not None:
            ax.axvline(true[d], color="C3", lw=1.5)
        ax.set_title(_label(name), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def rank_histograms(ranks: np.ndarray, n_samples: int, names: Sequence[str],
                    path: str | os.PathLike, bins: int = 10) -> None:
    """SBC rank histograms per parameter with the 95% band of uniform ranks (binomial)."""
    lo, hi = binomial_band(ranks.shape[0], [1.0 / bins])
    fig, axes = _grid(len(names))
    edges = np.linspace(0, n_samples + 1, bins + 1)
    for d, (ax, name) in enumerate(zip(axes, names, strict=False)):
        ax.axhspan(lo[0] * ranks.shape[0], hi[0] * ranks.shape[0], color="0.85")
        ax.hist(ranks[:, d], bins=edges, color="C0", alpha=0.85)
        ax.set_title(_label(name), fontsize=9)
        ax.set_xlabel("rank of truth", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
