"""Density, clean and noisy radiograph side by side, with line-outs along z at a chosen x."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _mirrored_density(density: xr.Dataset, t: int, material: str | None) -> xr.DataArray:
    """Density (z, x) over the detector's full width: ρ(|x|) at the radius-cell centres."""
    if material is None:
        if "density" in density:
            field = density["density"]
        else:
            field = density["partial_density"].sum("material")
    else:
        field = density["partial_density"].sel(material=material)
    field = field.isel(time=t) if "time" in field.dims else field
    r = field["r"].values
    values = field.transpose("z", "r").values
    return xr.DataArray(
        np.concatenate([values[:, ::-1], values], axis=1),
        dims=("z", "x"),
        coords={"z": field["z"].values, "x": np.concatenate([-r[::-1], r])},
    )


def plot_radiograph(
    radiograph: xr.Dataset,
    density: xr.Dataset | None = None,
    *,
    time: int = -1,
    x: float = 0.0,
    material: str | None = None,
) -> Figure:
    """A matplotlib Figure: images of the density (mirrored about the axis), the clean and the
    noisy radiograph side by side, and under each its line-out along z at the column nearest
    `x` (cm).

    radiograph: `radiograph` output; density: the hydro dataset it was made from (optional);
    time: frame index; material: show this partial density instead of the total (g/cm³).
    """
    import matplotlib.pyplot as plt

    frame = radiograph.isel(time=time)
    col = int(np.argmin(np.abs(frame["x"].values - x)))
    x_col = float(frame["x"].values[col])
    panels = [
        ("clean", "C I0 T (units of I0)", frame["clean"]),
        ("noisy", "blurred C I0 T + scatter + background\n+ noise (units of I0)", frame["noisy"]),
    ]
    if density is not None:
        name = "density" if material is None else f"{material} density"
        panels.insert(0, ("density", f"{name} (g/cm³)", _mirrored_density(density, time, material)))
    titles = {"density": "density (mirrored about the axis)", "clean": "clean: C I0 T",
              "noisy": "noisy (background and blur included)"}
    xlabels = {"density": "r (cm), mirrored at the axis"}
    fig, axes = plt.subplots(
        2,
        len(panels),
        figsize=(3.6 * len(panels), 8.0),
        height_ratios=(3, 1),
        layout="constrained",
        squeeze=False,
    )
    for (gid, label, field), top, bottom in zip(panels, axes[0], axes[1], strict=True):
        xs, zs = field["x"].values, field["z"].values
        im = top.imshow(
            field.transpose("z", "x").values,
            origin="lower",
            aspect="auto",
            extent=(xs[0], xs[-1], zs[0], zs[-1]),
            cmap="viridis",
        )
        top.axvline(x_col, color="w", lw=0.8, ls="--")
        top.set(title=titles[gid], xlabel=xlabels.get(gid, "detector x (cm)"), ylabel="z (cm)")
        fig.colorbar(im, ax=top, shrink=0.8, label=label)
        line = field.sel(x=x_col, method="nearest")
        bottom.plot(zs, line.values, lw=1.0, color="k", gid=gid)
        where = "r" if gid == "density" else "x"
        bottom.set(
            xlabel="z (cm)", ylabel=label.split("\n")[0] if gid != "noisy" else "units of I0",
            title=f"line-out at {where} = {float(line['x']):.3f} cm",
        )
    return fig
