"""Noh implosion: closed-form numbers (Noh 1987, J. Comput. Phys. 72, 78) and jump conditions."""

from __future__ import annotations

import numpy as np
import pytest

from hydro.exact.noh import Noh

GEOMETRIES = ("planar", "cylindrical", "spherical")


def test_cylindrical_noh_gamma_five_thirds_closed_form() -> None:
    noh = Noh("cylindrical", gamma=5.0 / 3.0, u0=1.0, rho0=1.0)
    assert noh.shock_speed == pytest.approx(1.0 / 3.0, rel=1e-12)
    assert noh.post_shock_density == pytest.approx(16.0, rel=1e-12)  # ((γ+1)/(γ−1))² = 4²
    assert noh.post_shock_pressure == pytest.approx(16.0 / 3.0, rel=1e-12)
    t = 0.6
    r = np.array([0.05, 0.1, 0.19, 0.21, 0.3, 0.6, 1.0])
    q = noh.sample(r, t)
    inside = r < t / 3.0
    np.testing.assert_allclose(q.rho[inside], 16.0, rtol=1e-12)
    np.testing.assert_allclose(q.rho[~inside], 1.0 + t / r[~inside], rtol=1e-12)
    np.testing.assert_array_equal(q.u, np.where(inside, 0.0, -1.0))
    np.testing.assert_allclose(q.p, np.where(inside, 16.0 / 3.0, 0.0), rtol=1e-12)


@pytest.mark.parametrize(("geometry", "ratio"), [("planar", 4.0), ("spherical", 64.0)])
def test_planar_and_spherical_post_shock_density(geometry: str, ratio: float) -> None:
    noh = Noh(geometry, gamma=5.0 / 3.0)
    assert noh.post_shock_density == pytest.approx(ratio, rel=1e-12)
    assert noh.post_shock_pressure == pytest.approx(ratio / 3.0, rel=1e-12)


@pytest.mark.parametrize("geometry", GEOMETRIES)
@pytest.mark.parametrize("gamma", [1.4, 5.0 / 3.0, 3.0])
def test_shock_satisfies_rankine_hugoniot(geometry: str, gamma: float) -> None:
    noh = Noh(geometry, gamma=gamma, u0=2.5, rho0=0.7)
    t = 1.3
    d = noh.shock_speed
    radius = noh.shock_radius(t)
    up, down = noh.sample([radius * (1 + 1e-13)], t), noh.sample([radius * (1 - 1e-13)], t)
    m_up, m_down = up.rho * (up.u - d), down.rho * (down.u - d)
    np.testing.assert_allclose(m_down, m_up, rtol=1e-10)
    np.testing.assert_allclose(down.p + m_down * (down.u - d), up.p + m_up * (up.u - d),
                               rtol=1e-10)
    h_up = up.e + up.p / up.rho + 0.5 * (up.u - d) ** 2
    h_down = down.e + down.p / down.rho + 0.5 * (down.u - d) ** 2
    np.testing.assert_allclose(h_down, h_up, rtol=1e-10)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_inflow_satisfies_continuity(geometry: str) -> None:
    """∂ρ/∂t + r^−m ∂(r^m ρ u)/∂r = 0 ahead of the shock, by central differences."""
    noh = Noh(geometry, gamma=5.0 / 3.0)
    m = {"planar": 0, "cylindrical": 1, "spherical": 2}[geometry]
    t, h = 0.9, 1e-5
    r = np.linspace(0.5, 2.0, 7)
    drho_dt = (noh.sample(r, t + h).rho - noh.sample(r, t - h).rho) / (2 * h)

    def flux(x):
        q = noh.sample(x, t)
        return x**m * q.rho * q.u

    div = (flux(r + h) - flux(r - h)) / (2 * h) / r**m
    np.testing.assert_allclose(drho_dt + div, 0.0, atol=1e-8)


def test_bad_parameters_are_rejected() -> None:
    with pytest.raises(ValueError, match="geometry"):
        Noh("conical")
    with pytest.raises(ValueError, match="gamma"):
        Noh(gamma=0.9)
    with pytest.raises(ValueError, match="u0"):
        Noh(u0=-1.0)
    with pytest.raises(ValueError, match="r must be"):
        Noh().sample([-0.1], 1.0)
