"""Numba kernels of the remap and the viscosity against slow NumPy references and identities."""

from __future__ import annotations

import numpy as np
import pytest

from hydro.solver.grid.layout import NG
from hydro.solver.lagrange import viscosity
from hydro.solver.lagrange.viscosity import Q_LINEAR, Q_QUADRATIC
from hydro.solver.remap import momentum, remap

NR, NZ = 7, 5
SHAPE = (NZ + 2 * NG, NR + 2 * NG)


def _vl(a, b):
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(a * b > 0.0, 2.0 * a * b / (a + b), 0.0)


def _random_cells(seed: int):
    rng = np.random.default_rng(seed)
    rho = rng.uniform(0.5, 2.0, SHAPE)
    e = rng.uniform(1.0, 3.0, SHAPE)
    pre = rng.uniform(0.8, 1.2, SHAPE)
    vol_flux_r = rng.uniform(-0.4, 0.4, (SHAPE[0], SHAPE[1] + 1))
    return rho, e, pre, vol_flux_r


def _reference_fluxes_r(vol_flux_r, rho, e, pre):
    """Upwind-donor van Leer fluxes, written with flow-dependent index arrays."""
    j = np.arange(NG, NG + NR + 1)[None, :].repeat(rho.shape[0], axis=0)
    f = np.take_along_axis(vol_flux_r, j, axis=1)
    pos = f > 0.0
    donor, up, down = np.where(pos, j - 1, j), np.where(pos, j - 2, j + 1), np.where(pos, j, j - 1)

    def at(a, idx):
        return np.take_along_axis(a, idx, axis=1)

    rd, ru, rw, vd = at(rho, donor), at(rho, up), at(rho, down), at(pre, donor)
    mass = f * (rd + 0.5 * (1.0 - np.abs(f) / vd) * _vl(rd - ru, rw - rd))
    ed, eu, ew = at(e, donor), at(e, up), at(e, down)
    sigma_m = np.abs(mass) / (rd * vd)
    return mass, mass * (ed + 0.5 * (1.0 - sigma_m) * _vl(ed - eu, ew - ed))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_cell_fluxes_match_the_numpy_reference(seed):
    rho, e, pre, vfr = _random_cells(seed)
    mass, energy = np.zeros_like(vfr), np.zeros_like(vfr)
    remap.cell_fluxes_r(vfr, rho, e, pre, mass, energy, NR)
    ref_mass, ref_energy = _reference_fluxes_r(vfr, rho, e, pre)
    faces = slice(NG, NG + NR + 1)
    np.testing.assert_allclose(mass[:, faces], ref_mass, rtol=1e-13, atol=0.0)
    np.testing.assert_allclose(energy[:, faces], ref_energy, rtol=1e-13, atol=0.0)


def test_z_fluxes_are_the_transpose_of_r_fluxes():
    rho, e, pre, vfr = _random_cells(3)
    mass_r, energy_r = np.zeros_like(vfr), np.zeros_like(vfr)
    remap.cell_fluxes_r(vfr, rho, e, pre, mass_r, energy_r, NR)
    rho_t, e_t, pre_t = (np.ascontiguousarray(a.T) for a in (rho, e, pre))
    vfz = np.ascontiguousarray(vfr.T)
    mass_z, energy_z = np.zeros_like(vfz), np.zeros_like(vfz)
    remap.cell_fluxes_z(vfz, rho_t, e_t, pre_t, mass_z, energy_z, NR)
    faces = slice(NG, NG + NR + 1)
    np.testing.assert_array_equal(mass_z[faces, :], mass_r[:, faces].T)
    np.testing.assert_array_equal(energy_z[faces, :], energy_r[:, faces].T)


def test_van_leer_limiter_properties():
    a = np.linspace(-2.0, 2.0, 41)
    for x in a:
        for y in a:
            phi = remap.van_leer(x, y)
            assert phi == remap.van_leer(y, x)
            if x * y <= 0.0:
                assert phi == 0.0  # extremum: first order, no new extremum
            else:
                assert abs(phi) <= 2.0 * min(abs(x), abs(y)) + 1e-15
                assert np.sign(phi) == np.sign(x)
    assert remap.van_leer(0.3, 0.3) == pytest.approx(0.3)  # smooth: the central difference


def test_momentum_advection_conserves_momentum_and_keeps_uniform_velocity():
    rng = np.random.default_rng(4)
    nodes = (NZ + 2 * NG + 1, NR + 2 * NG + 1)
    node_flux = rng.uniform(-0.2, 0.2, nodes)
    mass_post = rng.uniform(1.0, 2.0, nodes)
    mass_pre = mass_post.copy()
    mass_pre[:, 1:] += node_flux[:, 1:] - node_flux[:, :-1]  # pre = post − inflow + outflow
    vel = rng.normal(size=nodes)
    before = vel.copy()
    mom, ke_flux, ke_lost = (np.zeros(nodes) for _ in range(3))
    momentum.advect_velocity_r(vel, node_flux, mass_pre, mass_post, mom, ke_flux, ke_lost, NR, NZ)
    rows, cols = slice(NG, NG + NZ + 1), slice(NG, NG + NR + 1)
    change = (vel * mass_post - before * mass_pre)[rows, cols].sum(axis=1)
    boundary = mom[rows, NG - 1] - mom[rows, NG + NR]  # in through the first, out the last
    np.testing.assert_allclose(change, boundary, atol=1e-13)
    uniform = np.full(nodes, 0.7)
    momentum.advect_velocity_r(uniform, node_flux, mass_pre, mass_post, mom, ke_flux, ke_lost,
                               NR, NZ)
    np.testing.assert_allclose(uniform, 0.7, rtol=1e-12)


def test_viscosity_acts_only_in_compression_and_vanishes_in_smooth_flow():
    nodes = (NZ + 2 * NG + 1, NR + 2 * NG + 1)
    rho, c, q = np.ones(SHAPE), np.full(SHAPE, 2.0), np.zeros(SHAPE)
    zero = np.zeros(nodes)
    z = np.arange(nodes[0], dtype=float)[:, None] * np.ones(nodes)
    viscosity.viscosity(zero, 0.5 * z, rho, c, q, Q_QUADRATIC, Q_LINEAR, NR, NZ)
    assert np.all(q == 0.0)  # uniform expansion
    viscosity.viscosity(zero, -0.5 * z, rho, c, q, Q_QUADRATIC, Q_LINEAR, NR, NZ)
    assert np.all(q == 0.0)  # uniform compression is smooth: Christensen's ψ = 1
    step = np.where(z > NG + 2, -1.0, 0.0)  # a velocity jump of −1 across interior row 2
    viscosity.viscosity(zero, step, rho, c, q, Q_QUADRATIC, Q_LINEAR, NR, NZ)
    jump_row = q[NG + 2, NG:NG + NR]
    np.testing.assert_allclose(jump_row, Q_QUADRATIC * 1.0 + Q_LINEAR * 2.0)  # ψ = 0 at a shock
    assert np.all(np.delete(q[NG:NG + NZ, NG:NG + NR], 2, axis=0) == 0.0)
