"""`radiography` user errors are one line with exit status 2; `make` says what it wrote.

A truncated or non-netCDF input used to end in an OSError traceback (exit 1); `make` wrote
its file without a word; output files must follow the user's umask.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys

import pytest

from radiography import write_netcdf

RADIOGRAPHY = [sys.executable, "-m", "radiography"]


@pytest.fixture
def hydro_file(tmp_path, flyer_ds):
    return write_netcdf(flyer_ds, tmp_path / "hydro.nc")


def radiography(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*RADIOGRAPHY, *args], capture_output=True, text=True, timeout=300)


def assert_one_line_error(result: subprocess.CompletedProcess, *needles: str) -> None:
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]


@pytest.mark.parametrize("damage", ["truncated", "text", "empty", "missing"])
def test_make_refuses_an_unreadable_input_on_one_line(damage, hydro_file, tmp_path):
    bad = tmp_path / "bad.nc"
    if damage == "truncated":
        bad.write_bytes(hydro_file.read_bytes()[:2000])
    elif damage == "text":
        bad.write_text("time,density\n0,1\n")
    elif damage == "empty":
        bad.write_bytes(b"")
    result = radiography("make", str(bad), "-o", str(tmp_path / "rad.nc"))
    assert_one_line_error(result, str(bad))
    assert not (tmp_path / "rad.nc").exists()


def test_figure_refuses_an_unreadable_radiograph_on_one_line(tmp_path):
    bad = tmp_path / "bad.nc"
    bad.write_text("not netCDF")
    result = radiography("figure", str(bad), "-o", str(tmp_path / "f.png"))
    assert_one_line_error(result, str(bad))


def test_make_says_what_it_wrote_and_follows_the_umask(hydro_file, tmp_path):
    target = tmp_path / "rad.nc"
    old = os.umask(0o022)
    try:
        result = radiography("make", str(hydro_file), "-o", str(target), "--noise", "ood",
                             "--seed", "4")
    finally:
        os.umask(old)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith(f"wrote {target}: 2 frames"), result.stdout
    assert "noise ood, seed 4" in result.stdout
    assert stat.S_IMODE(target.stat().st_mode) == 0o644
