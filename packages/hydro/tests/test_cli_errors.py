"""User errors of `hydro` are one line with exit status 2; odd flyer speeds are warned about.

`hydro run -o /no/such/dir/x.nc` used to run the whole simulation and then lose it to a
FileNotFoundError traceback; a flyer moving away from the target, or a speed typed in km/s
(below 1e3 cm/s), ran silently; output files came out with mode 0600 whatever the umask.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import warnings

import pytest

from hydro import load_scene
from hydro.scenes.flyer_plate import FlyerSpeedWarning

HYDRO = [sys.executable, "-m", "hydro.cli"]


def hydro(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*HYDRO, *args], capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("output", ["/no/such/dir/x.nc", "{tmp}/file.txt/x.nc", "{tmp}"])
def test_run_checks_the_output_path_before_running(output, tmp_path):
    (tmp_path / "file.txt").write_text("not a folder")
    output = output.format(tmp=tmp_path)
    result = hydro("run", "sod_z", "-s", "grid.nz=20", "-o", output)
    assert result.returncode == 2, result.stdout + result.stderr
    assert result.stdout == ""  # nothing ran
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and output in lines[0] and "Traceback" not in result.stderr


@pytest.mark.parametrize(("velocity_z", "words"), [
    (5.0e5, "away from the target"),
    (0.0, "away from the target"),
    (-5.0, "below 1e3 cm/s"),
    (5.0, "away from the target"),
])
def test_an_odd_flyer_speed_is_warned_about_by_its_key(velocity_z, words):
    with pytest.warns(FlyerSpeedWarning, match="regions.flyer.velocity_z") as record:
        load_scene("flyer_plate", {"regions.flyer.velocity_z": velocity_z, "grid.nr": 8})
    assert words in str(record[0].message)


@pytest.mark.parametrize("velocity_z", [-5.0e5, -3.75e5, -2.0e3])
def test_a_flyer_toward_the_target_in_cm_per_s_is_not_warned_about(velocity_z):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_scene("flyer_plate", {"regions.flyer.velocity_z": velocity_z, "grid.nr": 8})


def test_the_cli_prints_the_warning_on_one_line():
    result = hydro("show", "flyer_plate", "-s", "regions.flyer.velocity_z=-5")
    assert result.returncode == 0, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("hydro: warning: regions.flyer.velocity_z = -5")


def test_output_files_follow_the_umask(tmp_path):
    import xarray as xr

    from hydro.output import write_netcdf

    old = os.umask(0o022)
    try:
        path = write_netcdf(xr.Dataset({"a": ("x", [1.0, 2.0])}), tmp_path / "a.nc")
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
