"""Initial state: the scene's regions painted exactly onto the cells (later regions win).

Each cell is cut along every region edge inside it; each piece belongs to the last region that
covers it, so the covered volume fraction of each region is exact (r-weighted in cylindrical
geometry). A single-material cell cut by regions of different states gets the conservative
mixture: mass, momentum and internal energy are summed over its pieces. Node velocities are the
mass-weighted mean of the cell velocities around the node.
"""

from __future__ import annotations

import numpy as np

from hydro.scene import Region, Scene
from hydro.solver.errors import UnsupportedSceneError

#: Uncovered volume fraction above this is void.
VOID_TOLERANCE = 1.0e-12


def _pieces(lo: float, hi: float, n: int, edges: list[float], cylindrical: bool):
    """Sub-intervals of the n cells of [lo, hi] cut at `edges`: centres, measures, cell index."""
    grid = np.linspace(lo, hi, n + 1)
    inner = [e for e in edges if lo < e < hi]
    points = np.unique(np.concatenate([grid, np.asarray(inner, dtype=float)]))
    a, b = points[:-1], points[1:]
    measure = 0.5 * (b * b - a * a) if cylindrical else b - a
    cell = np.minimum(np.searchsorted(grid, 0.5 * (a + b), side="right") - 1, n - 1)
    return 0.5 * (a + b), measure, cell


def region_fractions(scene: Scene, allow_void: bool = False) -> np.ndarray:
    """Volume fraction of every cell owned by each region, shape (n_regions, nz, nr).

    Unless `allow_void`, raises `UnsupportedSceneError` if any cell is partly uncovered (void).
    """
    g = scene.grid
    cyl = g.geometry == "cylindrical"
    rc, rm, rcell = _pieces(g.r[0], g.r[1], g.nr, [x for q in scene.regions for x in q.r], cyl)
    zc, zm, zcell = _pieces(g.z[0], g.z[1], g.nz, [x for q in scene.regions for x in q.z], False)
    owner = np.full((zc.size, rc.size), -1)
    for index, region in enumerate(scene.regions):
        inside_r = (rc > region.r[0]) & (rc < region.r[1])
        inside_z = (zc > region.z[0]) & (zc < region.z[1])
        owner[np.ix_(inside_z, inside_r)] = index
    to_cell_r = np.zeros((g.nr, rc.size))
    to_cell_r[rcell, np.arange(rc.size)] = rm
    to_cell_z = np.zeros((g.nz, zc.size))
    to_cell_z[zcell, np.arange(zc.size)] = zm
    cell_measure = (to_cell_z.sum(axis=1)[:, None]) * (to_cell_r.sum(axis=1)[None, :])
    fractions = np.stack([
        to_cell_z @ (owner == i).astype(float) @ to_cell_r.T / cell_measure
        for i in range(len(scene.regions))
    ])
    void = 1.0 - fractions.sum(axis=0)
    if not allow_void and void.max() > VOID_TOLERANCE:
        k, j = np.unravel_index(np.argmax(void), void.shape)
        raise UnsupportedSceneError(
            "void (cells not covered by any region)",
            f"cell (z index {k}, r index {j}) is {void[k, j]:.3g} void; a single-material "
            "simulation cannot hold it",
        )
    return fractions


def region_state(scene: Scene, region: Region) -> tuple[float, float]:
    """(ρ g/cm³, E erg/g) of a region: its density (or the reference) and its thermal state."""
    material = scene.materials[region.material]
    rho = region.density if region.density is not None else material.reference_density
    if region.pressure is not None:
        e = float(material.eos.energy_from_pressure(rho, region.pressure))
    elif region.specific_energy is not None:
        e = region.specific_energy
    elif region.temperature is not None:
        e = float(material.eos.energy_from_temperature(rho, region.temperature))
    else:
        e = 0.0
    return float(rho), e


def cell_state(scene: Scene, fractions: np.ndarray) -> tuple[np.ndarray, ...]:
    """Interior (ρ, E, ρu_r, ρu_z) of every cell, shape (nz, nr) each, from region fractions."""
    shape = fractions.shape[1:]
    mass, energy, mom_r, mom_z = (np.zeros(shape) for _ in range(4))
    for f, region in zip(fractions, scene.regions, strict=True):
        rho, e = region_state(scene, region)
        mass += f * rho
        energy += f * rho * e
        mom_r += f * rho * region.velocity_r
        mom_z += f * rho * region.velocity_z
    return mass, energy / mass, mom_r, mom_z


def node_velocities(density: np.ndarray, mom_r: np.ndarray, mom_z: np.ndarray,
                    volume: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Node velocities (nz + 1, nr + 1) as the mass-weighted mean of the adjacent cells."""
    nz, nr = density.shape
    m = np.zeros((nz + 1, nr + 1))
    pr = np.zeros_like(m)
    pz = np.zeros_like(m)
    for dk in (0, 1):
        for dj in (0, 1):
            sl = (slice(dk, dk + nz), slice(dj, dj + nr))
            m[sl] += density * volume
            pr[sl] += mom_r * volume
            pz[sl] += mom_z * volume
    held = m > 0.0  # nodes with only void around them start at rest
    safe = np.where(held, m, 1.0)
    return np.where(held, pr / safe, 0.0), np.where(held, pz / safe, 0.0)


def material_state(scene: Scene, fractions: np.ndarray) -> tuple[np.ndarray, ...]:
    """Per material of the scene (in its order): interior volume fraction f_m, density ρ_m
    (g/cm³, the region densities mass-averaged; the reference density where absent) and
    specific energy E_m (erg/g), each (n, nz, nr); and the cell momenta ρu_r, ρu_z (nz, nr).

    Regions of the same material in one cell merge conservatively (mass and energy summed).
    """
    names = list(scene.material_names)
    n, shape = len(names), fractions.shape[1:]
    frac, mass, internal = (np.zeros((n, *shape)) for _ in range(3))
    mom_r, mom_z = np.zeros(shape), np.zeros(shape)
    for f, region in zip(fractions, scene.regions, strict=True):
        m = names.index(region.material)
        rho, e = region_state(scene, region)
        frac[m] += f
        mass[m] += f * rho
        internal[m] += f * rho * e
        mom_r += f * rho * region.velocity_r
        mom_z += f * rho * region.velocity_z
    present = frac > 0.0
    ref = np.array([reference_or_one(scene.materials[name]) for name in names])
    rho_m = np.where(present, mass / np.where(present, frac, 1.0), ref[:, None, None])
    ener_m = np.where(present, internal / np.where(present, mass, 1.0), 0.0)
    return frac, rho_m, ener_m, mom_r, mom_z


def reference_or_one(material) -> float:
    """Density (g/cm³) an absent material is held at: its reference density, 1 for a gas."""
    rho = material.reference_density
    return float(rho) if rho is not None else 1.0
