"""`radiograph`: output schema, mass per unit length, Beer–Lambert, scale factors, bad input."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from radiography import RadiographyInputError, grid, radiograph


def test_output_schema_and_detector_columns(flyer_ds) -> None:
    out = radiograph(flyer_ds, noise="fixed", seed=0)
    nr = flyer_ds.sizes["r"]
    assert out["areal_density"].dims == ("time", "material", "z", "x")
    assert out["clean"].dims == out["noisy"].dims == ("time", "z", "x")
    assert out.sizes["x"] == 2 * nr
    dx = 1.6 / nr
    np.testing.assert_allclose(out["x"].values, -1.6 + dx * (np.arange(2 * nr) + 0.5), atol=1e-14)
    assert list(out["material"].values) == ["steel", "aluminum"]
    np.testing.assert_array_equal(out["time"], flyer_ds["time"])
    assert out["scatter_kappa"].dims == ("time",)


@pytest.mark.parametrize("pixel_average", [True, False])
def test_projection_is_mirror_symmetric(flyer_ds, pixel_average: bool) -> None:
    rho_a = radiograph(flyer_ds, {"pixel_average": pixel_average}, noise="none")["areal_density"]
    np.testing.assert_allclose(rho_a.values, rho_a.values[..., ::-1], rtol=1e-13, atol=1e-13)


def test_areal_density_integrates_to_mass_per_length(flyer_ds) -> None:
    out = radiograph(flyer_ds, noise="none")
    re = grid.radial_edges(flyer_ds["r"].values)
    line_mass = np.pi * flyer_ds["partial_density"].values @ (re[1:] ** 2 - re[:-1] ** 2)  # g/cm
    dx = np.diff(grid.detector_edges(re))
    np.testing.assert_allclose(out["areal_density"].values @ dx, line_mass, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize(
    ("spectrum", "xi"), [("20MeV", (0.0322, 0.0217)), ("4MeV", (0.0331, 0.0311))]
)
def test_clean_is_beer_lambert_with_nist_coefficients(flyer_ds, spectrum, xi) -> None:
    cfg = {"spectrum": spectrum, "source_intensity": 3.0, "gain": 0.5}
    out = radiograph(flyer_ds, cfg, noise="none")
    np.testing.assert_array_equal(out["mass_attenuation"].values, xi)
    rho_a = out["areal_density"].values
    want = 1.5 * np.exp(-(xi[0] * rho_a[:, 0] + xi[1] * rho_a[:, 1]))
    np.testing.assert_allclose(out["clean"].values, want, rtol=1e-12)


def test_gain_and_intensity_scale_the_noisy_radiograph(flyer_ds) -> None:
    base = radiograph(flyer_ds, noise="in_population", seed=4)
    scaled = radiograph(flyer_ds, {"source_intensity": 4.0, "gain": 0.5}, "in_population", 4)
    np.testing.assert_allclose(scaled["noisy"].values, 2.0 * base["noisy"].values, rtol=1e-12)


def test_single_frame_without_time_dimension(flyer_ds) -> None:
    out = radiograph(flyer_ds.isel(time=0), noise="fixed", seed=1)
    assert out.sizes["time"] == 1


def test_missing_partial_density(flyer_ds) -> None:
    with pytest.raises(RadiographyInputError, match="partial_density"):
        radiograph(flyer_ds.drop_vars("partial_density"))


def test_unknown_material_without_coefficient(flyer_ds) -> None:
    ds = flyer_ds.assign_coords(material=["steel", "copper"])
    with pytest.raises(RadiographyInputError, match="'copper'"):
        radiograph(ds, noise="none")
    out = radiograph(ds, {"mass_attenuation": {"copper": 0.034}}, noise="none")
    assert float(out["mass_attenuation"][1]) == 0.034


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"noise": "loud"}, "'loud'"),
        ({"config": {"spectrum": "6MeV"}}, "'6MeV'"),
        ({"config": {"gian": 1.0}}, "'gian'"),
        ({"config": {"disable": ["glare"]}}, "'glare'"),
        ({"config": {"ranges": {"scatter": {"kappa": [0.3, 0.1]}}}}, "scatter.kappa"),
        ({"config": {"ranges": {"scatter": {"kappa": -0.2}}}}, "scatter.kappa"),
        ({"config": {"ranges": {"scatter": {"width": 3.0}}}}, "'width'"),
        ({"config": {"gain": 0.0}}, "'gain'"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_bad_input_is_named(flyer_ds, kwargs, match) -> None:
    with pytest.raises(RadiographyInputError, match=match):
        radiograph(flyer_ds, **kwargs)


def test_wrong_dimensions(flyer_ds) -> None:
    ds = flyer_ds.rename_dims(r="radius")
    with pytest.raises(RadiographyInputError, match="dims"):
        radiograph(ds)


def test_config_range_override_is_used(flyer_ds) -> None:
    out = radiograph(flyer_ds, {"ranges": {"scatter": {"kappa": 0.25}}}, noise="in_population")
    np.testing.assert_array_equal(out["scatter_kappa"].values, [0.25, 0.25])


def test_does_not_import_hydro() -> None:
    code = (
        "import sys, radiography, radiography.cli, radiography.figures, radiography.measured;"
        "sys.exit('hydro' in sys.modules)"
    )
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0
