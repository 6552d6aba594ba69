"""netCDF in and out; writes go to a temporary file that is then renamed into place."""

from __future__ import annotations

import os
from pathlib import Path

import xarray as xr

from radiography.errors import RadiographyInputError


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write `ds` to `path` atomically (temporary file in the same folder, then rename)."""
    target = Path(path)
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()
    return target


def read_netcdf(path: str | os.PathLike) -> xr.Dataset:
    """Load a netCDF file fully into memory and close it.

    A missing, truncated or non-netCDF file raises `RadiographyInputError` naming it.
    """
    source = Path(path)
    if not source.is_file():
        raise RadiographyInputError(f"{source}: no such file")
    try:
        return xr.load_dataset(source, engine="netcdf4")
    except (OSError, ValueError) as error:  # netCDF4/HDF5 read errors, a 0-byte file
        reason = " ".join(str(error).split()) or type(error).__name__
        raise RadiographyInputError(f"{source}: not a readable netCDF file ({reason})") from None
