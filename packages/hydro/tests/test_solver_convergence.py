"""Convergence of the Lagrange-remap solver against exact solutions (planar).

Sod (discontinuous): the L1 density error against the cell averages of the exact Riemann
solution must fall with observed order ≥ 0.6 (a contact limits first-order-in-shocks schemes to
about 2/3). The smooth isentropic pulse: order ≥ 1.8 (the scheme is second order).
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro import load_scene, run
from hydro.exact import PrimitiveState, ideal_gas_riemann
from hydro.exact.norms import error_norms
from hydro.scene import scene_from_document
from hydro.scenes import acoustic_pulse

SOD_TIME = 0.2
SOD_DIAPHRAGM = 0.5


def _observed_order(cells: list[int], errors: list[float]) -> float:
    """Least-squares slope of log(error) against log(cell width)."""
    slope, _ = np.polyfit(np.log(1.0 / np.asarray(cells)), np.log(errors), 1)
    return float(slope)


def _sod_l1(nz: int) -> float:
    scene = load_scene("sod_z", {"grid.nz": nz, "grid.r": [0.0, 1.0 / nz]})
    rho = run(scene).density.values[-1, :, 0]
    exact = ideal_gas_riemann(PrimitiveState(1.0, 0.0, 1.0), PrimitiveState(0.125, 0.0, 0.1), 1.4)
    edges = np.linspace(0.0, 1.0, nz + 1)
    return error_norms(
        rho, edges, lambda z: exact.sample(z, SOD_TIME, SOD_DIAPHRAGM).rho,
        breakpoints=exact.breakpoints(SOD_TIME, SOD_DIAPHRAGM),
    ).l1


def test_sod_density_converges_with_order_at_least_0p6():
    cells = [100, 200, 400]
    errors = [_sod_l1(n) for n in cells]
    assert errors[0] > errors[1] > errors[2]
    pairwise = np.log2(np.asarray(errors[:-1]) / np.asarray(errors[1:]))
    assert np.all(pairwise >= 0.6), pairwise
    assert _observed_order(cells, errors) >= 0.6


def _pulse_l1(nz: int) -> float:
    scene = scene_from_document(acoustic_pulse.document(nz))
    rho = run(scene).density.values[-1, :, 0]
    edges = np.linspace(0.0, acoustic_pulse.LENGTH, nz + 1)
    return error_norms(rho, edges, lambda z: acoustic_pulse.exact_density(z, acoustic_pulse.END)).l1


def test_smooth_pulse_converges_with_order_at_least_1p8():
    cells = [100, 200, 400]
    errors = [_pulse_l1(n) for n in cells]
    assert errors[0] > errors[1] > errors[2]
    assert _observed_order(cells, errors) >= 1.8


def test_pulse_exact_solution_moves_along_characteristics():
    """The reference itself: at small amplitude the pulse translates at the sound speed 1."""
    z = np.linspace(0.0, 2.0, 401)
    shifted = acoustic_pulse.exact_density(z + 0.3, 0.3)
    initial = acoustic_pulse.density0(z)
    # the profile is carried with speed 1 + O(A): displacement error ≤ (γ+1)/2 · A · t
    bound = 0.5 * (acoustic_pulse.GAMMA + 1.0) * acoustic_pulse.AMPLITUDE * 0.3
    slope = np.max(np.abs(np.gradient(initial, z)))
    assert np.max(np.abs(shifted - initial)) <= bound * slope * 1.01


@pytest.mark.parametrize("field_z, field_r", [("density", "density"),
                                              ("pressure", "pressure"),
                                              ("velocity_z", "velocity_r")])
def test_planar_sod_along_r_equals_sod_along_z(field_z, field_r, sod_pair):
    along_z, along_r = sod_pair
    a = along_z[field_z].values[-1, :, 0]
    b = along_r[field_r].values[-1, 0, :]
    scale = np.max(np.abs(a))
    assert np.max(np.abs(a - b)) <= 1e-12 * scale


@pytest.fixture(scope="module")
def sod_pair():
    return run(load_scene("sod_z")), run(load_scene("sod_r"))


def test_builtin_acoustic_pulse_is_the_generated_document(assert_close_tree):
    """The stored TOML is `document(DEFAULT_NZ)` to round-off (it was written on another CPU;
    regenerate with the module if this fails)."""
    stored = load_scene("acoustic_pulse")
    generated = scene_from_document(acoustic_pulse.document(acoustic_pulse.DEFAULT_NZ))
    assert_close_tree(stored, generated)
