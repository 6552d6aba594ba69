"""Planar piston into an elastic–perfectly-plastic (von Mises) solid in uniaxial strain.

Model (the one the solver integrates, DESIGN "Strength"): P = P(ρ, E) from the material's EoS
(nonlinear Mie–Grüneisen), a constant shear modulus G = 3K0(1 − 2ν)/(2(1 + ν)) from the
*reference* bulk modulus K0 = ρ0 cs², a hypoelastic deviator with radial return to
√(3/2)|s| ≤ Y, and an internal energy E that receives all the stress work (elastic shear energy
and plastic work). In uniaxial strain along z (no rotation, so the Jaumann terms vanish) the
hypoelastic rate ṡ_zz = (4/3) G ∂u/∂z integrates exactly to

    s_zz = −(4/3) G ln(ρ/ρ0),   s_rr = s_θθ = −s_zz/2,   σ_eq = (3/2)|s_zz|,

so yield is reached at ln(ρ_H/ρ0) = Y/(2G), and behind it s_zz = −2Y/3. The longitudinal stress
(compression positive) is σ = P − s_zz: σ = P + (4/3)G ln(ρ/ρ0) while elastic and σ = P + 2Y/3 on
the yield surface, the "hydrodynamic Hugoniot offset by 2Y/3".

Both branches of σ(V) are convex, so the piston drives shocks. Rankine–Hugoniot with σ in place of
P, from a state a (at rest in its own frame after a Galilean shift):

    ρ_a (U − u_a) = ρ_b (U − u_b),   σ_b − σ_a = ρ_a (U − u_a)(u_b − u_a),
    E_b − E_a = ½ (σ_a + σ_b)(V_a − V_b).

* u_p ≤ u_H: one elastic shock.
* u_H < u_p < u_merge: the elastic precursor to the Hugoniot elastic limit (HEL) state
  (ρ_H, E_H, σ_H, u_H), then a slower plastic shock from it to u_p.
* u_p ≥ u_merge: one plastic shock from the reference state (overdriven); at u_merge the two
  Rayleigh lines are collinear and both constructions give the same state.
* Y = 0: the precursor has no amplitude; one hydrodynamic shock (`hugoniot_state`).

Linear elasticity, by contrast, is the small-strain limit: the longitudinal sound speed
c_L = √((K0 + 4G/3)/ρ0) and the HEL amplitude σ_HEL = Y (1 − ν)/(1 − 2ν) follow from P = K0 ε,
s_zz = −(4/3) G ε with ε = Y/(2G). The exact values here (nonlinear EoS, logarithmic strain, a
shock rather than a sound wave) exceed them by O(ε_HEL) (`HugoniotElasticLimit`).

Units CGS: ρ g/cm³, V cm³/g, velocities cm/s, stresses dyne/cm², E erg/g.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from hydro.exact.shock_train import Front, PlaneState, ShockTrain, TrainProfile
from hydro.materials import Material
from hydro.materials.eos import pressure_derivatives

_E_NEWTON_MAX = 8
_BRACKET_STEPS = 200
_RAYLEIGH_GAP = 1e-9  # relative distance from V_a of the upper bracket end in at_mass_flux


@dataclass(frozen=True)
class HugoniotElasticLimit:
    """HEL of a strength material: the `state` behind the elastic precursor (exact, nonlinear
    EoS), its `speed`, and the linear-elastic `c_l` = √((K0 + 4G/3)/ρ0) and
    `sigma_linear` = Y(1 − ν)/(1 − 2ν), with `shear_modulus` G (dyne/cm²)."""

    state: PlaneState
    speed: float
    c_l: float
    sigma_linear: float
    shear_modulus: float


@dataclass(frozen=True)
class ElasticPlasticPiston:
    """Wave train of a piston at `piston_velocity` (cm/s) into `material`; `regime` is
    "elastic", "two_wave", "overdriven" or "hydrodynamic" (Y = 0); `hel` its elastic limit;
    `merge_velocity` the piston speed above which the plastic shock overruns the precursor."""

    material: Material
    piston_velocity: float
    regime: str
    hel: HugoniotElasticLimit
    merge_velocity: float
    train: ShockTrain

    def sample(self, z: ArrayLike, t: float, z0: float = 0.0, direction: int = 1,
               frame_velocity: float = 0.0) -> TrainProfile:
        """`ShockTrain.sample` of the train (NaN behind the piston face); s_zz = p − sigma."""
        return self.train.sample(z, t, z0, direction, frame_velocity)


class _StressHugoniot:
    """Shock states σ = P(ρ, E) + offset(V) reachable from the state `a` (ground frame)."""

    def __init__(self, material: Material, a: PlaneState, offset: Callable[[float], float]):
        self.eos_id, self.ep = material.eos_id, material.eos_params
        self.a, self.offset = a, offset
        self.va = 1.0 / a.rho

    def energy(self, v: float) -> float:
        """E on the Hugoniot at V: E − E_a = ½(P(1/V, E) + offset + σ_a)(V_a − V) (Newton)."""
        a, dv = self.a, self.va - v
        e = a.e
        for _ in range(_E_NEWTON_MAX):
            p, _, dpde = pressure_derivatives(self.eos_id, self.ep, 1.0 / v, e)
            r = e - a.e - 0.5 * (p + self.offset(v) + a.sigma) * dv
            step = r / (1.0 - 0.5 * dpde * dv)
            e -= step
            if abs(step) <= 1e-15 * (abs(e) + abs(a.e) + 1.0):
                break
        return e

    def stress(self, v: float) -> tuple[float, float, float]:
        """(σ, P, E) on the Hugoniot at specific volume V."""
        e = self.energy(v)
        p = pressure_derivatives(self.eos_id, self.ep, 1.0 / v, e)[0]
        return p + self.offset(v), p, e

    def _max_compression(self) -> float:
        """Largest V_a − V before the energy equation loses its root (1 − ½Γρ(V_a − V) > 0)."""
        dpde = pressure_derivatives(self.eos_id, self.ep, self.a.rho, self.a.e)[2]
        limit = 2.0 / dpde if dpde > 0.0 else self.va
        return 0.999 * min(self.va, limit)

    def _bracket(self, f: Callable[[float], float]) -> float:
        d, d_max = 1e-3 * self.va, self._max_compression()
        for _ in range(_BRACKET_STEPS):
            if f(self.va - d) > 0.0:
                return self.va - d
            d = min(2.0 * d, 0.5 * (d + d_max))
        raise ValueError("no shock state found below the maximum compression")

    def state(self, f: Callable[[float], float], hi: float) -> tuple[float, PlaneState]:
        """(ground-frame speed, state) of the shock whose volume is the root of f below `hi`
        (f(hi) < 0)."""
        v = brentq(f, self._bracket(f), hi, xtol=1e-300)
        sigma, p, e = self.stress(v)
        a = self.a
        jump = sigma - a.sigma
        du = math.sqrt(jump * (self.va - v))
        speed = a.u + self.va * math.sqrt(jump / (self.va - v))
        return speed, PlaneState(1.0 / v, a.u + du, p, sigma, e)

    def at_velocity(self, u: float) -> tuple[float, PlaneState]:
        """The shock to particle velocity u > u_a."""
        du2 = (u - self.a.u) ** 2

        def f(v: float) -> float:
            return (self.stress(v)[0] - self.a.sigma) * (self.va - v) - du2

        speed, st = self.state(f, self.va)
        return speed, PlaneState(st.rho, u, st.p, st.sigma, st.e, st.alpha)

    def at_mass_flux(self, m: float) -> tuple[float, PlaneState]:
        """The shock with mass flux m = ρ_a (U − u_a) (g/(cm² s)), slower than sound at a (the
        Rayleigh line also meets the Hugoniot at V_a itself, so the bracket stops short of it)."""
        return self.state(lambda v: self.stress(v)[0] - self.a.sigma - m * m * (self.va - v),
                          self.va * (1.0 - _RAYLEIGH_GAP))


def _check(material: Material) -> tuple[float, float, float]:
    if material.strength is None:
        raise ValueError(f"material {material.name!r} has no strength")
    if material.porosity is not None:
        raise ValueError(f"material {material.name!r}: strength with porosity is not modelled")
    k0 = material.eos.bulk_modulus
    return k0, material.strength.shear_modulus(k0), material.strength.yield_strength


def _reference(material: Material) -> PlaneState:
    return PlaneState(material.eos.rho0, 0.0, 0.0, 0.0, 0.0)


def _elastic(material: Material, g: float) -> _StressHugoniot:
    rho0 = material.eos.rho0
    return _StressHugoniot(material, _reference(material),
                           lambda v: 4.0 / 3.0 * g * math.log(1.0 / (rho0 * v)))


def _plastic(material: Material, y: float, a: PlaneState) -> _StressHugoniot:
    return _StressHugoniot(material, a, lambda v: 2.0 / 3.0 * y)


def hugoniot_elastic_limit(material: Material) -> HugoniotElasticLimit:
    """The HEL of a strength `material` at its reference state (see the module doc)."""
    k0, g, y = _check(material)
    rho0, nu = material.eos.rho0, material.strength.poisson_ratio
    c_l = math.sqrt((k0 + 4.0 * g / 3.0) / rho0)
    sigma_linear = y * (1.0 - nu) / (1.0 - 2.0 * nu)
    if y == 0.0:
        return HugoniotElasticLimit(_reference(material), c_l, c_l, 0.0, g)
    el = _elastic(material, g)
    v_h = 1.0 / (rho0 * math.exp(y / (2.0 * g)))
    sigma, p, e = el.stress(v_h)
    du = math.sqrt(sigma * (el.va - v_h))
    speed = el.va * math.sqrt(sigma / (el.va - v_h))
    state = PlaneState(1.0 / v_h, du, p, sigma, e)
    return HugoniotElasticLimit(state, speed, c_l, sigma_linear, g)


def merge_velocity(material: Material) -> float:
    """Piston speed (cm/s) at which the plastic shock moves as fast as the elastic precursor:
    the point of the plastic Hugoniot from the HEL on the precursor's Rayleigh line."""
    _, _, y = _check(material)
    if y == 0.0:
        return 0.0
    hel = hugoniot_elastic_limit(material)
    m = material.eos.rho0 * hel.speed
    _, st = _plastic(material, y, hel.state).at_mass_flux(m)
    return st.u


def elastic_plastic_piston(material: Material, piston_velocity: float) -> ElasticPlasticPiston:
    """Exact wave train of a planar piston at `piston_velocity` > 0 (cm/s) into the strength
    `material` at its reference state (ρ0, E = 0, stress-free)."""
    _, g, y = _check(material)
    up = float(piston_velocity)
    if not (np.isfinite(up) and up > 0.0):
        raise ValueError(f"piston_velocity = {piston_velocity!r}: must be > 0 and finite")
    hel = hugoniot_elastic_limit(material)
    u_merge = merge_velocity(material)
    ref = _reference(material)
    if y == 0.0:
        regime, fronts = "hydrodynamic", [(*_plastic(material, y, ref).at_velocity(up), "shock")]
    elif up <= hel.state.u:
        regime, fronts = "elastic", [(*_elastic(material, g).at_velocity(up), "elastic")]
    elif up < u_merge:
        regime = "two_wave"
        speed, state = _plastic(material, y, hel.state).at_velocity(up)
        # just below u_merge the two speeds agree only to round-off
        fronts = [(hel.speed, hel.state, "elastic"), (min(speed, hel.speed), state, "plastic")]
    else:
        regime, fronts = "overdriven", [(*_plastic(material, y, ref).at_velocity(up), "plastic")]
    train = ShockTrain(ref, tuple(Front(s, st, k) for s, st, k in fronts))
    return ElasticPlasticPiston(material, up, regime, hel, u_merge, train)
