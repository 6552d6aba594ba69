"""Shock (Hugoniot) states of any material and the planar impedance match of two materials.

Rankine–Hugoniot relations from an initial state (ρ1, E1, P1) at rest, with V = 1/ρ:

    P − P1 = ρ1 Us up,   ρ1 Us = ρ (Us − up),   E − E1 = ½ (P + P1)(V1 − V),

closed by the EoS. The shocked state is found for any EoS by two nested bisections (own code,
no SciPy): for a trial pressure P the Hugoniot volume V(P) solves P_eos(ρ, E1 + ½(P + P1)(V1 − V))
= P (monotone in V), and P is then adjusted until up(P) = √((P − P1)(V1 − V(P))) equals the
requested particle velocity (up(P) increases with P along the Hugoniot, so the state is unique).

Solid materials start from their reference state ρ0, E = 0, P = 0 (or a given (ρ1, E1)); the
gases need a given initial state. A porous material starts from ρ_p, α0, E = 0, P = 0 (its solid
at ρ0). Its shocked state is assumed to lie on the quasi-static loading path of the P–α model at
the shock pressure: α on the elastic branch from α0 while that stays below the crush curve, then
α = α_max(P) (crush curve), and α = 1 (fully compacted) for P ≥ Ps; the EoS is then
P = P̄(αρ, E)/α. This single-shock state is the one behind the compaction wave when that wave
overtakes the elastic precursor; when it does not, the real wave is a two-wave structure (a
precursor to `precursor_state` followed by a slower compaction shock) that this function does
not resolve. Units: CGS (ρ g/cm³, P dyne/cm², up and Us cm/s, E erg/g).
"""

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from hydro.materials.eos import pressure
from hydro.materials.material import Material
from hydro.materials.porosity import crush_onset, loading_alpha

_MAX_ITER = 300
_REL_TOL = 4.0e-16


@dataclass(frozen=True)
class HugoniotState:
    """Shocked state: bulk density ρ (g/cm³), P (dyne/cm²), Us and up (cm/s), E (erg/g), α."""

    rho: float
    p: float
    us: float
    up: float
    e: float
    alpha: float = 1.0


@dataclass(frozen=True)
class ImpedanceMatch:
    """Flyer at `speed` on a target at rest: interface particle velocity `up` (cm/s, lab frame)
    and pressure `p` (dyne/cm²); `target` is the target's shocked state, `flyer` the flyer's in
    the flyer's rest frame (its particle velocity there is speed − up)."""

    up: float
    p: float
    target: HugoniotState
    flyer: HugoniotState


@njit(cache=True)
def _alpha(pp, porous, p):
    return loading_alpha(pp, p) if porous else 1.0


@njit(cache=True)
def _volume_residual(eos_id, ep, alpha, v1, e1, p1, p, v):
    r = pressure(eos_id, ep, alpha / v, e1 + 0.5 * (p + p1) * (v1 - v)) - alpha * p
    # NaN: beyond a table's density or energy, i.e. compressed further than any table state
    # (the bracket's low volume); counting it as "compressed enough" keeps the bisection
    # inside the table
    return r if r == r else math.inf


@njit(cache=True)
def hugoniot_volume(eos_id, ep, pp, porous, v1, e1, p1, p):
    """(V, α) on the Hugoniot of the initial state (V1, E1, P1) at pressure P > P1."""
    a = _alpha(pp, porous, p)
    hi = v1
    lo = 0.5 * v1
    for _ in range(80):
        if _volume_residual(eos_id, ep, a, v1, e1, p1, p, lo) >= 0.0:
            break
        hi = lo
        lo *= 0.5
    for _ in range(_MAX_ITER):
        mid = 0.5 * (lo + hi)
        if hi - lo <= _REL_TOL * hi or mid == lo or mid == hi:
            break
        if _volume_residual(eos_id, ep, a, v1, e1, p1, p, mid) >= 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi), a


@njit(cache=True)
def _up_of_p(eos_id, ep, pp, porous, v1, e1, p1, p):
    v, _ = hugoniot_volume(eos_id, ep, pp, porous, v1, e1, p1, p)
    return math.sqrt(max((p - p1) * (v1 - v), 0.0))


@njit(cache=True)
def hugoniot_pressure(eos_id, ep, pp, porous, rho1, e1, p1, up):
    """Hugoniot pressure (dyne/cm²) at particle velocity up > 0 from (ρ1, E1, P1)."""
    v1 = 1.0 / rho1
    lo = p1
    hi = p1 + 2.0 * rho1 * up * up
    for _ in range(200):
        if _up_of_p(eos_id, ep, pp, porous, v1, e1, p1, hi) >= up:
            break
        lo = hi
        hi = p1 + 2.0 * (hi - p1)
    for _ in range(_MAX_ITER):
        mid = 0.5 * (lo + hi)
        if hi - lo <= _REL_TOL * abs(hi) or mid == lo or mid == hi:
            break
        if _up_of_p(eos_id, ep, pp, porous, v1, e1, p1, mid) < up:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _kernel_args(material: Material) -> tuple:
    porous = material.porosity is not None
    return material.eos_id, material.eos_params, material.porosity_params, porous


def _initial_state(material: Material, initial: tuple[float, float] | None) -> tuple:
    if initial is None:
        rho1 = material.reference_density
        if rho1 is None:
            raise ValueError(
                f"material {material.name!r} has no reference state: pass initial=(rho, e)"
            )
        return rho1, 0.0, 0.0
    if material.porosity is not None:
        raise ValueError("a porous material's Hugoniot starts from its reference state only")
    rho1, e1 = float(initial[0]), float(initial[1])
    if not (rho1 > 0.0 and math.isfinite(e1)):
        raise ValueError(f"initial state (rho, e) = {initial!r} must have rho > 0 and finite e")
    p1 = float(pressure(material.eos_id, material.eos_params, rho1, e1))
    return rho1, e1, p1


def _state(material: Material, rho1: float, e1: float, p1: float, p: float) -> HugoniotState:
    eos_id, ep, pp, porous = _kernel_args(material)
    v1 = 1.0 / rho1
    v, a = hugoniot_volume(eos_id, ep, pp, porous, v1, e1, p1, p)
    up = math.sqrt(max((p - p1) * (v1 - v), 0.0))
    us = v1 * math.sqrt((p - p1) / (v1 - v))
    return HugoniotState(1.0 / v, p, us, up, e1 + 0.5 * (p + p1) * (v1 - v), a)


def hugoniot_state(
    material: Material, up: float, initial: tuple[float, float] | None = None
) -> HugoniotState:
    """Shocked state for particle velocity `up` > 0 (cm/s) from the material's initial state.

    `initial` = (ρ1 g/cm³, E1 erg/g) overrides the reference state of a non-porous material
    (required for the gases); P1 follows from the EoS.
    """
    up = float(up)
    if not up > 0.0:
        raise ValueError(f"up = {up!r}: particle velocity must be > 0")
    rho1, e1, p1 = _initial_state(material, initial)
    eos_id, ep, pp, porous = _kernel_args(material)
    p = float(hugoniot_pressure(eos_id, ep, pp, porous, rho1, e1, p1, up))
    return _state(material, rho1, e1, p1, p)


def hugoniot_curve(material: Material, up) -> dict[str, np.ndarray]:
    """Arrays rho, p, us, e, alpha of the Hugoniot at the particle velocities `up` (cm/s)."""
    states = [hugoniot_state(material, u) for u in np.ravel(up)]
    keys = ("rho", "p", "us", "e", "alpha")
    return {k: np.array([getattr(s, k) for s in states]) for k in keys}


def precursor_state(material: Material) -> HugoniotState:
    """Jump from the porous reference state to where the elastic path meets the crush curve."""
    if material.porosity is None:
        raise ValueError(f"material {material.name!r} has no porosity")
    p_x, _ = crush_onset(material.porosity_params)
    return _state(material, material.reference_density, 0.0, 0.0, float(p_x))


def two_wave_state(
    material: Material, up: float
) -> tuple[HugoniotState | None, HugoniotState]:
    """Porous material driven at particle velocity `up`: (precursor, compaction shock).

    If the single-shock state (`hugoniot_state`) is slower than the precursor, the wave splits:
    the precursor (`precursor_state`) runs ahead and the compaction shock starts from its state
    (ρ_x, E_x, P_x, moving at up_x); the returned compaction state has the lab-frame shock speed.
    Otherwise (overdriven, or up at most the precursor's) the precursor is None and the second
    entry is the single shock.
    """
    single = hugoniot_state(material, up)
    pre = precursor_state(material)
    if up <= pre.up or single.us >= pre.us:
        return None, single
    eos_id, ep, pp, porous = _kernel_args(material)
    p = float(hugoniot_pressure(eos_id, ep, pp, porous, pre.rho, pre.e, pre.p, up - pre.up))
    st = _state(material, pre.rho, pre.e, pre.p, p)
    return pre, HugoniotState(st.rho, st.p, st.us + pre.up, up, st.e, st.alpha)


def impedance_match(flyer: Material, target: Material, speed: float) -> ImpedanceMatch:
    """Planar impact of `flyer` at `speed` (cm/s) on `target` at rest, both at their reference
    states: the interface velocity up solves P_target(up) = P_flyer(speed − up)."""
    speed = float(speed)
    if not speed > 0.0:
        raise ValueError(f"speed = {speed!r}: impact speed must be > 0")
    ft = (_kernel_args(flyer), _initial_state(flyer, None))
    tt = (_kernel_args(target), _initial_state(target, None))
    lo, hi = 0.0, speed
    for _ in range(_MAX_ITER):
        mid = 0.5 * (lo + hi)
        if hi - lo <= _REL_TOL * speed or mid == lo or mid == hi:
            break
        if hugoniot_pressure(*tt[0], *tt[1], mid) < hugoniot_pressure(*ft[0], *ft[1], speed - mid):
            lo = mid
        else:
            hi = mid
    up = 0.5 * (lo + hi)
    t_state = hugoniot_state(target, up)
    f_state = hugoniot_state(flyer, speed - up)
    return ImpedanceMatch(up, 0.5 * (t_state.p + f_state.p), t_state, f_state)
