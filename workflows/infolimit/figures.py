"""Figures of the information limit: sensitivity maps, step convergence, the speed sweep."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from r2pvae.parameters import PARAMETER_LABELS

from .sensitivities import PARAMETERS


def sensitivity_maps(panels: Sequence[tuple[str, np.ndarray, tuple[float, float, float, float]]],
                     path: Path, units: Sequence[str]) -> Path:
    """A grid of maps: one row per panel (title, (9, rows, cols) array, extent (x0, x1, z0, z1)
    in cm), one column per parameter; each row on its own symmetric colour scale (`units`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_rows = len(panels)
    fig, axes = plt.subplots(n_rows, len(PARAMETERS), figsize=(1.25 * len(PARAMETERS) + 1.2,
                                                                 3.1 * n_rows), squeeze=False)
    for row, ((title, maps, extent), unit) in enumerate(zip(panels, units, strict=True)):
        vmax = float(np.nanmax(np.abs(maps))) or 1.0
        for k, name in enumerate(PARAMETERS):
            ax = axes[row, k]
            image = ax.imshow(maps[k], origin="lower", cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                              extent=extent, aspect="auto", interpolation="nearest")
            ax.set_xticks([])
            if k:
                ax.set_yticks([])
            else:
                ax.set_ylabel(f"{title}\nz (cm)", fontsize=8)
            if row == 0:
                ax.set_title(PARAMETER_LABELS[name], fontsize=10)
        fig.colorbar(image, ax=list(axes[row]), fraction=0.02, pad=0.01).set_label(unit,
                                                                                   fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def convergence(steps: Sequence[float], curves: Mapping[str, np.ndarray], path: Path) -> Path:
    """Relative change of each parameter's derivative between successive steps (log-log).

    `curves[title]` (len(steps) − 1, 9); plotted against the smaller step of each pair."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(curves), figsize=(4.2 * len(curves), 3.6), squeeze=False,
                             sharey=True)
    x = np.asarray(steps[1:], np.float64)
    for ax, (title, change) in zip(axes[0], curves.items(), strict=True):
        for k, name in enumerate(PARAMETERS):
            ax.loglog(x, change[:, k], "o-", label=PARAMETER_LABELS[name])
        ax.set_xlabel("smaller step h (box widths)")
        ax.set_title(title, fontsize=9)
        ax.invert_xaxis()
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].set_ylabel("‖D(h) − D(10 h)‖ / ‖D(10 h)‖")
    axes[0, -1].legend(fontsize=7, ncol=2)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def sweep(speeds: Sequence[float], matrix: np.ndarray, path: Path, title: str,
          mark: tuple[int, int] | None = None) -> Path:
    """Heat map of a design score over speed pairs (lower triangle and diagonal: single speeds);
    `mark` (row, column) outlines one pair (the paper's)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 4.4))
    image = ax.imshow(matrix, origin="lower", cmap="viridis")
    labels = [f"{v / 1e5:g}" for v in speeds]
    ax.set_xticks(range(len(speeds)), labels)
    ax.set_yticks(range(len(speeds)), labels)
    ax.set_xlabel("speed (km/s)")
    ax.set_ylabel("speed (km/s)")
    for i in range(len(speeds)):
        for j in range(len(speeds)):
            if np.isfinite(matrix[i, j]):
                ax.text(j, i, f"{matrix[i, j]:.1f}", ha="center", va="center", fontsize=7,
                        color="w")
    if mark is not None:
        i, j = mark
        ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, ec="r", lw=2))
    fig.colorbar(image, ax=ax).set_label(title)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path
