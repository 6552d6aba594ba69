"""PLIC geometry of the multi-material remap against exact polygon areas and its invariants.

`area_below` is checked against a NumPy Sutherland–Hodgman clip of the rectangle by the
half-plane (shoelace area); `line_constant` must invert it on the unit square; Youngs' normal of
a grid-aligned interface must be exactly grid-aligned; the consistent shares of a swept slab
must sum to one without any phase leaving more than it holds.
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro.solver.remap.interface import (
    area_below,
    classify,
    line_constant,
    reconstruct,
    slab_fraction,
)
from hydro.solver.remap.mixed_remap import _shares


def _clip_area(a: float, b: float, d: float, x0: float, x1: float, y0: float, y1: float):
    """Area of {a x + b y ≤ d} ∩ rectangle by clipping its polygon (reference)."""
    poly = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    out = []
    for i, p in enumerate(poly):
        q = poly[(i + 1) % len(poly)]
        fp, fq = a * p[0] + b * p[1] - d, a * q[0] + b * q[1] - d
        if fp <= 0.0:
            out.append(p)
        if fp * fq < 0.0:
            t = fp / (fp - fq)
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    if len(out) < 3:
        return 0.0
    xs, ys = np.array(out).T
    return 0.5 * abs(np.dot(xs, np.roll(ys, -1)) - np.dot(ys, np.roll(xs, -1)))


def test_area_below_equals_the_clipped_polygon_area():
    rng = np.random.default_rng(3)
    for _ in range(400):
        a, b = rng.normal(size=2)
        if rng.random() < 0.2:  # grid-aligned lines too
            a = 0.0
        norm = abs(a) + abs(b)
        a, b = a / norm, b / norm
        x0, y0 = rng.random(2) * 0.5
        x1, y1 = x0 + rng.random() * 0.5 + 1e-3, y0 + rng.random() * 0.5 + 1e-3
        d = rng.uniform(-1.2, 1.2)
        assert area_below(a, b, d, x0, x1, y0, y1) == pytest.approx(
            _clip_area(a, b, d, x0, x1, y0, y1), abs=1e-13)


@pytest.mark.parametrize("a, b", [(0.3, 0.7), (-0.6, 0.4), (0.0, 1.0), (-1.0, 0.0), (0.5, -0.5)])
def test_line_constant_inverts_the_unit_square_area(a, b):
    for f in (1e-9, 0.01, 0.2, 0.5, 0.77, 0.999, 1.0 - 1e-9):
        d = line_constant(a, b, f)
        assert area_below(a, b, d, 0.0, 1.0, 0.0, 1.0) == pytest.approx(f, abs=1e-14)


def test_youngs_normal_of_a_flat_interface_is_grid_aligned_and_slabs_are_exact():
    # material below a horizontal line at height 0.3 of the middle row of cells
    frac = np.zeros((2, 5, 5))
    frac[0, :2] = 1.0
    frac[0, 2] = 0.3
    frac[1] = 1.0 - frac[0]
    la, lb, ld = (np.zeros_like(frac) for _ in range(3))
    owner = np.zeros((5, 5), dtype=np.int64)
    classify(frac, 1, owner)
    reconstruct(frac, 2, owner, la, lb, ld)
    assert (la[0, 2, 2], lb[0, 2, 2]) == (0.0, 1.0)  # {y ≤ d}: the material is below
    assert ld[0, 2, 2] == pytest.approx(0.3, abs=1e-15)
    # a slab at the top face (y ∈ [0.8, 1]) holds none of it; at the bottom, y ∈ [0, 0.2], all
    assert slab_fraction(0.3, la[0, 2, 2], lb[0, 2, 2], ld[0, 2, 2], 0, 1, 0.8, 1.0) == 0.0
    assert slab_fraction(0.3, la[0, 2, 2], lb[0, 2, 2], ld[0, 2, 2], 0, 1, 0.0, 0.2) == 1.0
    # and a slab at a side face (the interface is parallel to it) holds its fraction
    assert slab_fraction(0.3, la[0, 2, 2], lb[0, 2, 2], ld[0, 2, 2], 0.9, 1.0, 0, 1) == \
        pytest.approx(0.3, abs=1e-15)


def test_shares_sum_to_one_and_never_exceed_what_a_phase_holds():
    rng = np.random.default_rng(11)
    nphase = 4  # three materials and the void
    frac = rng.dirichlet(np.ones(nphase), size=(6, 6)).transpose(2, 0, 1).copy()
    frac[:, 0, :] = 0.0
    frac[0, 0, :] = 1.0  # a pure row, so the stencils see gradients of every kind
    la, lb, ld = (np.zeros_like(frac) for _ in range(3))
    owner = np.zeros((6, 6), dtype=np.int64)
    classify(frac, nphase - 1, owner)
    reconstruct(frac, nphase, owner, la, lb, ld)
    phi = np.empty(nphase)
    for k in range(1, 5):
        for j in range(1, 5):
            for sigma in (1e-6, 0.1, 0.45, 0.9):
                for x0, x1, y0, y1 in ((1 - sigma, 1, 0, 1), (0, sigma, 0, 1),
                                       (0, 1, 1 - sigma, 1), (0, 1, 0, sigma)):
                    _shares(frac, la, lb, ld, nphase, k, j, x0, x1, y0, y1, sigma, phi)
                    assert phi.sum() == pytest.approx(1.0, abs=1e-13)
                    assert np.all(phi >= 0.0)
                    assert np.all(sigma * phi <= frac[:, k, j] + 1e-13)


def test_classify_names_pure_void_and_mixed_cells():
    frac = np.zeros((3, 1, 4))
    frac[0, 0, 0] = 1.0
    frac[1, 0, 1] = 1.0 - 1e-14
    frac[2, 0, 1] = 1e-14
    frac[2, 0, 2] = 1.0
    frac[0, 0, 3], frac[1, 0, 3] = 0.5, 0.5
    owner = np.zeros((1, 4), dtype=np.int64)
    classify(frac, 2, owner)
    assert owner.tolist() == [[0, 1, -1, -2]]
