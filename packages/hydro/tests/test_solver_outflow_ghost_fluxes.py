"""The ghost cells of an outflow side move along it what the boundary cells move (the
low-speed flyer plate at 64 × 488 failing at 9.74 µs, docs/flyer_plate.md "Second solver
bug").

The ghost column's z-face fluxes came from the ghost cell's own PLIC reconstruction; the
zero-gradient copy has no r-gradient, so its interface, and the material it sent, differed from
the boundary cell's. The boundary node's dual mass flux then did not match the cells around it:
its pre-sweep mass came out negative, and the kinetic energy it "lost" heated a trace of
aluminium to −1e20 erg/g. With `ghost_fluxes` the boundary node's pre-sweep mass is exactly a
quarter of its four cells' masses, as for every interior node.
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro.solver.boundaries import halo as bnd
from hydro.solver.boundaries.ghost_fluxes import outflow_ghost_fluxes_r, outflow_ghost_fluxes_z
from hydro.solver.grid.layout import NG, OUTFLOW, REFLECT
from hydro.solver.remap.interface import classify, reconstruct
from hydro.solver.remap.mixed_remap import material_fluxes_z
from hydro.solver.remap.momentum import node_masses_z

RHO = 2.0  # g/cm³
SIGMA = 1.0e-2  # swept fraction of every (unit-volume) cell: a uniform upward flow
#: aluminium fraction (rows z, columns r; the last column at the outflow side r_max), void
#: elsewhere: two diagonal slivers, the upper one in the boundary column
ALUMINIUM = np.array([[0.1, 0.0],
                      [0.0, 0.1],
                      [0.0, 0.0]])
BC = np.array([REFLECT, OUTFLOW, REFLECT, REFLECT])


def _boundary_node_masses() -> tuple[np.ndarray, np.ndarray]:
    """(pre-sweep mass of the r_max boundary nodes from the dual fluxes, a quarter of their
    four cells' masses before the sweep), g, after a z-sweep of the material fluxes."""
    nz, nr = ALUMINIUM.shape
    n = 1
    ncz, ncr = nz + 2 * NG, nr + 2 * NG
    frac = np.zeros((n + 1, ncz, ncr))
    frac[0, NG:NG + nz, NG:NG + nr] = ALUMINIUM
    frac[1] = 1.0 - frac[0]
    for p in range(n + 1):
        bnd.halo_cells(frac[p], nr, nz, BC)
    rho = np.full((n, ncz, ncr), RHO)
    ener = np.full((n, ncz, ncr), 1.0e9)
    volume = np.ones((ncz, ncr))
    owner = np.zeros((ncz, ncr), dtype=np.int64)
    classify(frac, n, owner)
    la, lb, ld = (np.zeros((n + 1, ncz, ncr)) for _ in range(3))
    reconstruct(frac, n + 1, owner, la, lb, ld)
    vol_flux = np.full((ncz + 1, ncr), SIGMA)
    vflux, mflux, eflux = (np.zeros((n, ncz + 1, ncr)) for _ in range(3))
    mass_flux, energy_flux = np.zeros((ncz + 1, ncr)), np.zeros((ncz + 1, ncr))
    material_fluxes_z(vol_flux, frac, rho, ener, volume, la, lb, ld, owner, n, vflux, mflux,
                      eflux, mass_flux, energy_flux, nz)
    outflow_ghost_fluxes_z(vol_flux, vflux, mflux, eflux, mass_flux, energy_flux, n, BC, nr, nz)
    mass_pre = frac[0] * RHO * volume
    density = mass_pre.copy()  # unit volumes: density = mass
    density[NG:NG + nz, NG:NG + nr] += mass_flux[NG:NG + nz, NG:NG + nr] \
        - mass_flux[NG + 1:NG + nz + 1, NG:NG + nr]
    bnd.halo_cells(density, nr, nz, BC)
    bnd.halo_faces_z(mass_flux, nz, BC)
    node_flux, node_pre, node_post = (np.zeros((ncz + 1, ncr + 1)) for _ in range(3))
    no_share = np.zeros_like(density)  # no contact offsets: the plain quarters
    node_masses_z(mass_flux, density, volume, no_share, no_share.copy(), node_flux, node_pre,
                  node_post, nr, nz)
    j = NG + nr  # the boundary node column
    rows = slice(NG, NG + nz + 1)
    quarter = 0.25 * (mass_pre[NG - 1:NG + nz, j - 1] + mass_pre[NG - 1:NG + nz, j]
                      + mass_pre[NG:NG + nz + 1, j - 1] + mass_pre[NG:NG + nz + 1, j])
    return node_pre[rows, j], quarter


def test_boundary_node_mass_before_the_sweep_is_its_cells_quarter_mass():
    # the old ghost fluxes gave the top boundary node −0.001 g (it holds none)
    pre, quarter = _boundary_node_masses()
    assert pre.min() >= 0.0
    np.testing.assert_allclose(pre, quarter, rtol=0.0, atol=1e-15)


@pytest.mark.parametrize("along_z", [True, False])
def test_a_ghost_face_moves_the_boundary_face_shares_per_unit_volume_flux(along_z):
    n, nr, nz = 2, 2, 2
    ncz, ncr = nz + 2 * NG, nr + 2 * NG
    shape = (ncz + 1, ncr) if along_z else (ncz, ncr + 1)
    rng = np.random.default_rng(3)
    vol_flux = rng.uniform(1.0, 2.0, shape)
    vflux, mflux, eflux = (rng.uniform(0.0, 1.0, (n, *shape)) for _ in range(3))
    if along_z:
        kb, jb, kg, jg = NG + 1, NG + nr - 1, NG + 1, NG + nr + 1
        k_opp, j_opp = NG + 1, NG - 2  # r_min side is reflecting: left alone
        bc = np.array([REFLECT, OUTFLOW, REFLECT, REFLECT])
        vol_flux[NG + 2, jg] = -vol_flux[NG + 2, jg]  # flows the other way than its boundary face
        kr, jr = NG + 2, jg
        run = outflow_ghost_fluxes_z
    else:
        kb, jb, kg, jg = NG, NG + 1, NG - 2, NG + 1
        k_opp, j_opp = NG + nz + 1, NG + 1  # z_max side is reflecting: left alone
        bc = np.array([REFLECT, REFLECT, OUTFLOW, REFLECT])
        vol_flux[NG - 1, NG + 2] = -vol_flux[NG - 1, NG + 2]
        kr, jr = NG - 1, NG + 2
        run = outflow_ghost_fluxes_r
    kept = mflux[:, k_opp, j_opp].copy()
    mass_flux, energy_flux = np.zeros(shape), np.zeros(shape)
    run(vol_flux, vflux, mflux, eflux, mass_flux, energy_flux, n, bc, nr, nz)
    scale = vol_flux[kg, jg] / vol_flux[kb, jb]
    np.testing.assert_allclose(mflux[:, kg, jg], scale * mflux[:, kb, jb], rtol=1e-12)
    np.testing.assert_allclose(vflux[:, kg, jg], scale * vflux[:, kb, jb], rtol=1e-12)
    np.testing.assert_allclose(mass_flux[kg, jg], mflux[:, kg, jg].sum(), rtol=1e-12)
    np.testing.assert_allclose(energy_flux[kg, jg], eflux[:, kg, jg].sum(), rtol=1e-12)
    assert np.array_equal(mflux[:, kr, jr], np.zeros(n))  # against its boundary face: none
    assert np.array_equal(mflux[:, k_opp, j_opp], kept)


@pytest.mark.slow
def test_low_speed_flyer_plate_at_the_papers_resolution_reaches_12_us():
    # stopped at step 641, 9.74 µs ("time step 2.6e-63 s below the floor") before the fix
    from hydro.scene import load_scene
    from hydro.scenes.flyer_plate import overrides
    from hydro.solver.build import build_simulation

    sim = build_simulation(load_scene("flyer_plate", overrides("low")))
    start = sim.material_totals()[0].sum()
    sim.advance_to(12.0e-6)
    fields = sim.fields()
    assert np.all(np.isfinite(fields["energy"])) and fields["density"].min() >= 0.0
    frac = fields["volume_fraction"]
    assert frac.min() >= 0.0 and frac.sum(axis=0).max() <= 1.0 + 1e-12
    # outflow sides let material out, never in: the grid's mass cannot rise
    assert sim.material_totals()[0].sum() <= start * (1.0 + 1e-12)
