"""`radiograph`: hydro density time series in, areal density and radiographs out."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from radiography import abel, attenuation, grid
from radiography import noise as corruption
from radiography.config import RadiographConfig, resolve_ranges
from radiography.errors import RadiographyInputError
from radiography.presets import COMPONENTS, PARAMS

SCHEMA_DIMS = ("time", "material", "z", "r")


def _as_config(config: RadiographConfig | Mapping[str, Any] | None) -> RadiographConfig:
    if config is None:
        return RadiographConfig()
    if isinstance(config, RadiographConfig):
        return config
    if isinstance(config, Mapping):
        return RadiographConfig.from_mapping(config)
    raise RadiographyInputError(
        f"config must be a RadiographConfig, a mapping or None, got {type(config).__name__}"
    )


def _check_seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise RadiographyInputError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def _partial_density(ds: xr.Dataset) -> xr.DataArray:
    """`partial_density` as (time, material, z, r), a time axis of length 1 added if absent."""
    if "partial_density" not in ds:
        raise RadiographyInputError(
            "input dataset has no variable 'partial_density' (time, material, z, r) in g/cm³; "
            f"variables present: {sorted(map(str, ds.data_vars))}"
        )
    rho = ds["partial_density"]
    if "time" not in rho.dims:
        rho = rho.expand_dims(time=[0.0])
    if set(rho.dims) != set(SCHEMA_DIMS):
        raise RadiographyInputError(
            f"'partial_density' must have dims {SCHEMA_DIMS}, got {rho.dims}"
        )
    for name in ("r", "z", "material"):
        if name not in rho.coords:
            raise RadiographyInputError(f"'partial_density' lacks coordinate {name!r}")
    rho = rho.transpose(*SCHEMA_DIMS)
    if not np.all(np.isfinite(rho.values)):
        raise RadiographyInputError("'partial_density' holds non-finite values")
    return rho


def _parameter_variables(drawn_frames: list[corruption.Drawn]) -> dict:
    """One (time,) variable per component parameter; NaN where the component is off."""
    out = {}
    for component in COMPONENTS:
        for param, spec in PARAMS[component].items():
            values = [d.get(component, {}).get(param, np.nan) for d in drawn_frames]
            out[f"{component}_{param}"] = (
                ("time",),
                np.asarray(values, np.float64),
                {"units": spec.units, "long_name": spec.long_name, "component": component},
            )
    return out


def radiograph(
    ds: xr.Dataset,
    config: RadiographConfig | Mapping[str, Any] | None = None,
    noise: str = "in_population",
    seed: int = 0,
) -> xr.Dataset:
    """Synthetic radiographs of every time frame of a hydro output dataset.

    ds: hydro output (DESIGN "Output dataset"): `partial_density` (time, material, z, r) g/cm³
        with coords r, z (cell centres, cm, ascending; r from the axis) and `material` names.
    config: a `RadiographConfig`, a mapping of its fields, or None for the defaults.
    noise: preset name: "none", "fixed", "in_population" or "ood" (`radiography.PRESETS`).
    seed: non-negative integer; each component and frame draws from its own stream of it.

    Returns a Dataset with `areal_density` (time, material, z, x) g/cm², `clean` and `noisy`
    (time, z, x) in units of I0, `mass_attenuation` (material) cm²/g, and every noise parameter
    as a (time,) variable `<component>_<parameter>` (NaN when the component is off).
    Detector columns x (cm) span [−R, R], 2·nr of them, column 0 at −R.
    """
    cfg = _as_config(config)
    seed = _check_seed(seed)
    ranges = resolve_ranges(noise, cfg)
    rho = _partial_density(ds)
    materials = [str(m) for m in rho["material"].values]
    xi = attenuation.coefficients(materials, cfg.spectrum, cfg.mass_attenuation)

    r_edges = grid.radial_edges(rho["r"].values)
    x_edges = grid.detector_edges(r_edges)
    x = grid.centres(x_edges)
    if cfg.pixel_average:
        matrix = abel.chord_matrix_pixel(r_edges, x_edges)
    else:
        matrix = abel.chord_matrix_point(r_edges, x)
    # Chord lengths are differences of square roots: entries that are 0 in exact arithmetic
    # come out as ±1e-8 cm, and dense outer cells then give areal densities of −1e-6 g/cm²
    # where no mass lies on the chord. Areal density is ≥ 0: clip that round-off.
    areal = np.maximum(abel.project(rho.values.astype(np.float64), matrix), 0.0)
    s = attenuation.transmission(areal, xi, material_axis=1)
    scale = cfg.gain * cfg.source_intensity

    noisy = np.empty_like(s)
    drawn_frames = []
    for frame in range(s.shape[0]):
        rngs = corruption.streams(seed, frame, list(ranges))
        drawn = corruption.draw(ranges, rngs)
        noisy[frame] = scale * corruption.corrupt(s[frame], drawn, rngs)
        drawn_frames.append(drawn)
    return _dataset(rho, x, areal, scale * s, noisy, xi, drawn_frames, cfg, noise, seed, ds.attrs)


def _dataset(rho, x, areal, clean, noisy, xi, drawn_frames, cfg, preset, seed, source_attrs):
    from radiography import __version__

    coords = {
        "time": rho["time"],
        "material": rho["material"],
        "z": rho["z"],
        "x": xr.DataArray(
            x, dims=("x",), attrs={"units": "cm", "long_name": "detector column centre"}
        ),
    }
    image_attrs = {"units": "I0"}
    data_vars = {
        "areal_density": (
            ("time", "material", "z", "x"),
            areal,
            {"units": "g/cm^2", "long_name": "areal density per material (forward Abel, round-off "
                                 "below 0 clipped)"},
        ),
        "clean": (
            ("time", "z", "x"),
            clean,
            {**image_attrs, "long_name": "direct radiograph d = C I0 exp(-sum xi rho_A)"},
        ),
        "noisy": (
            ("time", "z", "x"),
            noisy,
            {**image_attrs, "long_name": "noisy radiograph: blurred C I0 T + scatter + "
                                         "background + gamma and photon noise"},
        ),
        "mass_attenuation": (
            ("material",),
            xi,
            {"units": "cm^2/g", "long_name": "mass attenuation coefficient xi"},
        ),
    }
    data_vars.update(_parameter_variables(drawn_frames))
    out = xr.Dataset(data_vars, coords=coords)
    enabled = [c for c in COMPONENTS if c in (drawn_frames[0] if drawn_frames else {})]
    out.attrs = {
        "title": "synthetic radiographs (radiography package)",
        "radiography_version": __version__,
        "noise_preset": preset,
        "noise_components": ",".join(enabled),
        "seed": seed,
        "spectrum": cfg.spectrum,
        "source_intensity": cfg.source_intensity,
        "gain": cfg.gain,
        "pixel_average": int(cfg.pixel_average),
        "config_json": json.dumps(_config_record(cfg)),
    }
    for key, value in source_attrs.items():
        if isinstance(value, str | int | float) and not isinstance(value, bool):
            out.attrs[f"source_{key}"] = value
    return out


def _config_record(cfg: RadiographConfig) -> dict[str, Any]:
    return {
        "spectrum": cfg.spectrum,
        "mass_attenuation": dict(cfg.mass_attenuation),
        "source_intensity": cfg.source_intensity,
        "gain": cfg.gain,
        "pixel_average": cfg.pixel_average,
        "disable": list(cfg.disable),
        "ranges": {
            c: {p: [float(v) for v in np.atleast_1d(value)] for p, value in ps.items()}
            for c, ps in cfg.ranges.items()
        },
    }
