"""Nodal data of the biquintic F(ρ, T) interpolant (`tabulated`) from tabulated P and E.

A Sesame 301 table gives P(ρ_i, T_j) and E(ρ_i, T_j). With G = P/ρ² = ∂F/∂ρ|_T and the
identity ∂(F/T)/∂T|_ρ = −E/T², the free energy is fixed up to the entropy constant (a term
−S0 T, which changes neither P nor E; we start from F(ρ_0, T_0) = 0 and then choose S0 so
that the mean entropy over the nodes is zero, which keeps E = F − T F_T free of cancellation):

    F(ρ, T_0) = ∫_{ρ_0}^{ρ} G(ρ', T_0) dρ',    F(ρ, T) = T [F(ρ, T_0)/T_0 − ∫_{T_0}^{T} E/T'² dT'],

and the nine nodal values of the interpolant follow from the data and their derivatives:

    F,  F_T = (F − E)/T,  F_TT = −E_T/T,  F_ρ = G,  F_ρT = G_T,  F_ρTT = G_TT,
    F_ρρ = G_ρ,  F_ρρT = G_ρT,  F_ρρTT = G_ρTT.

Derivatives and the interval integrals come from the degree-6 polynomial through 7
consecutive nodes (fewer on a shorter grid), on non-uniform grids too: derivative errors
O(h⁶) (first) and O(h⁵) (second), integrals O(h⁸) per interval; ∫E/T² dT is a product
quadrature (the polynomial of E times 1/T², integrated exactly), so an E linear in T — the
Mie–Grüneisen and gas models — gives F(T) exactly on any T grid. Of the 7-node stencils that
contain the node (or interval) the one with the smallest 6th divided difference (summed over
the other direction) is used — the ENO choice (Harten et al. 1987, J. Comput. Phys. 71, 231),
so that a kink of the data at a node (the Mie–Grüneisen reference curve's d²P/dρ² jumps at
ρ0) stays out of the stencils of its neighbours — provided each side of the kink has at least
7 nodes (with fewer, every stencil crosses it: 16 nodes over [2.2, 4.6] g/cm³ gave a 1 %
pressure error in tension). The stencil choice is made once, when the table is built; the
interpolant itself has no switches.

If the data are exactly thermodynamically consistent (a table written from an analytic model)
the nodal values are those of the model's F to the accuracy above; for a real table, whose P and
E are consistent only to its own accuracy, F is the fit that matches E everywhere and P on the
first isotherm, and the F it implies differs from the file's P by the file's inconsistency
(`consistency`, `TabulatedEos.consistency`, measures it through the Maxwell relation).
"""

from __future__ import annotations

import numpy as np

STENCIL = 7  # nodes per stencil (degree 6)


def _stencil_starts(n: int, k: int, first: int, last: int) -> np.ndarray:
    """Candidate first indices of k-node stencils containing nodes first..last of n."""
    lo = max(0, last - k + 1)
    hi = min(first, n - k)
    return np.arange(lo, hi + 1)


def _divided_difference_weights(xs: np.ndarray) -> np.ndarray:
    """w with Σ w_k y_k = the (k−1)-th divided difference of y on the nodes xs."""
    diff = xs[:, None] - xs[None, :]
    np.fill_diagonal(diff, 1.0)
    return 1.0 / diff.prod(axis=1)


def _choose(x: np.ndarray, y: np.ndarray, first: int, last: int) -> np.ndarray:
    """Indices of the ENO stencil for nodes first..last: y has shape (n, m)."""
    n = x.size
    k = min(STENCIL, n)
    best, best_start = np.inf, 0
    for start in _stencil_starts(n, k, first, last):
        idx = np.arange(start, start + k)
        w = _divided_difference_weights(x[idx])
        measure = float(np.abs(w @ y[idx]).sum())
        if measure < best:
            best, best_start = measure, start
    return np.arange(best_start, best_start + k)


def _weights(xs: np.ndarray, x0: float, scale: float, rhs: np.ndarray) -> np.ndarray:
    """Weights w with Σ w_k q(xs_k) = L(q) for every polynomial q of degree < len(xs), given
    the functional L on the scaled monomials ((x − x0)/scale)^n as `rhs`."""
    z = (xs - x0) / scale
    vander = z[None, :] ** np.arange(xs.size)[:, None]
    return np.linalg.solve(vander, rhs)


def derivative(x: np.ndarray, y: np.ndarray, order: int) -> np.ndarray:
    """d^order y/dx^order at every node, y of shape (n, m) (derivative along axis 0)."""
    n = x.size
    out = np.empty_like(y)
    k = min(STENCIL, n)
    for i in range(n):
        idx = _choose(x, y, i, i)
        h = float(x[idx[-1]] - x[idx[0]]) / (k - 1)
        rhs = np.zeros(k)
        if order < k:
            rhs[order] = float(np.prod(np.arange(1, order + 1))) / h**order
        out[i] = _weights(x[idx], float(x[i]), h, rhs) @ y[idx]
    return out


_GAUSS = np.polynomial.legendre.leggauss(16)


def cumulative_integral(x: np.ndarray, y: np.ndarray, weight=None) -> np.ndarray:
    """∫_{x_0}^{x_i} w(x) y dx at every node, y of shape (n, m): product quadrature, the
    stencil polynomial of y times the weight function w (default 1) integrated by 16-point
    Gauss–Legendre on each interval (exact for y of degree ≤ 6 and w = 1/x²)."""
    n = x.size
    out = np.zeros_like(y)
    k = min(STENCIL, n)
    nodes, gw = _GAUSS
    for i in range(n - 1):
        idx = _choose(x, y, i, i + 1)
        h = float(x[i + 1] - x[i])
        z = 0.5 * (nodes + 1.0)
        w = 0.5 * h * gw * (1.0 if weight is None else weight(x[i] + h * z))
        rhs = (z[None, :] ** np.arange(k)[:, None]) @ w
        out[i + 1] = out[i] + _weights(x[idx], float(x[i]), h, rhs) @ y[idx]
    return out


def node_data(rho: np.ndarray, t: np.ndarray, p: np.ndarray, e: np.ndarray) -> np.ndarray:
    """(NT, NR, 9) nodal values [F, F_T, F_TT, F_ρ, F_ρT, F_ρTT, F_ρρ, F_ρρT, F_ρρTT] from
    P (dyne/cm²) and E (erg/g) of shape (NT, NR) on ρ (g/cm³) and T (eV) grids."""
    g = p / rho[None, :] ** 2
    g_t = derivative(t, g, 1)
    g_tt = derivative(t, g, 2)
    e_t = derivative(t, e, 1)
    along_rho = [derivative(rho, q.T, 1).T for q in (g, g_t, g_tt)]
    f0 = cumulative_integral(rho, g[0][:, None])[:, 0]
    f = t[:, None] * (f0[None, :] / t[0] - cumulative_integral(t, e, lambda x: x**-2.0))
    f_t = (f - e) / t[:, None]
    # the entropy constant: F → F − S0 T with S0 the mean entropy, so that E = F − T F_T
    # does not cancel large terms (round-off of E and of the inverted T)
    s0 = -float(f_t.mean())
    f = f + s0 * t[:, None]
    f_t = f_t + s0
    f_tt = -e_t / t[:, None]
    return np.stack([f, f_t, f_tt, g, g_t, g_tt, *along_rho], axis=-1)


def consistency(rho: np.ndarray, t: np.ndarray, p: np.ndarray, e: np.ndarray) -> float:
    """max |ρ² ∂E/∂ρ|_T − (P − T ∂P/∂T|_ρ)| / max |P| over the nodes: the Maxwell relation
    that a P and an E derived from one F satisfy, with the derivatives of the data (7-node
    stencils). Zero to the differentiation error for consistent data, the size of the data's
    own inconsistency otherwise."""
    e_rho = derivative(rho, e.T, 1).T
    p_t = derivative(t, p, 1)
    lhs = rho[None, :] ** 2 * e_rho
    return float(np.abs(lhs - (p - t[:, None] * p_t)).max() / np.abs(p).max())
