"""Closed-form exact Riemann solver for ideal and stiffened gases (Toro 2009, ch. 4).

Stiffened gas: p = (γ − 1) ρ e − γ p∞, sound speed c² = γ (p + p∞)/ρ. With p̂ = p + p∞ every
relation of Toro's ideal-gas solver holds with p replaced by p̂ (Ivings, Causon & Toro 1998),
so the star pressure is the root of

    f(p) = f_L(p) + f_R(p) + u_R − u_L = 0,
    f_K(p) = (p − p_K) √(A_K / (p + p∞K + B_K))                  p > p_K  (shock)
           = 2 c_K/(γ_K − 1) [((p + p∞K)/(p_K + p∞K))^((γ_K−1)/(2γ_K)) − 1]   p ≤ p_K (rarefaction)

with A_K = 2/((γ_K + 1) ρ_K), B_K = (γ_K − 1)/(γ_K + 1) (p_K + p∞K). Each side has its own
(γ, p∞), so a contact between two different stiffened gases is solved exactly. The ideal gas is
p∞ = 0. f is monotone increasing and concave, and Brent's method on a bracket finds its root to
round-off. A state pair that would open a cavity (f(p_min) ≥ 0, with p_min = max(−p∞L, −p∞R))
raises :class:`ValueError`; the reference tests never need the vacuum solution.

References: E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed.
(Springer 2009), §4.2–4.5; M. J. Ivings, D. M. Causon & E. F. Toro, Int. J. Numer. Meth. Fluids
28 (1998) 395–418 (stiffened gas).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from hydro.exact.riemann_common import (
    LEFT,
    RIGHT,
    FloatArray,
    PrimitiveState,
    RiemannSolution,
    Wave,
)


@dataclass(frozen=True)
class StiffenedGas:
    """Stiffened-gas EoS: adiabatic index ``gamma`` > 1 and stiffening pressure ``p_inf`` ≥ 0."""

    gamma: float
    p_inf: float = 0.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.gamma) and self.gamma > 1.0):
            raise ValueError(f"gamma must exceed 1, got {self.gamma}")
        if not (np.isfinite(self.p_inf) and self.p_inf >= 0.0):
            raise ValueError(f"p_inf must be non-negative, got {self.p_inf}")

    def pressure(self, rho: FloatArray, e: FloatArray) -> FloatArray:
        """p(ρ, e) = (γ − 1) ρ e − γ p∞ (dyne/cm²)."""
        return (self.gamma - 1.0) * np.asarray(rho) * np.asarray(e) - self.gamma * self.p_inf

    def sound_speed(self, rho: FloatArray, e: FloatArray) -> FloatArray:
        """c(ρ, e) = √(γ (p + p∞)/ρ) (cm/s)."""
        p_hat = self.pressure(rho, e) + self.p_inf
        return np.sqrt(self.gamma * p_hat / np.asarray(rho))

    def energy(self, rho: FloatArray, p: FloatArray) -> FloatArray:
        """e(ρ, p) = (p + γ p∞)/((γ − 1) ρ) (erg/g)."""
        return (np.asarray(p) + self.gamma * self.p_inf) / ((self.gamma - 1.0) * np.asarray(rho))


class _Side:
    """Toro's per-side constants for one initial state and its stiffened-gas EoS."""

    def __init__(self, state: PrimitiveState, eos: StiffenedGas) -> None:
        self.state, self.eos = state, eos
        self.g = eos.gamma
        self.p_hat = state.p + eos.p_inf
        if self.p_hat <= 0.0:
            raise ValueError(f"p + p_inf must be positive, got p={state.p}, p_inf={eos.p_inf}")
        self.c = np.sqrt(self.g * self.p_hat / state.rho)
        self.a = 2.0 / ((self.g + 1.0) * state.rho)
        self.b = (self.g - 1.0) / (self.g + 1.0) * self.p_hat

    def f(self, p: float) -> float:
        """Velocity change function f_K(p) (cm/s)."""
        ratio = (p + self.eos.p_inf) / self.p_hat
        if p > self.state.p:
            return (p - self.state.p) * np.sqrt(self.a / (p + self.eos.p_inf + self.b))
        return 2.0 * self.c / (self.g - 1.0) * (ratio ** ((self.g - 1.0) / (2.0 * self.g)) - 1.0)

    def wave(self, p_star: float, u_star: float, side: int) -> Wave:
        """Wave type, star density and energy, and edge speeds for the star pressure."""
        g, ratio = self.g, (p_star + self.eos.p_inf) / self.p_hat
        sign = -1.0 if side == LEFT else 1.0
        if p_star > self.state.p:
            k = (g - 1.0) / (g + 1.0)
            rho = self.state.rho * (ratio + k) / (k * ratio + 1.0)
            speed = self.state.u + sign * self.c * np.sqrt(
                (g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)
            )
            return Wave("shock", rho, float(self.eos.energy(rho, p_star)), speed, speed)
        rho = self.state.rho * ratio ** (1.0 / g)
        c_star = self.c * ratio ** ((g - 1.0) / (2.0 * g))
        head, tail = self.state.u + sign * self.c, u_star + sign * c_star
        return Wave("rarefaction", rho, float(self.eos.energy(rho, p_star)), head, tail)


def _bracket(f, p_min: float, p_guess: float) -> tuple[float, float]:
    """A bracket [lo, hi] with f(lo) < 0 < f(hi) for a monotone increasing f on (p_min, ∞)."""
    hi = max(p_guess, p_min + 1e-300)
    for _ in range(200):
        if f(hi) > 0.0:
            break
        hi = p_min + 2.0 * (hi - p_min) + 1e-300
    else:
        raise ValueError("could not bracket the star pressure from above")
    if f(p_min) >= 0.0:
        raise ValueError(
            "the initial states generate a cavity (vacuum) between the waves; "
            "this solver does not model it"
        )
    return p_min, hi


class StiffenedGasRiemann(RiemannSolution):
    """Exact solution of a Riemann problem between two stiffened (or ideal) gases."""

    def __init__(
        self,
        left: PrimitiveState,
        right: PrimitiveState,
        eos_left: StiffenedGas,
        eos_right: StiffenedGas,
    ) -> None:
        self._sides = (_Side(left, eos_left), _Side(right, eos_right))
        sl, sr = self._sides
        du = right.u - left.u

        def f(p: float) -> float:
            return sl.f(p) + sr.f(p) + du

        p_min = max(-eos_left.p_inf, -eos_right.p_inf)
        lo, hi = _bracket(f, p_min, max(left.p, right.p))
        self.p_star = brentq(f, lo, hi, xtol=1e-300)
        self.u_star = 0.5 * (left.u + right.u) + 0.5 * (sr.f(self.p_star) - sl.f(self.p_star))
        self.left = sl.wave(self.p_star, self.u_star, LEFT)
        self.right = sr.wave(self.p_star, self.u_star, RIGHT)
        self.left_state = (left.rho, left.u, left.p, float(eos_left.energy(left.rho, left.p)))
        self.right_state = (right.rho, right.u, right.p,
                            float(eos_right.energy(right.rho, right.p)))

    def _fan(self, side: int, xi: FloatArray) -> tuple[FloatArray, ...]:
        s = self._sides[side]
        g, st = s.g, s.state
        sign = 1.0 if side == LEFT else -1.0  # Toro (4.56) left, (4.63) right
        base = 2.0 / (g + 1.0) + sign * (g - 1.0) / ((g + 1.0) * s.c) * (st.u - xi)
        rho = st.rho * base ** (2.0 / (g - 1.0))
        u = 2.0 / (g + 1.0) * (sign * s.c + 0.5 * (g - 1.0) * st.u + xi)
        p = s.p_hat * base ** (2.0 * g / (g - 1.0)) - s.eos.p_inf
        return rho, u, p, s.eos.energy(rho, p)


def stiffened_gas_riemann(
    left: PrimitiveState,
    right: PrimitiveState,
    eos_left: StiffenedGas,
    eos_right: StiffenedGas | None = None,
) -> StiffenedGasRiemann:
    """Exact Riemann solution between stiffened gases (``eos_right`` defaults to ``eos_left``)."""
    return StiffenedGasRiemann(left, right, eos_left, eos_left if eos_right is None else eos_right)


def ideal_gas_riemann(
    left: PrimitiveState, right: PrimitiveState, gamma: float = 1.4
) -> StiffenedGasRiemann:
    """Exact Riemann solution for one ideal gas of adiabatic index ``gamma`` (Toro ch. 4)."""
    eos = StiffenedGas(gamma, 0.0)
    return StiffenedGasRiemann(left, right, eos, eos)
