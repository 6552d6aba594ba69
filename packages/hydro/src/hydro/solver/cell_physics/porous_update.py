"""P–α porous materials in the multi-material step: α with the pressure, and the fixed-α EoS.

Per porous material m and cell, the state is (ρ_m, E_m, α_m): bulk density, specific energy,
distension. Two kernels, both only in the interior cells that hold the material (f_m > 0):

* `porous_state_update` — the Lagrangian step's consistent update: from the start-of-step
  (α^n, P^n) and the new (ρ, E), (α, P) = `porosity.update` (α on the crush curve α_max(P)
  when loading there, on the elastic branch otherwise; 1 ≤ α ≤ α0; compaction irreversible).
  Called after the predictor (→ α^{n+½}, P^{n+½}) and after the corrector (→ α^{n+1} of the
  Lagrangian state, which the remap then carries with its material). A start state at α0 in
  tension (P^n < 0) lies on the flat part α = α0, P ≤ 0, of the elastic branch through
  (0, α0) — that branch would give α > α0 there, which the bound clips — so it is integrated
  from (0, α0). Such a state that is still in
  tension (P̄(α0ρ, E) ≤ 0) stays at α0 with P = P̄(α0ρ, E)/α0 exactly — no iteration — as does
  a fully compacted one (α = 1: P = P̄(ρ, E)), which keeps unshocked and crushed cells cheap;
* `porous_eos` — P = P̄(αρ, E)/α and c = h(α) c̄(αρ, E) at fixed α: the EoS of the
  remapped state (the check at the end of a step, the read-out).

The flat-part rule is continuous in α^n: the start slides linearly from (0, α0) to (P^n, α^n) as
α0 − α^n goes from 0 to the elastic α change over |P^n|, |dα/dP|(α0) |P^n|: on the scale of that
change itself, so the round-off of α^n (1e-16) moves the start pressure by 1e-16 / |dα/dP| ≈
6e-5 dyne/cm², the round-off of P.

Both give the porous sound speed c² = h(α)² c̄²(αρ, E), so the time step and the artificial
viscosity (which take the cell's largest material sound speed) see it — except in tension at α =
α0 (`_state`): there α cannot grow (1 ≤ α ≤ α0), so the material answers with its solid's
stiffness, c² = ∂P/∂ρ|_s at fixed α = c̄²(αρ, E), up to cs/ce times the elastic-branch speed;
the reference state itself (P = 0, α0) is the kink between the two and takes the larger, c̄. The
switch is a blend, not a sign test: c² = c̄² (h² + (1 − h²) s), s = 1 for P ≤ `SOLID_FLAT` Pe
(1e-4 Pe: the round-off pressures of a resting sample lie well inside this flat part, so their
noise does not reach c) falling linearly to 0 at P = `SOLID_BLEND` Pe (1e-3 Pe). Where the
material is absent, α is set to α0 (with the reference density ρ_p that gives P = 0).
"""

import math

from numba import njit, prange

from hydro.materials import eos as eos_point
from hydro.materials import porosity as pa
from hydro.materials.layout import PA_ALPHA0, PA_PE
from hydro.solver.grid.layout import NG
from hydro.solver.threads import row_kernel

#: The sound-speed blend from the solid's c̄ to the elastic branch's h c̄ runs from
#: P = SOLID_FLAT Pe (c̄ below) to P = SOLID_BLEND Pe (h c̄ above) (module doc).
SOLID_FLAT = 1.0e-4
SOLID_BLEND = 1.0e-3


@njit(cache=True, error_model="numpy", inline="always")
def _state(eos_id, ep, pp, rho, e, alpha):
    """(P (dyne/cm²), c (cm/s)) of the porous state at α from one evaluation of the solid EoS:
    P = P̄(αρ, E)/α and c = h(α) c̄(αρ, E), blended to c̄ toward P ≤ 0 (module doc)."""
    rho_s = alpha * rho
    ps, dps_drho, dps_de = eos_point.pressure_derivatives(eos_id, ep, rho_s, e)
    p = ps / alpha
    c2 = dps_drho + ps * dps_de / (rho_s * rho_s)
    h = pa.sound_speed_ratio(pp, alpha)
    pe = pp[PA_PE]
    solid = min(max((SOLID_BLEND * pe - p) / ((SOLID_BLEND - SOLID_FLAT) * pe), 0.0), 1.0)
    c2 = (h * h + (1.0 - h * h) * solid) * c2
    return p, math.sqrt(max(c2, 0.0))


@njit(cache=True, error_model="numpy", inline="always")
def _new_alpha(eos_id, ep, pp, r, e, a_old, p_start, p_at_a0):
    """α after the update from (α_old, P^n) to (ρ, E); `p_at_a0` = P̄(α0ρ, E)/α0, used only
    for a start state on the flat part α = α0, P ≤ 0."""
    if a_old <= 1.0:
        # fully compacted: the elastic slope vanishes at α = 1 (h = 1), so α stays 1 and
        # P = P̄(ρ, E) exactly, without the iteration of `porosity.update`
        return 1.0
    a0 = pp[PA_ALPHA0]
    if p_start <= 0.0:
        w = _flat_weight(pp, a_old, p_start)
        if w >= 1.0:
            # on the flat part α = α0 (P ≤ 0) of the clipped elastic branch through (0, α0): a
            # state still in tension stays on it, α = α0 exactly; reloading leaves it at P = 0
            if p_at_a0 <= 0.0:
                return a0
            a_old, p_start = a0, 0.0
        elif w > 0.0:
            # near α0 on the scale of the branch's α change over |P^n|: the start slides
            # toward (0, α0) (module doc)
            a_old, p_start = (1.0 - w) * a_old + w * a0, (1.0 - w) * p_start
    return pa.update_alpha(eos_id, ep, pp, r, e, a_old, p_start)


@njit(cache=True, error_model="numpy", inline="always")
def _flat_weight(pp, a_old, p_start):
    """How much of a tension start state (P^n = `p_start` ≤ 0) is on the flat part: 1 at
    α_old ≥ α0, falling linearly to 0 where α0 − α_old reaches the elastic branch's α change
    over |P^n|, |dα/dP|(α0) |P^n| (module doc)."""
    gap = pp[PA_ALPHA0] - a_old
    if gap <= 0.0:
        return 1.0
    scale = abs(pa.dalpha_dp_elastic(pp, pp[PA_ALPHA0])) * abs(p_start)
    return max(1.0 - gap / scale, 0.0) if scale > 0.0 else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _on_flat_part(pp, a_old, p_start):
    return a_old >= pp[PA_ALPHA0] and p_start <= 0.0 and a_old > 1.0


@row_kernel
def porous_state_update(eos_id, ep, pp, frac, rho, ener, alpha_old, p_old, alpha, pressure,
                          soundspeed, nr, nz, with_state=True):
    """α (−), P (dyne/cm²), c (cm/s) of one porous material from the new ρ (g/cm³), E (erg/g)
    and the start-of-step α_old, p_old, in the interior cells where f > 0 (α0 elsewhere).
    `alpha` may not alias `alpha_old`. Without `with_state` only α is written (the
    corrector's α^{n+1}, whose P and c the end-of-step EoS evaluates after the remap anyway)."""
    a0 = pp[PA_ALPHA0]
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if frac[k, j] > 0.0:
                r, e = rho[k, j], ener[k, j]
                a_old, p_start = alpha_old[k, j], p_old[k, j]
                p_at_a0 = 0.0
                if _on_flat_part(pp, a_old, p_start):
                    p_at_a0, c = _state(eos_id, ep, pp, r, e, a0)
                    if p_at_a0 <= 0.0:  # still in tension: the state at α0 is the answer
                        alpha[k, j] = a0
                        if with_state:
                            pressure[k, j], soundspeed[k, j] = p_at_a0, c
                        continue
                a = _new_alpha(eos_id, ep, pp, r, e, a_old, p_start, p_at_a0)
                alpha[k, j] = a
                if with_state:
                    pressure[k, j], soundspeed[k, j] = _state(eos_id, ep, pp, r, e, a)
            else:
                alpha[k, j] = a0


@row_kernel
def porous_eos(eos_id, ep, pp, frac, rho, ener, alpha, pressure, soundspeed, nr, nz):
    """P = P̄(αρ, E)/α (dyne/cm²) and the porous c (cm/s) at the cells' α, where f > 0."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if frac[k, j] > 0.0:
                pressure[k, j], soundspeed[k, j] = _state(eos_id, ep, pp, rho[k, j], ener[k, j],
                                                          alpha[k, j])

