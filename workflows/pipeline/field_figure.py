"""One figure of (nz, nr) fields side by side: densities on the truth's scale, spreads on their
own, errors on one symmetric scale (the reconstruction and R2D-Net figures)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: panel kind → colour map
CMAPS = {"density": "viridis", "spread": "magma", "error": "RdBu_r"}


def field_figure(path: Path, panels: list[tuple[str, np.ndarray, str]], z: np.ndarray,
                 r: np.ndarray, title: str) -> None:
    """Write `panels` ((title, field g/cm³, kind in `CMAPS`), the first a density) to `path`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    top = float(panels[0][1].max())
    errors = [np.abs(f).max() for _, f, kind in panels if kind == "error"]
    lim = float(max(errors)) if errors else None
    fig, axes = plt.subplots(1, len(panels), figsize=(2.5 * len(panels), 6), sharey=True)
    extent = (r[0], r[-1], z[0], z[-1])
    for ax, (name, field, kind) in zip(axes, panels, strict=True):
        scale = {"density": (0.0, top), "spread": (None, None), "error": (-lim, lim)
                 if lim else (None, None)}[kind]
        im = ax.imshow(field, origin="lower", extent=extent, aspect="auto", cmap=CMAPS[kind],
                       vmin=scale[0], vmax=scale[1])
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("r (cm)")
        fig.colorbar(im, ax=ax, shrink=0.7, label="g/cm³")
    axes[0].set_ylabel("z (cm)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
