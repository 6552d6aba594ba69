"""The radiograph figure says what it plots, and stored areal density is never negative.

Before: the noisy panel was labelled "(I0)" while it spans about 1.4–2.3 (the background term
is added); the mirrored density panel's radial axis was labelled x; a dense thin ring (the
steel case wall) gave areal densities of −4.7e-6 g/cm² in the columns beyond it.
"""

from __future__ import annotations

import matplotlib
import numpy as np
import xarray as xr

from radiography import plot_radiograph, radiograph

matplotlib.use("Agg")


def _ring_dataset(nr: int = 64) -> xr.Dataset:
    """Steel at 10.8 g/cm³ in one thin ring, r in [1.5, 1.525] cm, nothing else."""
    r = (np.arange(nr) + 0.5) * 1.6 / nr
    rho = np.zeros((1, 1, 2, nr))
    rho[..., (r > 1.5) & (r < 1.525)] = 10.8
    return xr.Dataset({"partial_density": (("time", "material", "z", "r"), rho)},
                      coords={"time": [0.0], "material": ["steel"], "z": [0.5, 1.5], "r": r})


def test_areal_density_is_never_negative_beyond_a_dense_ring():
    ds = _ring_dataset()
    out = radiograph(ds, noise="none")
    areal = out["areal_density"].values
    assert areal.min() >= 0.0
    outside = np.abs(out["x"].values) > 1.525
    assert np.all(areal[..., outside] < 1e-12)
    assert out["clean"].values.max() <= 1.0


def _panel(fig, title_start: str):
    return next(ax for ax in fig.axes if ax.get_title().startswith(title_start))


def test_the_noisy_panel_says_the_background_is_in_it(flyer_ds):
    out = radiograph(flyer_ds, noise="in_population", seed=0)
    fig = plot_radiograph(out, flyer_ds)
    noisy = _panel(fig, "noisy")
    colourbars = [ax.get_ylabel() for ax in fig.axes if "background" in ax.get_ylabel()]
    assert colourbars, [ax.get_ylabel() for ax in fig.axes]
    assert "background" in noisy.get_title()
    assert "background" in out["noisy"].attrs["long_name"]
    assert "transmission radiograph T" not in out["noisy"].attrs["long_name"]
    matplotlib.pyplot.close(fig)


def test_the_density_panel_is_labelled_r_and_the_radiographs_x(flyer_ds):
    fig = plot_radiograph(radiograph(flyer_ds, noise="none"), flyer_ds)
    assert _panel(fig, "density").get_xlabel().startswith("r (cm)")
    assert "x (cm)" in _panel(fig, "clean").get_xlabel()
    matplotlib.pyplot.close(fig)
