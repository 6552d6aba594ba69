"""Classical baseline: radiograph → density by a regularised inverse of the exact Abel matrix.

Two linear steps, no learning.

1. Attenuation → areal density. Beer–Lambert with a flat (open beam) and a dark image,

       t = (T − dark) / (flat − dark),    ρ_A = −ln t / ξ    (g/cm², ξ in cm²/g),

   inverts `radiography.attenuation.transmission` exactly for one material. For several,
   −ln t = Σ_i ξ_i ρ_A,i: a `known` attenuation (the −ln t of materials whose areal density is
   known, Σ_j ξ_j ρ_A,j over them) is subtracted first, and ξ is that of the material sought.

2. Areal density → density. The detector rows are the exact projection b = A ρ of the
   piecewise-constant annuli (`radiography.abel.chord_matrix_pixel`, A of shape
   (columns, nr), cm). Per frame, with ρ of shape (nz, nr), Tikhonov regularisation

       ρ̂ = argmin ‖A ρ − b‖² + λ_r ‖D_r ρ‖² + λ_z ‖D_z ρ‖²

   (D forward differences of neighbouring cells in r and z, Neumann ends; λ in cm² since A is
   in cm and the differences in g/cm³). The normal equations
   (AᵀA ⊗ I + λ_r D_rᵀD_r ⊗ I + λ_z I ⊗ D_zᵀD_z) ρ = Aᵀ b decouple in z: the DCT-II
   diagonalises D_zᵀD_z with eigenvalues μ_k = 4 sin²(π k / (2 nz)), so each z frequency k
   is one dense nr × nr solve (AᵀA + λ_r D_rᵀD_r + λ_z μ_k I) ρ̂_k = (Aᵀ b)̂_k — direct and
   exact. At λ = 0 it is the least-squares inverse of A (full column rank): the exact
   inverse of the forward model.

`choose_weight` picks λ on validation cases by the smallest RMSE against their true density.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.fft

from radiography import abel
from radiography.errors import RadiographyInputError


def areal_density(
    transmission: np.ndarray,
    xi: float,
    flat: float | np.ndarray = 1.0,
    dark: float | np.ndarray = 0.0,
    known: float | np.ndarray = 0.0,
    floor: float | None = None,
) -> np.ndarray:
    """Areal density ρ_A = (−ln((T − dark)/(flat − dark)) − known) / ξ in g/cm².

    transmission T, flat and dark broadcast together (same units, e.g. I0); ξ in cm²/g (> 0);
    `known` the dimensionless attenuation Σ_j ξ_j ρ_A,j of other materials to subtract.
    Non-positive normalised transmission raises `RadiographyInputError` naming the value,
    unless `floor` (> 0) is given: then t is clipped to ≥ floor first (noisy frames, where
    Poisson noise can push a pixel below zero).
    """
    if not np.isfinite(xi) or xi <= 0.0:
        raise RadiographyInputError(f"mass attenuation xi must be finite and > 0 cm²/g, got {xi}")
    t = (np.asarray(transmission, np.float64) - dark) / (np.asarray(flat, np.float64) - dark)
    if floor is not None:
        if not floor > 0.0:
            raise RadiographyInputError(f"floor must be > 0, got {floor}")
        t = np.maximum(t, floor)
    bad = ~(t > 0.0) | ~np.isfinite(t)
    if np.any(bad):
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise RadiographyInputError(
            f"normalised transmission (T − dark)/(flat − dark) must be finite and > 0; "
            f"got {float(t[index])!r} at index {index} ({int(bad.sum())} such pixels)"
        )
    return (-np.log(t) - known) / xi


def _differences(n: int) -> np.ndarray:
    """Forward differences (n − 1, n): (D ρ)_j = ρ_{j+1} − ρ_j."""
    return np.eye(n, k=1)[:-1] - np.eye(n)[:-1]


@dataclass(frozen=True)
class TikhonovAbel:
    """Tikhonov-regularised inverse of the exact pixel-averaged Abel matrix on one grid.

    r_edges: radial cell edges (cm), first on the axis; x_edges: detector column edges (cm).
    `invert(areal, weight, weight_z)` maps areal density (..., nz, columns) g/cm² to density
    (..., nz, nr) g/cm³; `weight_z=None` takes the radial weight.
    """

    r_edges: np.ndarray
    x_edges: np.ndarray
    matrix: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        r_edges = np.asarray(self.r_edges, np.float64)
        x_edges = np.asarray(self.x_edges, np.float64)
        for name, e in (("r_edges", r_edges), ("x_edges", x_edges)):
            if e.ndim != 1 or e.size < 2 or np.any(np.diff(e) <= 0.0):
                raise RadiographyInputError(
                    f"{name} must be 1-D, ascending, with at least 2 edges; got shape {e.shape}"
                )
        object.__setattr__(self, "r_edges", r_edges)
        object.__setattr__(self, "x_edges", x_edges)
        object.__setattr__(self, "matrix", abel.chord_matrix_pixel(r_edges, x_edges))

    @property
    def nr(self) -> int:
        return self.r_edges.size - 1

    @property
    def ncolumns(self) -> int:
        return self.x_edges.size - 1

    def invert(
        self, areal: np.ndarray, weight: float, weight_z: float | None = None
    ) -> np.ndarray:
        """Density (..., nz, nr) g/cm³ from areal density (..., nz, columns) g/cm²."""
        b = np.asarray(areal, np.float64)
        if b.ndim < 2 or b.shape[-1] != self.ncolumns:
            raise RadiographyInputError(
                f"areal density must have shape (..., nz, {self.ncolumns}) for this grid, "
                f"got {b.shape}"
            )
        lam_z = weight if weight_z is None else weight_z
        for name, lam in (("weight", weight), ("weight_z", lam_z)):
            if not np.isfinite(lam) or lam < 0.0:
                raise RadiographyInputError(f"{name} must be finite and ≥ 0 cm², got {lam}")
        nz = b.shape[-2]
        a = self.matrix
        d_r = _differences(self.nr)
        base = a.T @ a + weight * (d_r.T @ d_r)
        mu = 4.0 * np.sin(np.pi * np.arange(nz) / (2 * nz)) ** 2
        system = base[None] + (lam_z * mu)[:, None, None] * np.eye(self.nr)[None]
        rhs = scipy.fft.dct(b @ a, type=2, axis=-2, norm="ortho")
        # Batched solve over z frequencies: move frequency to the front, frames behind.
        rhs_k = np.moveaxis(rhs, -2, 0).reshape(nz, -1, self.nr).transpose(0, 2, 1)
        sol = np.linalg.solve(system, rhs_k).transpose(0, 2, 1)
        sol = np.moveaxis(sol.reshape(nz, *b.shape[:-2], self.nr), 0, -2)
        return scipy.fft.idct(sol, type=2, axis=-2, norm="ortho")


def rmse(pred: np.ndarray, true: np.ndarray) -> float:
    """Root mean square of pred − true over all cells (g/cm³)."""
    return float(np.sqrt(np.mean((np.asarray(pred) - np.asarray(true)) ** 2)))


def choose_weight(
    inverse: TikhonovAbel | Any,
    cases: Iterable[tuple[np.ndarray, np.ndarray]],
    weights: Sequence[float],
    mask: np.ndarray | None = None,
) -> tuple[float, np.ndarray]:
    """The weight of `weights` with the smallest validation RMSE: λ (cm², λ_r = λ_z) for a
    `TikhonovAbel`, α (g/cm) for a `radiography.tv.TVAbel` (anything with `nr` and
    `invert(areal, weight)`).

    cases: (areal density (nz, columns) g/cm², true density (nz, nr) g/cm³) pairs of the
    validation split. The RMSE of a weight pools the squared errors of every cell of every
    case, or of the cells where `mask` (nz, nr) is true (e.g. a region of interest).
    Returns (best weight, RMSE per weight in the order given); ties go to the first.
    """
    weights = [float(w) for w in weights]
    if not weights:
        raise RadiographyInputError("weights: the grid of regularisation weights is empty")
    pairs = list(cases)
    if not pairs:
        raise RadiographyInputError("cases: no validation cases to choose the weight on")
    areal = np.stack([np.asarray(p[0], np.float64) for p in pairs])
    truth = np.stack([np.asarray(p[1], np.float64) for p in pairs])
    if truth.shape[:-1] != areal.shape[:-1] or truth.shape[-1] != inverse.nr:
        raise RadiographyInputError(
            f"cases: true density must have shape (nz, {inverse.nr}) matching the areal "
            f"density's (nz, columns); got {truth.shape[1:]} and {areal.shape[1:]}"
        )
    keep = np.ones(truth.shape[1:], bool) if mask is None else np.asarray(mask, bool)
    if keep.shape != truth.shape[1:] or not keep.any():
        raise RadiographyInputError(
            f"mask must be a boolean (nz, nr) = {truth.shape[1:]} array with a true cell, "
            f"got shape {keep.shape}"
        )
    errors = np.array([rmse(inverse.invert(areal, w)[:, keep], truth[:, keep])
                       for w in weights])
    return weights[int(np.argmin(errors))], errors
