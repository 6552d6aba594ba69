"""Youngs' PLIC interface reconstruction on the unit square of a cell.

Each phase p of a mixed cell (a material, or the void) is the half-plane {a x + b y ≤ d} of the
cell mapped to the unit square (x along r, y along z), with the normal (a, b) = −∇f_p / |∇f_p|₁
from Youngs' 3×3 stencil of the phase's volume fraction f_p (D. L. Youngs, "Time-dependent
multi-material flow with large fluid distortion", in Numerical Methods for Fluid Dynamics,
Morton & Baines eds., Academic Press 1982), and d placed analytically so that the half-plane
covers exactly f_p of the square (Scardovelli & Zaleski, J. Comput. Phys. 164, 228 (2000)).
A remap sweep then asks how much of each phase lies in the slab its face sweeps
(`slab_fraction`). The reconstruction works in the unit square, i.e. in planar measure: in a
cylindrical cell the slab of an r-face holds a slightly different share of the r-weighted
volume. That affects only how sharp an interface normal to r stays, never conservation (the
fluxes are normalised to the face's volume flux, `mixed_remap`).

A phase with zero gradient in a mixed cell (no neighbour tells where it is) gets a = b = 0 and
is fluxed in proportion to its fraction (SLIC-like uniform mixing); so are pure and empty cells.

Every rule here is continuous in the fractions: a gradient |∇f|₁ below `GRAD_FULL`
(round-off, or a trace in the neighbours; `VOID_GRAD_FULL` for the void, whose diffuse
distributions in spall zones are no interface) blends the PLIC share with the uniform one in
proportion to |∇f|₁ / `GRAD_FULL` — the blend weight is stored as |a| + |b| ≤ 1; the snap of a
nearly grid-aligned normal is a dead zone (|a| ≤ `NORMAL_EPS` → 0, shifted above it); and the
slab area is computed in factored form.
"""

import math

from numba import njit, prange

from hydro.solver.threads import row_kernel

#: A normal component below this (of |a| + |b| = 1) is set to zero: the interface is then
#: exactly aligned with the grid and the slab areas use the exact linear branch. Above it the
#: component is shifted down by it (`_dead_zone`), so the normal is continuous in the gradient.
NORMAL_EPS = 1.0e-9
#: Youngs gradient |∇f|₁ (index units: 4 × the fraction difference across the 3-cell stencil,
#: so a sharp grid-aligned 0→1 interface gives 4) from which a material's PLIC line counts
#: fully; below it the share blends linearly toward the uniform one (f).
GRAD_FULL = 1.0e-3
#: The same for the void, whose line counts fully only from a quarter of a sharp interface's
#: gradient: void scattered through a spall zone (1-40 % per cell, varying from cell to cell)
#: is no interface, and there the normal's direction, a ratio of small differences, made the
#: shares O(1)-sensitive to the fractions' last bits (docs/solver.md "Continuity"). Where the
#: void meets a material along an interface its gradient is the material's, ≥ 1.
VOID_GRAD_FULL = 1.0
#: Fractions within this of 0 or 1 count as empty or full in the reconstruction.
FRAC_EPS = 1.0e-12
#: `classify` codes besides a material index: a cell of void only, a mixed cell.
ALL_VOID = -1
MIXED = -2


@njit(cache=True, error_model="numpy")
def _corner_area(alpha, a, b, c1, c2):
    """Area of {a u + b v ≤ alpha} in [0, c1] × [0, c2] for a, b ≥ 0 (not both zero).

    Factored so that a small a (or b) loses no digits: where the line leaves through the far
    side u = c1, α² − (α − a c1)² = a c1 (2α − a c1), so the area is c1 (2α − a c1)/(2b) less
    the corner beyond v = c2; the plain α²/(2ab) only for the corner triangle."""
    if alpha <= 0.0:
        return 0.0
    if alpha >= a * c1 + b * c2:
        return c1 * c2
    if a == 0.0:
        return c1 * min(alpha / b, c2)
    if b == 0.0:
        return c2 * min(alpha / a, c1)
    ea = alpha - a * c1
    eb = alpha - b * c2
    if ea > 0.0:
        t = c1 * (2.0 * alpha - a * c1) / (2.0 * b)
        if eb > 0.0:
            t -= eb * eb / (2.0 * a * b)
    elif eb > 0.0:
        t = c2 * (2.0 * alpha - b * c2) / (2.0 * a)
    else:
        t = alpha * alpha / (2.0 * a * b)
    return min(max(t, 0.0), c1 * c2)


@njit(cache=True, error_model="numpy")
def area_below(a, b, d, x0, x1, y0, y1):
    """Area of {a x + b y ≤ d} ∩ [x0, x1] × [y0, y1] (a, b not both zero)."""
    # mirror negative components so both are ≥ 0, then shift to the rectangle's corner
    xlo = -x1 if a < 0.0 else x0
    ylo = -y1 if b < 0.0 else y0
    aa, bb = abs(a), abs(b)
    return _corner_area(d - aa * xlo - bb * ylo, aa, bb, x1 - x0, y1 - y0)


@njit(cache=True, error_model="numpy")
def line_constant(a, b, f):
    """d such that {a x + b y ≤ d} covers the fraction f ∈ (0, 1) of the unit square (|a|+|b|=1).

    Closed-form inverse of the piecewise-quadratic area (Scardovelli & Zaleski 2000).
    """
    m1, m2 = min(abs(a), abs(b)), max(abs(a), abs(b))
    corner = 0.5 * m1 / m2
    if f <= corner:
        alpha = math.sqrt(2.0 * m1 * m2 * f)
    elif f <= 1.0 - corner:
        alpha = f * m2 + 0.5 * m1
    else:
        alpha = m1 + m2 - math.sqrt(2.0 * m1 * m2 * (1.0 - f))
    return alpha + min(a, 0.0) + min(b, 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def _youngs(f, k, j):
    """Youngs' gradient (df/dx, df/dy) of fraction array f at cell (k, j), in index units."""
    gx = ((f[k - 1, j + 1] + 2.0 * f[k, j + 1] + f[k + 1, j + 1])
          - (f[k - 1, j - 1] + 2.0 * f[k, j - 1] + f[k + 1, j - 1]))
    gy = ((f[k + 1, j - 1] + 2.0 * f[k + 1, j] + f[k + 1, j + 1])
          - (f[k - 1, j - 1] + 2.0 * f[k - 1, j] + f[k - 1, j + 1]))
    return gx, gy


@njit(cache=True, error_model="numpy", inline="always")
def _dead_zone(x):
    """x (|x| ≤ 1) with |x| ≤ `NORMAL_EPS` mapped to 0 and the rest shifted continuously."""
    return math.copysign(max(abs(x) - NORMAL_EPS, 0.0) / (1.0 - NORMAL_EPS), x)


@njit(cache=True, error_model="numpy", inline="always")
def phase_line(f, k, j, full):
    """(a, b, d) of the phase with fraction array `f` in cell (k, j) (`reconstruct`; `full`
    the gradient from which its line counts fully): zeros for an absent or full phase or one
    without a gradient."""
    a = 0.0
    b = 0.0
    d = 0.0
    fc = f[k, j]
    if FRAC_EPS < fc < 1.0 - FRAC_EPS:
        gx, gy = _youngs(f, k, j)
        norm = abs(gx) + abs(gy)
        if norm > 0.0:
            a = _dead_zone(-gx / norm)
            b = _dead_zone(-gy / norm)
            unit = abs(a) + abs(b)
            a, b = a / unit, b / unit
            d = line_constant(a, b, fc)
            weight = min(norm / full, 1.0)  # blend toward uniform (module doc)
            a, b = weight * a, weight * b
    return a, b, d


@row_kernel
def reconstruct(frac, nphase, owner, line_a, line_b, line_d):
    """Interface line (a, b, d) of every phase in the mixed cells (`owner` = `MIXED`, from
    `classify`) of all but the outermost ghost layer; other cells are left alone (their lines
    are never read).

    `frac` (nphase, ncz, ncr) volume fractions; a phase that is absent, full or without a
    gradient in a mixed cell gets a = b = 0 (d unused). (a, b) is the unit normal scaled by the
    blend weight min(|∇f|₁/`GRAD_FULL`, 1) (`VOID_GRAD_FULL` for the void, the last phase;
    module doc); d is the unit normal's line constant.
    The ghost ring next to the interior is included: boundary faces take their donor there.
    """
    ncz, ncr = frac.shape[1], frac.shape[2]
    void = nphase - 1
    for k in prange(1, ncz - 1):
        for j in range(1, ncr - 1):
            if owner[k, j] != MIXED:
                continue
            for p in range(nphase):
                full = VOID_GRAD_FULL if p == void else GRAD_FULL
                a, b, d = phase_line(frac[p], k, j, full)
                line_a[p, k, j] = a
                line_b[p, k, j] = b
                line_d[p, k, j] = d


@njit(cache=True, error_model="numpy")
def slab_fraction(f, a, b, d, x0, x1, y0, y1):
    """Share of the slab [x0, x1] × [y0, y1] of the unit square that the phase fills.

    Pure and empty cells give 1 and 0; a phase without a normal (a = b = 0) gives f; a normal
    of weight w = |a| + |b| < 1 gives w × the PLIC share + (1 − w) f (`reconstruct`).
    """
    if f <= FRAC_EPS:
        return 0.0
    if f >= 1.0 - FRAC_EPS:
        return 1.0
    weight = abs(a) + abs(b)
    if weight == 0.0:
        return f
    size = (x1 - x0) * (y1 - y0)
    share = area_below(a / weight, b / weight, d, x0, x1, y0, y1) / size
    return weight * share + (1.0 - weight) * f


@row_kernel
def classify(frac, n, owner):
    """owner[k, j] = m where material m fills the cell (f_m ≥ 1 − FRAC_EPS), `ALL_VOID`
    where the void does, `MIXED` elsewhere; every cell, ghosts included. Pure cells take the
    single-material fast paths of the mixed kernels."""
    lim = 1.0 - FRAC_EPS
    for k in prange(owner.shape[0]):
        for j in range(owner.shape[1]):
            code = MIXED
            if frac[n, k, j] >= lim:
                code = ALL_VOID
            for m in range(n):
                if frac[m, k, j] >= lim:
                    code = m
            owner[k, j] = code
