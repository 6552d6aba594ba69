"""P–α porosity (Herrmann 1969, Carroll–Holt pressure form): Numba point functions.

Distension α = ρ_s/ρ ≥ 1 (ρ the bulk density of the porous material, ρ_s that of its solid),
α0 = ρ0/ρ_p. With P̄(ρ_s, E) the solid EoS (`eos.pressure`) and `pp` the packed parameters
(`layout.PA_*`, from `PAlpha.pack(solid)`), in CGS units:

* porous pressure          P(ρ, E, α) = P̄(αρ, E)/α,
* crush curve              α_max(P) = 1 + (α0 − 1)((Ps − P)/(Ps − Pe))^n  for Pe < P < Ps,
                           α0 for P ≤ Pe, 1 for P ≥ Ps,
* compaction branch        dα/dP = −n(α0 − 1)(Ps − P)^{n−1}/(Ps − Pe)^n   (on α_max, loading),
* elastic branch           dα/dP = (α²/K0)(1 − 1/h²),  K0 = ρ0 cs²,
                           h(α) = 1 + (ce − cs)/cs · (α − 1)/(α0 − 1),
* porous sound speed       c²(ρ, E, α) = h(α)² c̄²(αρ, E),

where c̄² is the solid's sound speed at the solid state. h interpolates linearly in α between
ce/cs at α0 and 1 at α = 1, so at the reference state (ρ_p, E = 0, α0; the solid at ρ0 where
c̄ = cs) c = ce, and the fully compacted material has the solid's sound speed. This is the sound
speed the elastic branch implies (h is the ratio of porous to solid sound speed there).

Consistent update. For a new (ρ, E) and the old (α_old, P_old), α is the function of pressure

    α(P) = clip(min(α_el(P), α_max(P)), 1, α0),

with α_el the elastic branch integrated (RK4) from (P_old, α_old) to P. The admissible region
is α ≤ α_max(P): while the elastic path stays below the crush curve the change is elastic and
recoverable; where it would cross it, the state sits on the crush curve (compaction). Unloading
from the crush curve leaves it at once (α_max rises faster than α_el), so compaction is
irreversible and only the elastic part recovers. The pressure solves α(P)·P = P̄(α(P)ρ, E), a
monotone scalar equation (its derivative is α + dα/dP·(P − ρ_s ∂P̄/∂ρ_s) > 0, the denominator
of the rate form), bracketed between P̄(ρ, E) (α = 1) and P̄(α0ρ, E)/α0 (α = α0) and solved by
the Illinois method. Tension (P < 0) re-opens nothing beyond α0. α = 1 for P ≥ Ps.

Most cells of a run (the porous material at rest ahead of the waves, or ringing at a few
dyne/cm²) change their pressure by a tiny fraction of K0 = ρ0 cs² in a step. Newton from
P_old (`update_alpha`) then ends after its first step s when |s| ≤ 1e-9 K0, both pressures are
below Pe (only the elastic branch, which is smooth there) and the new α is inside (1, α0): the
error Newton leaves after a step is ≈ s² f''/(2f'), and f''/f' is of order 10/K0 on the elastic
branch, so the pressure is then within ~1e-17 K0 of the root (the convergence tolerance is
1e-16 K0) and α (first order in s) within round-off — a second iteration would only confirm it.
A start at α0 with P ≥ 0 whose pressure has to rise starts on the elastic branch's slope (the
one-sided derivative in the direction it moves), as one on the crush curve starts on the
compaction slope.

Guard α0 → 1: with α0 − 1 ≤ `layout.ALPHA0_MIN_DISTENSION` the material is treated as fully
dense (α ≡ 1, P = P̄(ρ, E)) and h ≡ 1, avoiding the 0/0 in h.
"""

import numpy as np
from numba import njit

from hydro.materials.eos import pressure, pressure_derivatives, sound_speed_squared
from hydro.materials.layout import (
    ALPHA0_MIN_DISTENSION,
    ELASTIC_DALPHA_STEP,
    ELASTIC_MAX_SUBSTEPS,
    LOADING_SUBSTEPS,
    PA_ALPHA0,
    PA_H_SLOPE,
    PA_INV_K0,
    PA_K0,
    PA_N,
    PA_PE,
    PA_PS,
)

_MAX_ITER = 200
_NEWTON_ITER = 60
_NEWTON_STEP_TOL = 1.0e-7
_REL_TOL = 1.0e-15
_ABS_TOL = 1.0e-16  # × K0: a bracket width of ~1e-4 dyne/cm² for aluminium
#: × K0: a first Newton step this small on the elastic branch ends the update (module doc)
_ONE_STEP_TOL = 1.0e-9


@njit(cache=True, inline="always")
def is_porous(pp):
    """Whether α0 − 1 is large enough to carry P–α work."""
    return pp[PA_ALPHA0] - 1.0 > ALPHA0_MIN_DISTENSION


@njit(cache=True, inline="always")
def _clip_alpha(pp, alpha):
    return min(max(alpha, 1.0), pp[PA_ALPHA0])


@njit(cache=True, inline="always")
def alpha_max(pp, p):
    """Crush curve α_max(P) (−) for P in dyne/cm²."""
    pe = pp[PA_PE]
    ps = pp[PA_PS]
    if p <= pe:
        return pp[PA_ALPHA0]
    if p >= ps:
        return 1.0
    return 1.0 + (pp[PA_ALPHA0] - 1.0) * ((ps - p) / (ps - pe)) ** pp[PA_N]


@njit(cache=True, inline="always")
def dalpha_dp_compaction(pp, p):
    """dα_max/dP on the compaction branch, cm²/dyne (0 outside Pe < P < Ps)."""
    pe = pp[PA_PE]
    ps = pp[PA_PS]
    if p <= pe or p >= ps:
        return 0.0
    n = pp[PA_N]
    return -n * (pp[PA_ALPHA0] - 1.0) * (ps - p) ** (n - 1.0) / (ps - pe) ** n


@njit(cache=True, inline="always")
def sound_speed_ratio(pp, alpha):
    """h(α) = c/c̄: ce/cs at α0, 1 at α = 1 (linear in α)."""
    return 1.0 + pp[PA_H_SLOPE] * (_clip_alpha(pp, alpha) - 1.0)


@njit(cache=True, inline="always")
def dalpha_dp_elastic(pp, alpha):
    """Elastic branch dα/dP = (α²/K0)(1 − 1/h²), cm²/dyne (≤ 0 for ce ≤ cs), α in [1, α0]."""
    a = _clip_alpha(pp, alpha)
    h = 1.0 + pp[PA_H_SLOPE] * (a - 1.0)
    return a * a * pp[PA_INV_K0] * (1.0 - 1.0 / (h * h))


@njit(cache=True, inline="always")
def _rk4(pp, alpha_start, k1_start, p_start, p_end, nsub):
    dp = (p_end - p_start) / nsub
    a = alpha_start
    k1 = k1_start
    for i in range(nsub):
        if i > 0:
            k1 = dalpha_dp_elastic(pp, a)
        k2 = dalpha_dp_elastic(pp, a + 0.5 * dp * k1)
        k3 = dalpha_dp_elastic(pp, a + 0.5 * dp * k2)
        k4 = dalpha_dp_elastic(pp, a + dp * k3)
        a += dp * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
    return _clip_alpha(pp, a)


@njit(cache=True)
def elastic_alpha(pp, alpha_start, p_start, p_end, nsub):
    """α at P = p_end along the elastic branch from (p_start, alpha_start): RK4, nsub steps."""
    return _rk4(pp, alpha_start, dalpha_dp_elastic(pp, alpha_start), p_start, p_end, nsub)


@njit(cache=True, inline="always")
def _substeps(dalpha):
    return int(min(1.0 + abs(dalpha) / ELASTIC_DALPHA_STEP, ELASTIC_MAX_SUBSTEPS))


@njit(cache=True, inline="always")
def _alpha_and_slope(pp, p, alpha_old, k1_old, p_old):
    """α(P) and dα/dP from the old state; k1_old = dα/dP (elastic) at α_old."""
    if p == p_old:
        a_el = _clip_alpha(pp, alpha_old)
    else:
        a_el = _rk4(pp, alpha_old, k1_old, p_old, p, _substeps((p - p_old) * k1_old))
    a_max = alpha_max(pp, p)
    if a_el <= a_max:
        if a_el >= pp[PA_ALPHA0]:
            return a_el, 0.0
        return a_el, dalpha_dp_elastic(pp, a_el)
    if a_max <= 1.0:
        return 1.0, 0.0
    # compaction slope −n(α0 − 1)(Ps − P)^{n−1}/(Ps − Pe)^n written without powers
    return a_max, -pp[PA_N] * (a_max - 1.0) / (pp[PA_PS] - p)


@njit(cache=True)
def alpha_and_slope(pp, p, alpha_old, p_old):
    """α(P) = clip(min(α_el(P), α_max(P)), 1, α0) from the old state, and dα/dP there."""
    return _alpha_and_slope(pp, p, alpha_old, dalpha_dp_elastic(pp, alpha_old), p_old)


@njit(cache=True)
def alpha_of_pressure(pp, p, alpha_old, p_old):
    """α(P) = clip(min(α_el(P), α_max(P)), 1, α0) from the old state (α_old, P_old)."""
    return alpha_and_slope(pp, p, alpha_old, p_old)[0]


@njit(cache=True, inline="always")
def porous_pressure(eos_id, ep, pp, rho, e, alpha):
    """P = P̄(αρ, E)/α, dyne/cm², for bulk density ρ (g/cm³) and E (erg/g)."""
    return pressure(eos_id, ep, alpha * rho, e) / alpha


@njit(cache=True, inline="always")
def porous_sound_speed_squared(eos_id, ep, pp, rho, e, alpha):
    """c² = h(α)² c̄²(αρ, E), cm²/s²."""
    h = sound_speed_ratio(pp, alpha)
    return h * h * sound_speed_squared(eos_id, ep, alpha * rho, e)


@njit(cache=True)
def _residual(eos_id, ep, pp, rho, e, alpha_old, p_old, p):
    a = alpha_of_pressure(pp, p, alpha_old, p_old)
    return a * p - pressure(eos_id, ep, a * rho, e)


@njit(cache=True)
def _bracket(eos_id, ep, pp, rho, e, alpha_old, p_old):
    a0 = pp[PA_ALPHA0]
    p1 = pressure(eos_id, ep, rho, e)
    p0 = pressure(eos_id, ep, a0 * rho, e) / a0
    lo = min(p0, p1)
    hi = max(p0, p1)
    width = hi - lo + 1.0e-12 * pp[PA_K0]
    lo -= 1.0e-6 * width
    hi += 1.0e-6 * width
    r_lo = _residual(eos_id, ep, pp, rho, e, alpha_old, p_old, lo)
    r_hi = _residual(eos_id, ep, pp, rho, e, alpha_old, p_old, hi)
    for _ in range(60):
        if r_lo <= 0.0 and r_hi >= 0.0:
            break
        width *= 2.0
        if r_lo > 0.0:
            lo -= width
            r_lo = _residual(eos_id, ep, pp, rho, e, alpha_old, p_old, lo)
        if r_hi < 0.0:
            hi += width
            r_hi = _residual(eos_id, ep, pp, rho, e, alpha_old, p_old, hi)
    return lo, r_lo, hi, r_hi


@njit(cache=True)
def _alpha_bracketed(eos_id, ep, pp, rho, e, alpha_old, p_old):
    """The robust path of `update_alpha`: Illinois iteration on a bracket of the root; α."""
    lo, r_lo, hi, r_hi = _bracket(eos_id, ep, pp, rho, e, alpha_old, p_old)
    atol = _ABS_TOL * pp[PA_K0]
    side = 0
    for _ in range(_MAX_ITER):
        if hi - lo <= _REL_TOL * (abs(lo) + abs(hi)) + atol:
            break
        p = (lo * r_hi - hi * r_lo) / (r_hi - r_lo) if r_hi != r_lo else 0.5 * (lo + hi)
        if not (lo < p < hi):
            p = 0.5 * (lo + hi)
        r = _residual(eos_id, ep, pp, rho, e, alpha_old, p_old, p)
        if r == 0.0:
            lo = p
            hi = p
            break
        if r < 0.0:
            lo, r_lo = p, r
            if side == -1:
                r_hi *= 0.5
            side = -1
        else:
            hi, r_hi = p, r
            if side == 1:
                r_lo *= 0.5
            side = 1
    return alpha_of_pressure(pp, 0.5 * (lo + hi), alpha_old, p_old)


@njit(cache=True)
def update(eos_id, ep, pp, rho, e, alpha_old, p_old):
    """Consistent (α, P) for the new (ρ, E) from the old (α_old, P_old); see the module doc.

    ρ is the bulk density (g/cm³), E erg/g, pressures dyne/cm². Returns (α, P) with
    P = P̄(αρ, E)/α exactly and 1 ≤ α ≤ α0: α from `update_alpha`, P from it.
    """
    a = update_alpha(eos_id, ep, pp, rho, e, alpha_old, p_old)
    return a, porous_pressure(eos_id, ep, pp, rho, e, a)


@njit(cache=True, inline="always")
def update_alpha(eos_id, ep, pp, rho, e, alpha_old, p_old):
    """α of the consistent update (`update`), without evaluating P at it: a caller that needs
    P and c at α evaluates the EoS there once for both.

    Newton from P_old with the analytic derivative α + dα/dP (P − ρ ∂P̄/∂ρ_s), safeguarded by
    the bracket it builds; if that fails (no finite bracket, no convergence) the bracketed
    Illinois solve takes over.
    """
    if not is_porous(pp):
        return 1.0
    atol = _ABS_TOL * pp[PA_K0]
    lo = -np.inf
    hi = np.inf
    p = p_old
    r_prev = np.inf
    k1_old = dalpha_dp_elastic(pp, alpha_old)
    a0 = pp[PA_ALPHA0]
    pe = pp[PA_PE]
    for _ in range(_NEWTON_ITER):
        a, da = _alpha_and_slope(pp, p, alpha_old, k1_old, p_old)
        pb, dpb, _ = pressure_derivatives(eos_id, ep, a * rho, e)
        r = a * p - pb
        if r == 0.0:
            return a
        first = p == p_old
        if r < 0.0:
            lo = p
            if first and p > pe and a >= alpha_max(pp, p) * (1.0 - 1.0e-12):
                # on the crush curve and the pressure has to rise: start on the compaction branch
                da = dalpha_dp_compaction(pp, p)
            elif first and a >= a0 and 0.0 <= p < pe:
                # at α0 (P ≥ 0) and the pressure has to rise: start on the elastic branch
                da = k1_old
        else:
            hi = p
        d = a + da * (p - rho * dpb)
        p_new = np.nan
        if d > 0.0:
            step = r / d
            # the derivative is exact up to the RK4 error of α_el, so after a step this small
            # the error is far below round-off
            if abs(step) <= _NEWTON_STEP_TOL * abs(p) + atol:
                # α to first order in the (tiny) last step; P follows α exactly
                return _clip_alpha(pp, a - da * step)
            p_new = p - step
            if first and abs(step) <= _ONE_STEP_TOL * pp[PA_K0] and max(p, p_new) < pe:
                a_new = a - da * step
                if 1.0 < a_new < a0:
                    # a small elastic increment (module doc): converged after this one step
                    return a_new
        bracketed = np.isfinite(lo) and np.isfinite(hi)
        if not (lo < p_new < hi) or (bracketed and abs(r) > 0.5 * r_prev):
            # Newton left the bracket or stalls (the kinks of α(P) at Pe and where the elastic
            # path meets the crush curve): bisect
            if not bracketed:
                return _alpha_bracketed(eos_id, ep, pp, rho, e, alpha_old, p_old)
            p_new = 0.5 * (lo + hi)
        r_prev = abs(r)
        p = p_new
    return _alpha_bracketed(eos_id, ep, pp, rho, e, alpha_old, p_old)


@njit(cache=True)
def loading_alpha(pp, p):
    """α on the quasi-static loading path from the reference state (0, α0): elastic, then α_max."""
    if not is_porous(pp):
        return 1.0
    if p <= 0.0:
        return pp[PA_ALPHA0]
    if p >= pp[PA_PS]:
        return 1.0
    a_el = elastic_alpha(pp, pp[PA_ALPHA0], 0.0, p, LOADING_SUBSTEPS)
    return _clip_alpha(pp, min(a_el, alpha_max(pp, p)))


@njit(cache=True)
def crush_onset(pp):
    """(P_x, α_x) where the elastic path from (0, α0) meets the crush curve (P_x ≥ Pe)."""
    pe = pp[PA_PE]
    if not is_porous(pp):
        return pe, 1.0
    lo = pe
    hi = pp[PA_PS]
    a0 = pp[PA_ALPHA0]
    for _ in range(_MAX_ITER):
        mid = 0.5 * (lo + hi)
        if hi - lo <= _REL_TOL * hi or mid == lo or mid == hi:
            break
        if elastic_alpha(pp, a0, 0.0, mid, LOADING_SUBSTEPS) < alpha_max(pp, mid):
            lo = mid
        else:
            hi = mid
    p = 0.5 * (lo + hi)
    return p, alpha_max(pp, p)
