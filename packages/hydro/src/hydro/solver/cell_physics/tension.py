"""Tension cutoff (spall): a material cannot carry a pressure below its tension limit P_min.

Where a material's pressure has fallen below P_min at the end of a step, the material opens
into void: it is given back the density ρ* > ρ_m at which its pressure is P_min (same specific
energy E_m; a porous material's α goes back along its elastic branch to its value at P_min,
the reverse of the elastic stretch; P(ρ*, E, α) = P_min solved by a bracketed Newton
iteration), and the volume it gives up, (f_m − f_m ρ_m/ρ*) V, becomes void in the same cell.
Mass, energy and the cell's volume are unchanged, so conservation is exact; the void then
grows with the cell while it keeps expanding and closes first when it is compressed again
(`mixed_lagrange`), so a spall opens and can close again. Free surfaces and rarefactions
behind a flyer stay at P ≥ P_min instead of pulling with arbitrary tension.

A scene sets a material's limit with `tension_limit` in its table (`[materials.NAME]
tension_limit = -5.0e8`, dyne/cm² ≤ 0; `"none"`: no cutoff), carried on `Material.tension_limit`;
without it the material gets its default (`tension_limit`). Default limits
(`default_tension_limit`), dyne/cm²:

* a solid (Mie–Grüneisen, no porosity): P_min = −`SOLID_TENSION_FRACTION` K0, K0 = ρ0 cs²
  (1% of K0: −1.6e10 for the paper's 4130 steel, −7.5e9 for 2024 aluminium, the order of
  their measured spall strengths, 1–4 GPa and 1–1.5 GPa);
* a porous (P–α) material: P_min = −`POROUS_TENSION_FRACTION` Pe (−5.4e5 for the paper's
  aluminium): a pressed porous aggregate holds almost no tension;
* the gases: no cutoff (an ideal gas has P ≥ 0; a stiffened gas keeps its −p_inf floor).

Only the multi-material path applies it (it needs a void phase to open into); a scene of one
material filling the grid (`single.SingleMaterialSimulation`) has no cutoff unless its
material sets a finite `tension_limit`, which sends it to the multi-material path
(`build.needs_multi_material`).
"""

import math

import numpy as np
from numba import njit, prange

from hydro.materials import Material
from hydro.materials import eos as eos_point
from hydro.materials import porosity as pa
from hydro.materials.parameters import MieGruneisen
from hydro.solver.grid.layout import NG
from hydro.solver.threads import row_kernel

#: Default tension limit of a solid: this fraction of its reference bulk modulus ρ0 cs².
SOLID_TENSION_FRACTION = 0.01
#: Default tension limit of a porous material: this fraction of its elastic limit Pe.
POROUS_TENSION_FRACTION = 1.0e-3
_ITER = 80
#: Bracket width at which `cut_density` stops: round-off, so that where the iteration stops
#: cannot change the answer above round-off; Newton's own fixed point ends it sooner.
_REL_TOL = 4.0e-16


def default_tension_limit(material: Material) -> float:
    """The documented default P_min (dyne/cm², ≤ 0; −inf for no cutoff) of `material`."""
    if material.porosity is not None:
        return -POROUS_TENSION_FRACTION * float(material.porosity.pe)
    if isinstance(material.eos, MieGruneisen) or getattr(material.eos, "bulk_modulus", None):
        return -SOLID_TENSION_FRACTION * material.eos.rho0 * material.eos.cs ** 2
    return -math.inf


def tension_limit(material: Material) -> float:
    """P_min of `material` (dyne/cm², ≤ 0; −inf for no cutoff): its scene's `tension_limit`
    where given, else `default_tension_limit`."""
    if material.tension_limit is not None:
        return float(material.tension_limit)
    return default_tension_limit(material)


@njit(cache=True, error_model="numpy", inline="always")
def _excess(eos_id, ep, alpha, rho, e, p_min):
    """(P(ρ) − P_min, dP/dρ) at fixed E and α: P = P̄(αρ, E)/α, dP/dρ = ∂P̄/∂ρ_s."""
    p, dp, _ = eos_point.pressure_derivatives(eos_id, ep, alpha * rho, e)
    return p / alpha - p_min, dp


@njit(cache=True, error_model="numpy")
def cut_density(eos_id, ep, alpha, rho, e, p_min):
    """ρ* ≥ ρ (g/cm³) with P(ρ*, E, α) = P_min, for a state with P(ρ) < P_min."""
    lo, hi = rho, rho * 1.01
    g_hi, _ = _excess(eos_id, ep, alpha, hi, e, p_min)
    for _ in range(_ITER):
        if g_hi >= 0.0:
            break
        lo, hi = hi, hi * 1.05
        g_hi, _ = _excess(eos_id, ep, alpha, hi, e, p_min)
    x = hi
    for _ in range(_ITER):
        g, dg = _excess(eos_id, ep, alpha, x, e, p_min)
        if g >= 0.0:
            hi = x
        else:
            lo = x
        if g == 0.0 or hi - lo <= _REL_TOL * hi:
            break
        x_new = x - g / dg if dg > 0.0 else 0.5 * (lo + hi)
        if not (lo < x_new < hi):
            x_new = 0.5 * (lo + hi)
        if x_new == x:
            break
        x = x_new
    return hi


@row_kernel
def tension_cutoff(eos_id, ep, pp, porous, p_min, frac, frac_void, rho, ener, alpha, pressure,
                   soundspeed, nr, nz):
    """Open the cells where one material's P < P_min into void (module doc); returns how many.

    `frac`, `rho`, `ener`, `alpha`, `pressure`, `soundspeed` are the material's arrays (α is
    used only if `porous`), `frac_void` the void fraction; all updated in place."""
    count = 0
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            f = frac[k, j]
            if not (f > 0.0 and pressure[k, j] < p_min):
                continue
            a = 1.0
            if porous:
                # back along the elastic branch to P_min (`porosity.alpha_of_pressure`): α
                # at fixed value instead ratcheted up by the branch's elastic change each step
                # a cell stretched past P_min (1.073 → 1.17 behind a released compaction wave)
                a = pa.alpha_of_pressure(pp, p_min, alpha[k, j], pressure[k, j])
                alpha[k, j] = a
            r, e = rho[k, j], ener[k, j]
            r_new = cut_density(eos_id, ep, a, r, e, p_min)
            f_new = f * (r / r_new)
            frac_void[k, j] += f - f_new
            frac[k, j] = f_new
            rho[k, j] = r_new
            # P_min < 0: a porous state here is at α0 in tension, stiff as its solid (c = c̄,
            # `porous_update._state`), or on its elastic branch, as stiff as h(α) c̄
            pressure[k, j] = eos_point.pressure(eos_id, ep, a * r_new, e) / a
            c2 = eos_point.sound_speed_squared(eos_id, ep, a * r_new, e)
            soundspeed[k, j] = math.sqrt(max(c2, 0.0))
            count += 1
    return count


def tension_limits(materials: list[Material]) -> np.ndarray:
    """P_min of each material (dyne/cm²), in order; −inf where there is no cutoff."""
    return np.array([tension_limit(m) for m in materials], dtype=np.float64)
