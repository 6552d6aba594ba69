"""Density snapshots of a run: one panel per output time, mirrored about the axis."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure


def colour_limit(values: np.ndarray, step: float = 0.5) -> float:
    """The smallest multiple of `step` at or above the largest finite value (at least `step`).

    So the colour scale never saturates: shocked steel reaches 10.8 g/cm³, above its 7.8.
    """
    top = float(np.nanmax(values)) if np.size(values) else 0.0
    return max(step, math.ceil(top / step) * step)


def density_snapshots(ds: xr.Dataset, title: str, field: str = "density") -> Figure:
    """Panels of `ds[field]` (time, z, r) at each output time on one colour scale from 0 to
    `colour_limit` of the whole series; the horizontal axis is r mirrored about the axis."""
    import matplotlib.pyplot as plt

    n = ds.sizes["time"]
    fig, axes = plt.subplots(1, n, figsize=(1.6 * n + 1, 6.5), sharey=True, squeeze=False)
    r, z = ds["r"].values, ds["z"].values
    values = ds[field].transpose("time", "z", "r").values
    vmax = colour_limit(values)
    for i, ax in enumerate(axes[0]):
        image = ax.pcolormesh(np.concatenate([-r[::-1], r]), z,
                              np.concatenate([values[i][:, ::-1], values[i]], axis=1),
                              vmin=0.0, vmax=vmax, cmap="viridis", shading="nearest")
        ax.set_title(f"{ds['time'].values[i] * 1e6:.0f} µs")
        ax.set_aspect("equal")
        ax.set_xlabel("r (cm)")
    axes[0][0].set_ylabel("z (cm)")
    fig.colorbar(image, ax=axes[0], label=f"{field} (g/cm³)", shrink=0.8)
    fig.suptitle(f"{title}\n{field}, r mirrored about the axis")
    return fig
