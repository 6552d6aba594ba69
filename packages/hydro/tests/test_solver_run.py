"""`hydro.run` and `hydro run`: output schema, determinism, typed errors, netCDF round trip."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from hydro import load_scene, run
from hydro.cli import main
from hydro.scene import scene_from_document
from hydro.solver import SolverError, UnsupportedSceneError
from hydro.solver import diagnostics as diag
from hydro.solver.grid.layout import NG


def _sod(**overrides):
    return load_scene("sod_z", {"grid.nz": 40, "grid.r": [0.0, 0.025], **overrides})


def test_output_follows_the_design_schema():
    scene = _sod(**{"time.outputs": [0.0, 0.1, 0.2],
                    "output.fields": ["pressure", "velocity_z", "volume_fraction",
                                      "temperature", "distension"]})
    ds = run(scene)
    assert list(ds.sizes) == ["time", "material", "z", "r"]
    assert ds.density.dims == ("time", "z", "r")
    assert ds.partial_density.dims == ("time", "material", "z", "r")
    np.testing.assert_array_equal(ds.time.values, [0.0, 0.1, 0.2])
    np.testing.assert_allclose(ds.z.values, scene.grid.z_centres)
    assert list(ds.material.values) == ["gas"]
    np.testing.assert_array_equal(ds.partial_density.sum("material"), ds.density)
    for name in ("pressure", "velocity_z", "volume_fraction", "temperature", "distension"):
        assert name in ds and ds[name].attrs["units"]
    assert "velocity_r" not in ds  # not asked for
    # t = 0 is the initial state: the two Sod halves at (ρ, P) = (1, 1) and (0.125, 0.1)
    np.testing.assert_allclose(ds.density.values[0, :20, 0], 1.0)
    np.testing.assert_allclose(ds.pressure.values[0, 20:, 0], 0.1)
    np.testing.assert_allclose(ds.temperature.values[0, :20, 0], 1.0 / 0.4)  # E/cv, cv = 1
    for key in ("scene_toml", "hydro_version", "schema_version", "steps", "wall_seconds",
                "smallest_dt", "physics"):
        assert key in ds.attrs
    assert load_scene("sod_z").name in ds.attrs["scene_toml"]
    assert ds.attrs["steps"] > 0 and 0.0 < ds.attrs["smallest_dt"] <= 0.2
    for name in ("total_mass", "total_energy", "momentum_z", "boundary_mass_in"):
        assert ds[name].dims == ("time",)


def test_same_scene_gives_the_same_bits():
    scene = scene_from_document({
        "grid": {"nr": 12, "nz": 10, "r": [0.0, 1.2], "z": [0.0, 1.0], "geometry": "planar"},
        "time": {"end": 0.15},
        "materials": {"gas": {"eos": {"model": "ideal_gas", "gamma": 1.4, "cv": 1.0}}},
        "regions": [
            {"name": "a", "material": "gas", "r": [0.0, 1.2], "z": [0.0, 1.0], "density": 1.0,
             "pressure": 0.1},
            {"name": "b", "material": "gas", "r": [0.23, 0.61], "z": [0.17, 0.53],
             "density": 2.0, "pressure": 5.0, "velocity_r": 0.3},
        ],
        "boundaries": {"r_min": "reflect", "r_max": "outflow"},
        "output": {"fields": ["pressure", "velocity_r", "velocity_z"]},
    })
    first, second = run(scene), run(scene)
    for name in first.data_vars:
        assert first[name].values.tobytes() == second[name].values.tobytes(), name



def test_reading_the_fields_does_not_change_the_run():
    """`fields()` re-evaluates the EoS at the current state; it must find exactly the state
    the step left (the flyer plate spalls by 4 µs at this size, where the tension cutoff once
    re-mixed the cells without the steel's elastic sound speed)."""
    from hydro.scenes.flyer_plate import overrides
    from hydro.solver.build import build_simulation

    scene = load_scene("flyer_plate", {**overrides("high"), "grid.nr": 8, "grid.nz": 61})
    states = []
    for read in (False, True):
        sim = build_simulation(scene)
        for t in np.linspace(1.0e-6, 8.0e-6, 8):
            sim.advance_to(t)
            if read:
                sim.fields()
        states.append((sim.stats.steps, sim.mat.rho0.tobytes(), sim.state.vel_z0.tobytes(),
                       sim.state.soundspeed.tobytes()))
    assert sim.spall_cells > 0  # the case the cutoff's re-mix is in
    assert states[0] == states[1]

def test_region_edges_inside_cells_are_painted_conservatively():
    """A region cutting cells gets its exact volume share of mass (no void, one material)."""
    ds = run(load_scene("sod_z", {"grid.nz": 40, "grid.r": [0.0, 0.025],
                                  "regions.high.z": [0.0, 0.4875], "regions.low.z":
                                  [0.4875, 1.0], "time.outputs": [0.0]}))
    assert ds.density.values[0, 19, 0] == pytest.approx(0.5 * (1.0 + 0.125))
    assert ds.total_mass.values[0] == pytest.approx((0.4875 + 0.125 * 0.5125) * 0.025)


@pytest.mark.parametrize(
    "overrides, feature",
    [
        ({"boundaries.z_max": {"kind": "inflow", "material": "other", "density": 1.0}},
         "multi-material cells"),
    ],
)
def test_scenes_the_solver_cannot_run_yet_raise_not_implemented(overrides, feature):
    scene = load_scene("sod_z", {"materials.other": {"eos": {"model": "ideal_gas",
                                                             "gamma": 1.6, "cv": 1.0}},
                                 **overrides})
    with pytest.raises(NotImplementedError, match=feature) as info:
        run(scene)
    assert isinstance(info.value, UnsupportedSceneError)


# porosity and strength run now (tests/test_solver_porosity*.py,
# tests/test_solver_strength*.py)


def test_step_limit_raises_a_typed_error_naming_step_and_time():
    with pytest.raises(SolverError, match="step limit") as info:
        run(_sod(**{"time.max_steps": 3}))
    assert info.value.step == 3
    assert 0.0 < info.value.time < 0.2


def test_bad_state_is_located_by_cell():
    nr, nz = 3, 4
    shape = (nz + 2 * NG, nr + 2 * NG)
    rho, e, p, c = (np.ones(shape) for _ in range(4))
    u, w = np.zeros((shape[0] + 1, shape[1] + 1)), np.zeros((shape[0] + 1, shape[1] + 1))
    cell = np.zeros(2, dtype=np.int64)
    assert diag.first_bad_cell(rho, e, p, c, u, w, nr, nz, cell) == diag.OK
    e[NG + 2, NG + 1] = np.nan
    assert diag.first_bad_cell(rho, e, p, c, u, w, nr, nz, cell) == diag.BAD_ENERGY
    assert tuple(cell) == (2, 1)
    rho[NG + 1, NG] = -1.0
    assert diag.first_bad_cell(rho, e, p, c, u, w, nr, nz, cell) == diag.BAD_DENSITY
    assert tuple(cell) == (1, 0)
    error = SolverError(7, 1.5e-6, (1, 0), diag.REASONS[diag.BAD_DENSITY])
    assert "step 7" in str(error) and "z index 1, r index 0" in str(error)


def test_cli_run_writes_the_dataset_as_netcdf(tmp_path, capsys):
    out = tmp_path / "sod.nc"
    assert main(["run", "sod_z", "-s", "grid.nz=40", "-s", "grid.r=[0.0, 0.025]",
                 "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    with xr.open_dataset(out) as ds:
        expected = run(_sod())
        np.testing.assert_array_equal(ds.density.values, expected.density.values)
        assert ds.attrs["steps"] == expected.attrs["steps"]
    assert not list(tmp_path.glob("*.tmp"))


def test_cli_run_reports_an_unsupported_scene(tmp_path, capsys):
    inflow = 'boundaries.z_max={kind="inflow", material="steel", density=7.81}'
    assert main(["run", "flyer_plate", "-s", inflow, "-o", str(tmp_path / "x.nc")]) == 3
    assert "inflow boundary with several materials" in capsys.readouterr().err
    assert not (tmp_path / "x.nc").exists()


def test_outflow_across_a_single_cell_is_refused_naming_the_key():
    from hydro.scene import SceneError

    with pytest.raises(SceneError, match=r"boundaries\.r_max"):
        run(load_scene("sod_z", {"boundaries.r_max": "outflow"}))


def test_progress_bar_runs_in_simulated_time(capsys):
    ds = run(_sod(), progress=True)
    assert ds.attrs["steps"] > 0
    assert "sod_z" in capsys.readouterr().err


def test_a_run_with_compiled_kernels_prints_no_compile_line(capsys):
    """The kernels are compiled (the suite's warm-up, or the run above): no line, and the
    cache check agrees with Numba's own cache index."""
    from hydro.solver.kernel_cache import compile_note, kernels_cached

    run(_sod(), progress=True)
    assert kernels_cached(multi=False)
    assert compile_note(multi=False) is None
    assert "compiling solver kernels" not in capsys.readouterr().err


def test_an_empty_numba_cache_gets_the_compile_line(tmp_path):
    """In a fresh interpreter whose Numba cache is an empty folder nothing is compiled yet:
    one line naming the first-run compile (no kernel is compiled by asking)."""
    import os
    import subprocess
    import sys

    code = ("from hydro.solver.kernel_cache import compile_note\n"
            "print(compile_note(True)); print(compile_note(False))")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True,
                         capture_output=True, text=True).stdout.splitlines()
    assert len(out) == 2
    assert all(line.startswith("compiling solver kernels, first run only, ~") for line in out)


def test_the_progress_clock_starts_after_the_first_step():
    """The ETA leaves out the first step (the compile): the bar's start time is reset then."""
    from hydro.run import _MicrosecondBar

    class Bar:
        total, n, start_t, last_print_t = 10.0, 0.0, -100.0, -100.0

        @staticmethod
        def _time():
            return 5.0

        def update(self, x):
            self.n += x

    bar = Bar()
    wrapped = _MicrosecondBar(bar)
    wrapped.update(1e-6)
    assert (bar.start_t, bar.n) == (5.0, 1.0)
    bar.start_t = 7.0
    wrapped.update(1e-6)
    assert (bar.start_t, bar.n) == (7.0, 2.0)  # only the first step resets it
