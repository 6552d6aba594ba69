"""Sedov–Taylor blasts against the exact self-similar solution (`hydro.exact.Sedov`).

Spherical (the built-in `sedov_spherical`: a point blast at the origin of the r–z plane, the
hemisphere above the reflecting plane z = 0, 1 erg in the sphere, γ = 1.4, exact shock radius
1 cm at the end): the shock radius along the axis, the diagonal and the plane z = 0, the L1
density error falling with resolution, conservation and positivity. Cylindrical (the built-in
`sedov_cylindrical` line blast): the shock radius at every resolution. The stored TOMLs are the
modules' generated documents.
"""

from __future__ import annotations

import numba
import numpy as np
import pytest

from hydro import load_scene, run
from hydro.exact.norms import error_norms_rz
from hydro.scene import scene_from_document
from hydro.scenes import sedov_cylindrical, sedov_spherical

COLD_MASS_ENERGY = sedov_spherical.COLD  # erg/g of the ambient gas
# The blasts take thousands of steps: minutes (1D) to hours (2D) as plain Python
# (`nox -s nojit`); their kernels are exercised there by the Noh and Sod tests.
needs_jit = pytest.mark.skipif(numba.config.DISABLE_JIT, reason="blast: too slow without JIT")


def _front(profile: np.ndarray, distance: np.ndarray) -> float:
    """Distance (cm) of the steepest density drop along a ray: the shock."""
    i = int(np.argmax(profile[:-1] - profile[1:]))
    return 0.5 * (distance[i] + distance[i + 1])


def shock_radii(ds) -> dict[str, float]:
    """Shock radius along the axis (first column), the plane z = 0 (first row), the diagonal."""
    rho = ds.density.values[-1]  # (z, r), square cells
    r = ds.r.values
    return {"axis": _front(rho[:, 0], ds.z.values), "plane": _front(rho[0, :], r),
            "diagonal": _front(np.diag(rho), np.hypot(r, ds.z.values))}


@pytest.fixture(scope="module")
def spherical():
    return {n: run(scene_from_document(sedov_spherical.document(n))) for n in (40, 80)}


@needs_jit
def test_spherical_shock_radius_within_3_percent_along_axis_diagonal_and_plane(spherical):
    exact = sedov_spherical.exact_solution()
    radius = exact.shock_radius(sedov_spherical.end_time())
    assert radius == pytest.approx(1.0, rel=1e-12)
    for ray, value in shock_radii(spherical[80]).items():
        assert value == pytest.approx(radius, rel=0.03), ray


@needs_jit
def test_spherical_density_error_falls_with_resolution(spherical):
    exact = sedov_spherical.exact_solution()
    t = sedov_spherical.end_time()

    def rho(r, z):
        return exact.sample(np.hypot(r, z), t).rho

    errors = []
    for n, ds in spherical.items():
        edges = np.linspace(0.0, sedov_spherical.OUTER, n + 1)
        errors.append(error_norms_rz(ds.density.values[-1], edges, edges, rho).l1)
    assert errors[1] < 0.75 * errors[0]  # first order at a shock, with margin


@needs_jit
def test_spherical_blast_conserves_energy_and_mass_and_stays_positive(spherical):
    for n, ds in spherical.items():
        d = sedov_spherical.OUTER / n
        mass = sedov_spherical.RHO0 * np.pi * sedov_spherical.OUTER**3  # π R² H, H = R
        ambient = COLD_MASS_ENERGY * (mass - sedov_spherical.RHO0 * np.pi * d**3)
        energy = 0.5 * sedov_spherical.ENERGY + ambient
        assert ds.total_energy.values[-1] == pytest.approx(energy, rel=1e-10)
        assert ds.total_mass.values[-1] == pytest.approx(mass, rel=1e-12)
        assert ds.density.values.min() > 0.0
        assert ds.pressure.values.min() > 0.0


@pytest.mark.slow
@needs_jit
def test_spherical_shock_radius_on_a_finer_grid():
    """160 × 160: within 3% on every ray, and the rays agree more closely than at 80."""
    ds = run(scene_from_document(sedov_spherical.document(160)))
    radii = shock_radii(ds)
    for ray, value in radii.items():
        assert value == pytest.approx(1.0, rel=0.03), ray
    assert max(radii.values()) - min(radii.values()) <= 0.03


@needs_jit
def test_cylindrical_shock_within_one_and_a_half_cells_at_every_resolution():
    """With the uniaxial viscosity the line blast's shock sits where the planar one does
    (the scalar q had it two cells ahead at every resolution); 2% of R at 240 cells."""
    exact = sedov_cylindrical.exact_solution()
    radius = exact.shock_radius(sedov_cylindrical.end_time())
    for nr in (60, 120, 240):
        ds = run(scene_from_document(sedov_cylindrical.document(nr)))
        rho, r = ds.density.values[-1, 0], ds.r.values
        front = _front(rho, r)
        assert abs(front - radius) <= 1.5 * sedov_cylindrical.OUTER / nr, nr
        if nr == 240:
            assert front == pytest.approx(radius, rel=0.02)
        dr = sedov_cylindrical.OUTER / nr  # also the slab's thickness
        ambient = sedov_cylindrical.COLD * sedov_cylindrical.RHO0 * np.pi * (
            sedov_cylindrical.OUTER**2 - dr**2) * dr
        energy = sedov_cylindrical.ENERGY * dr + ambient
        assert ds.total_energy.values[-1] == pytest.approx(energy, rel=1e-10)


@pytest.mark.parametrize("module, name", [(sedov_spherical, "sedov_spherical"),
                                          (sedov_cylindrical, "sedov_cylindrical")])
def test_builtin_sedov_scenes_are_the_generated_documents(module, name, assert_close_tree):
    """The stored TOML is the module's document to round-off (written on another CPU)."""
    assert_close_tree(load_scene(name), scene_from_document(module.document()))
