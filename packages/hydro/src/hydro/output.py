"""The run's output dataset in the DESIGN schema ("Output dataset"), and its netCDF writer.

dims (time, material, z, r); coords r, z (cell centres, cm), time (s), material (names in the
scene's order). Always `density` and `partial_density`; the optional fields the scene asks for;
the conservation history per output time; attributes describing the run; the gauges' time
histories `gauge_<name>_<field>` over their own dim `gauge_time` when the scene declares gauges.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hydro.scene import Scene

if TYPE_CHECKING:  # xarray is imported when a dataset is built: `import hydro` stays light
    import xarray as xr

SCHEMA_VERSION = "1.0"

_FIELD_META = {
    "density": ("g/cm^3", "total density"),
    "partial_density": ("g/cm^3", "volume fraction times material density"),
    "volume_fraction": ("1", "material volume fraction"),
    "pressure": ("dyne/cm^2", "pressure"),
    "velocity_r": ("cm/s", "radial velocity (cell mean of the node velocities)"),
    "velocity_z": ("cm/s", "axial velocity (cell mean of the node velocities)"),
    "distension": ("1", "distension alpha of porous material (NaN where absent)"),
    "temperature": ("eV", "temperature"),
}
_HISTORY_META = {
    "total_mass": ("g", "mass in the grid"),
    "momentum_r": ("g cm/s", "r momentum in the grid"),
    "momentum_z": ("g cm/s", "z momentum in the grid"),
    "internal_energy": ("erg", "internal energy in the grid"),
    "kinetic_energy": ("erg", "kinetic energy in the grid"),
    "total_energy": ("erg", "internal plus kinetic energy in the grid"),
    "boundary_mass_in": ("g", "mass advected in through the boundaries since t = 0"),
    "boundary_internal_energy_in": (
        "erg", "internal energy advected in through the boundaries since t = 0"),
    "boundary_kinetic_energy_in": (
        "erg", "kinetic energy advected in through the boundaries since t = 0"),
    "boundary_work_in": ("erg", "work of the boundary pressure on the grid since t = 0"),
    "boundary_momentum_r_in": (
        "g cm/s", "r momentum advected in plus boundary pressure impulse since t = 0"),
    "boundary_momentum_z_in": (
        "g cm/s", "z momentum advected in plus boundary pressure impulse since t = 0"),
}


@dataclass(frozen=True)
class Snapshot:
    """Interior fields of a run at one output time: bulk fields (nz, nr), per-material
    `volume_fraction` and `partial_density` (n_materials, nz, nr) in the scene's order."""

    time: float
    density: np.ndarray
    pressure: np.ndarray
    velocity_r: np.ndarray
    velocity_z: np.ndarray
    temperature: np.ndarray
    volume_fraction: np.ndarray
    partial_density: np.ndarray
    history: dict[str, float]
    distension: np.ndarray | None = None  # (n_materials, nz, nr) α; NaN where absent


@dataclass(frozen=True)
class GaugeHistory:
    """The gauges of a run: sample times (s), and per output variable its values at those
    times with its attributes (`hydro.gauges.GaugeRecorder.history`)."""

    time: np.ndarray
    variables: Mapping[str, tuple[np.ndarray, dict[str, object]]]
    every: int


def _distension(snapshots: Sequence[Snapshot], fraction: np.ndarray) -> np.ndarray:
    """α per material (1 for a material without porosity), NaN where the material is absent."""
    alpha = np.stack([s.distension if s.distension is not None else np.ones_like(s.volume_fraction)
                      for s in snapshots])
    return np.where(fraction > 0.0, alpha, np.nan)


def build_dataset(scene: Scene, snapshots: Sequence[Snapshot], attrs: dict[str, object],
                  gauges: GaugeHistory | None = None) -> xr.Dataset:
    """The output dataset of a run from its snapshots (DESIGN "Output dataset") and, if the
    scene has gauges, their histories on the `gauge_time` dim (docs/solver.md "Gauges")."""
    import xarray as xr

    g = scene.grid
    names = list(scene.material_names)
    rho = np.stack([s.density for s in snapshots])
    fraction = np.stack([s.volume_fraction for s in snapshots])
    data: dict[str, tuple] = {
        "density": (("time", "z", "r"), rho),
        "partial_density": (("time", "material", "z", "r"),
                            np.stack([s.partial_density for s in snapshots])),
    }
    optional = {
        "volume_fraction": (("time", "material", "z", "r"), fraction.copy()),
        "pressure": (("time", "z", "r"), np.stack([s.pressure for s in snapshots])),
        "velocity_r": (("time", "z", "r"), np.stack([s.velocity_r for s in snapshots])),
        "velocity_z": (("time", "z", "r"), np.stack([s.velocity_z for s in snapshots])),
        "distension": (("time", "material", "z", "r"), _distension(snapshots, fraction)),
        "temperature": (("time", "z", "r"), np.stack([s.temperature for s in snapshots])),
    }
    data.update({name: optional[name] for name in scene.output.fields})
    for name in _HISTORY_META:
        data[name] = (("time",), np.array([s.history[name] for s in snapshots]))
    ds = xr.Dataset(
        coords={  # inserted first, so the dataset's dims read (time, material, z, r)
            "time": ("time", np.array([s.time for s in snapshots])),
            "material": ("material", names),
            "z": ("z", g.z_centres),
            "r": ("r", g.r_centres),
        },
        attrs=attrs,
    )
    meta = {**_FIELD_META, **_HISTORY_META}
    variables = {}
    for name, (dims, values) in data.items():
        units_name = meta.get(name)
        attrs_of = {"units": units_name[0], "long_name": units_name[1]} if units_name else {}
        variables[name] = xr.Variable(dims, np.ascontiguousarray(values), attrs=attrs_of)
    if gauges is not None:
        variables.update(_gauge_variables(gauges))
    ds.update(variables)  # one merge for all variables (one per variable costs ~1 ms each)
    ds["time"].attrs.update(units="s", long_name="simulated time")
    ds["z"].attrs.update(units="cm", long_name="cell-centre z")
    ds["r"].attrs.update(units="cm", long_name="cell-centre r (x if planar)")
    return ds


def _gauge_variables(gauges: GaugeHistory) -> dict[str, xr.Variable]:
    """The gauge histories and their `gauge_time` coordinate, as variables."""
    import xarray as xr

    out = {"gauge_time": xr.Variable(
        ("gauge_time",), np.asarray(gauges.time),
        attrs={"units": "s", "long_name": "simulated time of the gauge samples",
               "sampled_every_steps": gauges.every})}
    for name, (values, var_attrs) in gauges.variables.items():
        out[name] = xr.Variable(("gauge_time",), np.ascontiguousarray(values), attrs=var_attrs)
    return out


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write `ds` to netCDF4 at `path` atomically (a temporary file beside it, then rename)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(suffix=".nc.tmp", dir=path.parent if str(path.parent) else ".")
    os.close(fd)
    try:
        ds.to_netcdf(tmp, format="NETCDF4")
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it 0600
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def check_writable(path: str | Path) -> Path:
    """`path` as a Path if a file can be written there; else `ValueError` naming it.

    For a long run, before it starts: the folder must exist and be writable, and `path` must
    not be a folder.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise ValueError(f"-o {path}: is a folder, not a file name")
    if not folder.is_dir():
        raise ValueError(f"-o {path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"-o {path}: folder {folder} is not writable")
    return path
