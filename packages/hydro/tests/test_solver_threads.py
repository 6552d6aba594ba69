"""`[solver] threads`: one run on several threads gives the same bits as on one.

* the flyer plate (P–α aluminium, von Mises steel, void, tension cutoffs, outflow sides) on a
  small grid through impact, compaction and the start of release: every output field of a
  2-thread run equals the 1-thread run's bit for bit, and so does the single-material shock
  tube. Run in a child interpreter with a pool of two threads (`NUMBA_NUM_THREADS=2`), so the
  check is the same on a one-core machine (threads then share the core, which changes
  nothing but the time);
* a one-thread run starts no thread pool: a process that has run the flyer plate can fork a
  worker that runs it again (Numba's GNU OpenMP pool would abort that child);
* the scene key and the CLI flag: a bad count is a `SceneError` naming `solver.threads`, more
  threads than Numba's pool an error naming the limit, and the run records its count.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numba
import pytest

from hydro import load_scene, run
from hydro.cli import main
from hydro.scene import SceneError
from hydro.solver import threads

CHILD = r"""
import json, sys
import numpy as np
from hydro import load_scene, run
from hydro.scenes.flyer_plate import overrides

def fields(ds):
    return {k: np.asarray(v) for k, v in ds.data_vars.items() if "time" in v.dims}

report = {}
cases = {
    "flyer_plate": ("flyer_plate", {**overrides("high"), "grid.nr": 16, "grid.nz": 122,
                                    "time.end": 4.0e-6, "time.outputs": [2.0e-6, 4.0e-6]}),
    "sod": ("sod_z", {"grid.nz": 200}),
}
for case, (name, base) in cases.items():
    one = run(load_scene(name, {**base, "solver.threads": 1}))
    two = run(load_scene(name, {**base, "solver.threads": 2}))
    a, b = fields(one), fields(two)
    report[case] = {
        "steps": [int(one.attrs["steps"]), int(two.attrs["steps"])],
        "threads": [int(one.attrs["threads"]), int(two.attrs["threads"])],
        "differ": [k for k in a if not np.array_equal(a[k], b[k], equal_nan=True)],
        "fields": len(a),
    }
print(json.dumps(report))
"""


@pytest.fixture(scope="module")
def two_thread_report() -> dict:
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    proc = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                          env=env, check=True, timeout=1800)
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(numba.config.DISABLE_JIT, reason="two full runs: too slow without JIT")
@pytest.mark.parametrize("case", ["flyer_plate", "sod"])
def test_two_threads_give_the_same_bits(two_thread_report: dict, case: str) -> None:
    r = two_thread_report[case]
    assert r["threads"] == [1, 2]
    assert r["steps"][0] == r["steps"][1] > 10
    assert r["fields"] >= 6
    assert r["differ"] == []


FORK_CHILD = r"""
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from hydro import load_scene, run
from hydro.scenes.flyer_plate import overrides

def steps(_):
    scene = load_scene("flyer_plate", {**overrides("high"), "grid.nr": 8, "grid.nz": 61,
                                       "time.end": 1.0e-6, "time.outputs": [1.0e-6]})
    return int(run(scene).attrs["steps"])

if __name__ == "__main__":
    parent = steps(0)
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
        child = list(pool.map(steps, [0]))[0]
    print(parent, child)
"""


@pytest.mark.skipif(numba.config.DISABLE_JIT, reason="full runs: too slow without JIT")
def test_one_thread_runs_leave_forking_safe(tmp_path) -> None:
    script = tmp_path / "fork_child.py"
    script.write_text(FORK_CHILD)
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          env=env, timeout=1800)
    assert proc.returncode == 0, proc.stderr[-2000:]
    parent, child = map(int, proc.stdout.split()[-2:])
    assert parent == child > 0


@pytest.mark.parametrize("bad", [0, -1, True, 1.5, "2"])
def test_bad_thread_count_names_the_key(bad) -> None:
    with pytest.raises(SceneError, match=r"solver\.threads"):
        load_scene("sod_z", {"solver.threads": bad})


def test_more_threads_than_the_pool_is_an_error() -> None:
    scene = load_scene("sod_z", {"grid.nz": 20, "solver.threads": threads.available() + 1})
    with pytest.raises(ValueError, match="NUMBA_NUM_THREADS"):
        run(scene)


def test_cli_threads_flag_sets_the_run(tmp_path, capsys) -> None:
    out = tmp_path / "sod.nc"
    assert main(["run", "sod_z", "-s", "grid.nz=20", "--threads", "1", "-o", str(out)]) == 0
    import xarray as xr

    with xr.open_dataset(out) as ds:
        assert int(ds.attrs["threads"]) == 1
    assert main(["run", "sod_z", "--threads", "0", "-o", str(tmp_path / "x.nc")]) == 2
    assert "solver.threads" in capsys.readouterr().err
