"""Cell averages and error norms: exactness on polynomials and on split discontinuities."""

from __future__ import annotations

import numpy as np
import pytest

from hydro.exact import PrimitiveState, ideal_gas_riemann
from hydro.exact.norms import cell_averages, cell_averages_rz, error_norms, error_norms_rz

EDGES = np.array([0.0, 0.1, 0.35, 0.5, 1.0])


def test_planar_average_of_a_polynomial_is_exact() -> None:
    avg = cell_averages(lambda x: 3.0 * x**5 - x, EDGES, "planar", points=3)
    a, b = EDGES[:-1], EDGES[1:]
    exact = (0.5 * (b**6 - a**6) - 0.5 * (b**2 - a**2)) / (b - a)
    np.testing.assert_allclose(avg, exact, rtol=1e-12)


@pytest.mark.parametrize(("geometry", "m"), [("cylindrical", 1), ("spherical", 2)])
def test_radial_weighting(geometry: str, m: int) -> None:
    """The average of f = r over [a, b] with dV ∝ r^m dr is (m+1)/(m+2) (b^(m+2) − a^(m+2))/…"""
    avg = cell_averages(lambda r: r, EDGES, geometry, points=2)
    a, b = EDGES[:-1], EDGES[1:]
    exact = (m + 1) / (m + 2) * (b ** (m + 2) - a ** (m + 2)) / (b ** (m + 1) - a ** (m + 1))
    np.testing.assert_allclose(avg, exact, rtol=1e-12)
    np.testing.assert_allclose(cell_averages(np.ones_like, EDGES, geometry), 1.0, rtol=1e-12)


@pytest.mark.parametrize("geometry", ["planar", "cylindrical", "spherical"])
def test_breakpoints_make_a_step_average_exact(geometry: str) -> None:
    m = {"planar": 0, "cylindrical": 1, "spherical": 2}[geometry]
    step = 0.42  # inside the cell [0.35, 0.5]
    avg = cell_averages(lambda r: np.where(r < step, 2.0, 1.0), EDGES, geometry,
                        points=2, breakpoints=[step])
    a, b = 0.35, 0.5
    fraction = (step ** (m + 1) - a ** (m + 1)) / (b ** (m + 1) - a ** (m + 1))
    np.testing.assert_allclose(avg, [2.0, 2.0, 1.0 + fraction, 1.0], rtol=1e-12)


def test_error_norms_of_a_known_perturbation() -> None:
    edges = np.linspace(0.0, 2.0, 5)  # volumes 0.5 each
    exact = cell_averages(np.sin, edges, points=8)
    norms = error_norms(exact + np.array([0.1, -0.2, 0.0, 0.3]), edges, np.sin, points=8)
    assert norms.l1 == pytest.approx((0.1 + 0.2 + 0.3) / 4.0, rel=1e-12)
    assert norms.linf == pytest.approx(0.3, rel=1e-12)


def test_sod_cell_cut_by_the_contact_averages_the_two_star_densities() -> None:
    """The average over a cell the contact cuts is the volume-fraction mix of ρ*L and ρ*R."""
    sod = ideal_gas_riemann(PrimitiveState(1.0, 0.0, 1.0), PrimitiveState(0.125, 0.0, 0.1))
    t, x0 = 0.2, 0.5
    contact = x0 + sod.u_star * t
    edges = np.array([contact - 0.01, contact + 0.02])  # between the fan tail and the shock
    avg = cell_averages(lambda x: sod.sample(x, t, x0).rho, edges, points=2,
                        breakpoints=sod.breakpoints(t, x0))
    expected = (0.01 * sod.left.rho_star + 0.02 * sod.right.rho_star) / 0.03
    np.testing.assert_allclose(avg, expected, rtol=1e-12)
    centre_value = sod.sample(edges.mean(), t, x0).rho  # what a point comparison would use
    assert abs(centre_value[0] - expected) > 0.05


def test_rz_averages_are_exact_for_polynomials() -> None:
    r_edges, z_edges = np.array([0.0, 0.5, 1.5]), np.array([-1.0, 0.0, 2.0, 3.0])
    avg = cell_averages_rz(lambda r, z: r * z**2, r_edges, z_edges, "cylindrical", points=2)
    a, b = r_edges[:-1], r_edges[1:]
    r_mean = 2.0 / 3.0 * (b**3 - a**3) / (b**2 - a**2)  # r-weighted mean of r
    c, d = z_edges[:-1], z_edges[1:]
    z2_mean = (d**3 - c**3) / (3.0 * (d - c))
    np.testing.assert_allclose(avg, z2_mean[:, None] * r_mean[None, :], rtol=1e-12)
    planar = cell_averages_rz(lambda r, z: r + z, r_edges, z_edges, "planar", points=1)
    np.testing.assert_allclose(planar, 0.5 * (c + d)[:, None] + 0.5 * (a + b)[None, :])
    norms = error_norms_rz(avg + 1.0, r_edges, z_edges, lambda r, z: r * z**2, points=2)
    assert (norms.l1, norms.linf) == pytest.approx((1.0, 1.0), rel=1e-12)


def test_bad_input_is_rejected() -> None:
    with pytest.raises(ValueError, match="geometry"):
        cell_averages(np.sin, EDGES, "polar")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="strictly increasing"):
        cell_averages(np.sin, [0.0, 0.5, 0.5])
    with pytest.raises(ValueError, match="negative"):
        cell_averages(np.sin, [-0.1, 0.5], "cylindrical")
    with pytest.raises(ValueError, match="shape"):
        error_norms(np.zeros(3), EDGES, np.sin)
    with pytest.raises(ValueError, match="non-finite"):
        error_norms(np.array([0.0, np.nan, 0.0, 0.0]), EDGES, np.sin)
    with pytest.raises(ValueError, match=r"\(nz, nr\)"):
        error_norms_rz(np.zeros((2, 2)), [0.0, 1.0], [0.0, 1.0], lambda r, z: r)
