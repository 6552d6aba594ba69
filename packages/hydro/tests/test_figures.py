"""The impedance-match and density-snapshot figures read right.

Before: the reflected steel Hugoniot stopped at 0.2–2 GPa instead of reaching P = 0 at u = v,
the match annotation ran over the curves and out of the frame, the legend said "aluminum"
where the text says "aluminium", the density colour scale saturated at 10 g/cm³ while shocked
steel reaches 10.8, and the mirrored radial axis was labelled x.
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest
import xarray as xr

from hydro import load_scene
from hydro.figures.impedance import impedance_figure, plot_impedance_match
from hydro.figures.snapshots import colour_limit, density_snapshots
from hydro.scenes import flyer_plate

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def figure():
    scene = load_scene("flyer_plate", {"grid.nr": 8})
    flyer, target = scene.materials["steel"], scene.materials["aluminum"]
    fig = impedance_figure(flyer, target, flyer_plate.velocities(), n=40)
    fig.canvas.draw()
    yield fig
    matplotlib.pyplot.close(fig)


def _line(ax, start: str):
    return next(line for line in ax.get_lines() if line.get_label().startswith(start))


def test_the_hugoniots_reach_their_ends(figure):
    for ax, speed in zip(figure.axes, flyer_plate.velocities().values(), strict=True):
        steel = _line(ax, "steel")
        assert steel.get_xdata()[-1] == pytest.approx(speed / 1e5)
        assert steel.get_ydata()[-1] == 0.0
        al = _line(ax, "aluminium Hugoniot")
        assert (al.get_xdata()[0], al.get_ydata()[0]) == (0.0, 0.0)


def test_no_text_covers_a_curve_or_leaves_the_frame(figure):
    renderer = figure.canvas.get_renderer()
    frame = figure.bbox
    for ax in figure.axes:
        assert not ax.texts and ax.get_legend() is None  # nothing written inside the panels
    boxes = [t.get_window_extent(renderer) for t in figure.findobj(matplotlib.text.Text)
             if t.get_visible() and t.get_text()]
    for box in boxes:
        assert (frame.x0 - 1 <= box.x0 and box.x1 <= frame.x1 + 1 and frame.y0 - 1 <= box.y0
                and box.y1 <= frame.y1 + 1), box
    legend = figure.legends[0].get_window_extent(renderer)
    assert not any(legend.overlaps(ax.bbox) for ax in figure.axes)


def test_the_legend_spells_aluminium_as_the_text_does(figure):
    labels = [t.get_text() for t in figure.legends[0].get_texts()]
    assert any("aluminium" in label for label in labels), labels
    assert not any("aluminum" in label for label in labels), labels


def test_the_png_is_written(tmp_path):
    scene = load_scene("flyer_plate", {"grid.nr": 8})
    path = plot_impedance_match(scene.materials["steel"], scene.materials["aluminum"],
                                {"high": 5e5}, tmp_path / "f.png", n=20)
    assert path.stat().st_size > 0 and [p.name for p in tmp_path.iterdir()] == ["f.png"]


def test_the_density_colour_scale_holds_the_largest_density():
    r, z = np.array([0.25, 0.75]), np.array([0.5, 1.5, 2.5])
    rho = np.full((2, 3, 2), 2.7)
    rho[1, 2, 0] = 10.8
    ds = xr.Dataset({"density": (("time", "z", "r"), rho)},
                    coords={"time": [0.0, 1e-6], "z": z, "r": r})
    fig = density_snapshots(ds, "test")
    mesh = fig.axes[0].collections[0]
    assert mesh.norm.vmax >= 10.8 and mesh.norm.vmax == colour_limit(rho) == 11.0
    assert fig.axes[0].get_xlabel().startswith("r (cm)")
    matplotlib.pyplot.close(fig)
