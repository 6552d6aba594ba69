"""A tabulated EoS in the solver: the steel–aluminium impact with the aluminium tabulated.

The writer tabulates the scene's Mie–Grüneisen aluminium on N × N and 2N × 2N nodes; the run
with the table must approach the run with the analytic EoS as the table's interpolation error
falls (order ≥ 4: the interpolant's P error falls like h⁵–h⁶, measured 6.0 in
benchmarks/bench_table_eos.py), and a table that does not cover the run stops it with an error
naming the material and the variable. Grids are tiny (nz = 60, 1 µs).
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro import load_scene, run
from hydro.materials import MieGruneisen, tabulate, write_sesame
from hydro.materials.sesame import grid_through
from hydro.solver import SolverError


def _aluminium() -> MieGruneisen:
    return load_scene("impact_steel_aluminium").materials["aluminum"].eos


def _table(path, n: int, rho_hi: float = 4.8) -> dict:
    al = _aluminium()
    write_sesame(path, tabulate(al, grid_through(al.rho0, 2.0, rho_hi, n),
                                grid_through(al.t0, 0.003, 3.0, n, geometric=True),
                                material_id=3719))
    return {"model": "table", "path": str(path), "material_id": 3719}


def _impact(eos: dict | None = None):
    over = {"grid.nz": 60}
    if eos is not None:
        over["materials.aluminum.eos"] = eos
    return run(load_scene("impact_steel_aluminium", over))


def _l1(a, b) -> float:
    return float(np.abs(a - b).sum() / np.abs(b).sum())


def test_tabulated_aluminium_converges_to_the_analytic_run(tmp_path):
    ref = _impact()
    coarse = _impact(_table(tmp_path / "a24.ses", 24))
    fine = _impact(_table(tmp_path / "a48.ses", 48))
    for field in ("pressure", "density"):
        e1 = _l1(coarse[field].values[-1], ref[field].values[-1])
        e2 = _l1(fine[field].values[-1], ref[field].values[-1])
        assert e2 < e1 / 16.0, (field, e1, e2)


def test_a_state_outside_the_table_stops_the_run_naming_it(tmp_path):
    # the shocked aluminium reaches ρ ≈ 4.2 g/cm³; a table that ends at 3.5 cannot hold it
    with pytest.raises(SolverError, match=r"in cell .*: material 'aluminum': density "
                                          r"3\.\d+ g/cm³ outside its table \[1\.98"):
        _impact(_table(tmp_path / "short.ses", 24, rho_hi=3.5))


def test_single_material_table_at_its_reference_state_stays_at_rest(tmp_path):
    """One tabulated material filling the grid (the single-material path): at (ρ0, E = 0), a
    node of the table, P = 0 to round-off, so nothing moves."""
    from hydro.scene import scene_from_document

    doc = {
        "grid": {"nr": 1, "nz": 20, "r": [0.0, 0.05], "z": [0.0, 1.0], "geometry": "planar"},
        "time": {"end": 2.0e-7},
        "materials": {"aluminum": {"eos": _table(tmp_path / "a.ses", 24)}},
        "regions": [{"name": "block", "material": "aluminum", "r": [0.0, 1.0], "z": [0.0, 1.0]}],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": "reflect",
                       "z_max": "reflect"},
        "output": {"fields": ["pressure", "velocity_z"]},
    }
    ds = run(scene_from_document(doc))
    k0 = _aluminium().bulk_modulus
    assert np.abs(ds.pressure.values[-1]).max() < 1e-14 * k0
    assert np.abs(ds.velocity_z.values[-1]).max() < 1e-14 * _aluminium().cs
