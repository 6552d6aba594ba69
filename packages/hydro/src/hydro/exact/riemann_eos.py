"""Exact Riemann solver for arbitrary convex equations of state, one per side.

Each side is a material with its own EoS, given as vectorised callables p(ρ, e) and c(ρ, e);
nothing else about the EoS is assumed. The star pressure p* is the root of
f_L(p) + f_R(p) + u_R − u_L = 0, with the velocity-change function of side K built from

- the **shock branch** (p > p_K): the Rankine–Hugoniot energy jump e − e_K = ½ (p + p_K)(1/ρ_K −
  1/ρ) turns p(ρ, e) = p into one equation in ρ, solved by Brent's method
  (`scipy.optimize.brentq`) on a bracket grown from ρ_K; then f_K = √((p − p_K)(1/ρ_K − 1/ρ))
  and the shock moves at u_K ∓ m/ρ_K with mass flux m = √((p − p_K)/(1/ρ_K − 1/ρ));
- the **rarefaction branch** (p ≤ p_K): the isentrope de = p/ρ² dρ with the Riemann invariant
  du = ∓ c/ρ dρ, integrated with pressure as the independent variable (dρ/dp = 1/c²,
  de/dp = p/(ρc)², f_K = ∫ dp/(ρc)) by an adaptive Dormand–Prince 8(5,3) integrator
  (`scipy.integrate.solve_ivp`, DOP853); inside the fan the state is the dense output at the
  pressure where the characteristic speed u ∓ c equals ξ = (x − x0)/t, found on a bracket of
  one step of the path (`scipy.optimize.elementwise.find_root`).

Assumptions: both EoS are convex (the fundamental derivative is positive) so that each wave is a
single shock or a single rarefaction and f is monotone, and c² > 0 on the states visited. The
rarefaction branch may not go below ``p_floor`` (default 0 dyne/cm²; set it negative to allow a
solid in tension); if even p_floor cannot satisfy the velocity balance the solver raises.

References: E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed.
(2009), §4.2–4.3 (structure of f); R. Menikoff & B. J. Plohr, Rev. Mod. Phys. 61 (1989) 75–130
(Riemann problem for general convex EoS); P. Colella & H. M. Glaz, J. Comput. Phys. 59 (1985)
264–289 (real-gas exact Riemann solver with iterated Hugoniot and isentrope).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import OptimizeResult, brentq, elementwise

from hydro.exact.riemann_common import LEFT, RIGHT, FloatArray, RiemannSolution, Wave


class Eos(Protocol):
    """What the solver needs of a material: vectorised p(ρ, e) (dyne/cm²) and c(ρ, e) (cm/s)."""

    def pressure(self, rho: FloatArray, e: FloatArray) -> FloatArray: ...

    def sound_speed(self, rho: FloatArray, e: FloatArray) -> FloatArray: ...


@dataclass(frozen=True)
class EosCallables:
    """Two plain vectorised functions ``pressure(rho, e)`` and ``sound_speed(rho, e)``."""

    pressure: Callable[[FloatArray, FloatArray], FloatArray]
    sound_speed: Callable[[FloatArray, FloatArray], FloatArray]


@dataclass(frozen=True)
class MaterialState:
    """A uniform material state: ``rho`` (g/cm³), ``u`` (cm/s), ``e`` (erg/g) and its ``eos``."""

    rho: float
    u: float
    e: float
    eos: Eos

    def __post_init__(self) -> None:
        if not (np.isfinite(self.rho) and self.rho > 0.0):
            raise ValueError(f"rho must be positive and finite, got {self.rho}")
        if not (np.isfinite(self.u) and np.isfinite(self.e)):
            raise ValueError(f"u and e must be finite, got u={self.u}, e={self.e}")
        for name in ("pressure", "sound_speed"):
            if not callable(getattr(self.eos, name, None)):
                raise TypeError(f"eos must provide a callable {name}(rho, e)")

    @property
    def p(self) -> float:
        """Pressure of the state (dyne/cm²)."""
        return float(self.eos.pressure(np.float64(self.rho), np.float64(self.e)))

    @property
    def c(self) -> float:
        """Sound speed of the state (cm/s)."""
        return float(self.eos.sound_speed(np.float64(self.rho), np.float64(self.e)))


class _Branches:
    """Hugoniot and isentrope of one side, and its velocity-change function f_K(p)."""

    def __init__(self, state: MaterialState, rtol: float) -> None:
        self.state, self.rtol = state, rtol
        self.p0, self.c0 = state.p, state.c
        if not (np.isfinite(self.c0) and self.c0 > 0.0):
            raise ValueError(f"sound speed of the initial state must be positive, got {self.c0}")

    def rhs(self, p: FloatArray, y: FloatArray) -> FloatArray:
        """d(ρ, e, v)/dp along the isentrope, v = ∫ dp/(ρc)."""
        rho, e = y[0], y[1]
        c = self.state.eos.sound_speed(rho, e)
        return np.array([1.0 / c**2, p / (rho * c) ** 2, 1.0 / (rho * c)])

    def isentrope(self, p: float, nodes: int = 1) -> OptimizeResult:
        """Integrate the isentrope from the initial state down to pressure ``p`` (DOP853).

        At least ``nodes`` steps; the result's ``sol`` is the dense output between them.
        Raises ValueError where the integration cannot reach ``p``.
        """
        y0 = np.array([self.state.rho, self.state.e, 0.0])
        max_step = abs(p - self.p0) / nodes
        # a first step of 1e-3 of the span: scipy's own guess divides by atol (1e-300 here)
        path = solve_ivp(self.rhs, (self.p0, p), y0, method="DOP853", rtol=self.rtol,
                         atol=1e-300, max_step=max_step, first_step=1e-3 * abs(p - self.p0),
                         dense_output=True)
        if not (path.success and np.all(np.isfinite(path.y[:, -1]))):
            raise ValueError(
                f"the isentrope from rho={self.state.rho}, e={self.state.e} cannot be followed "
                f"down to p={p} (the EoS sound speed is not real there?): {path.message}"
            )
        return path

    def hugoniot_density(self, p: float) -> float:
        """Density behind a shock from the initial state to pressure ``p`` > p_K."""
        st = self.state
        v0 = 1.0 / st.rho

        def g(rho: float) -> float:
            e = st.e + 0.5 * (p + self.p0) * (v0 - 1.0 / rho)
            return float(st.eos.pressure(np.float64(rho), np.float64(e))) - p

        lo, step = st.rho, max(2.0 * (p - self.p0) / self.c0**2, 1e-10 * st.rho)
        for _ in range(400):
            hi = lo + step
            g_hi = g(hi)
            if not np.isfinite(g_hi):  # beyond the EoS's range (e.g. 1 − sμ ≤ 0): step back
                step *= 0.5
                continue
            if g_hi > 0.0:
                return brentq(g, lo, hi, xtol=1e-300)
            lo, step = hi, 2.0 * step
        raise ValueError(f"could not bracket the Hugoniot density for p = {p}")

    def f(self, p: float) -> float:
        """Velocity change across the side's wave for star pressure ``p`` (cm/s)."""
        if p > self.p0:
            rho = self.hugoniot_density(p)
            return float(np.sqrt((p - self.p0) * (1.0 / self.state.rho - 1.0 / rho)))
        if p == self.p0:
            return 0.0
        return float(self.isentrope(p).y[2, -1])


class EosRiemann(RiemannSolution):
    """Exact Riemann solution between two materials with general convex EoS."""

    def __init__(
        self,
        left: MaterialState,
        right: MaterialState,
        *,
        p_floor: float = 0.0,
        rtol: float = 1e-12,
    ) -> None:
        self._br = (_Branches(left, rtol), _Branches(right, rtol))
        bl, br = self._br
        du = right.u - left.u

        def f(p: float) -> float:
            return bl.f(p) + br.f(p) + du

        self.p_star = brentq(f, *self._bracket(f, p_floor), xtol=1e-300, rtol=1e-14)
        fl, fr = bl.f(self.p_star), br.f(self.p_star)
        self.u_star = 0.5 * (left.u + right.u) + 0.5 * (fr - fl)
        self._paths: list[OptimizeResult | None] = [None, None]
        self.left = self._wave(LEFT)
        self.right = self._wave(RIGHT)
        self.left_state = (left.rho, left.u, bl.p0, left.e)
        self.right_state = (right.rho, right.u, br.p0, right.e)

    def _bracket(self, f: Callable[[float], float], p_floor: float) -> tuple[float, float]:
        """[lo, hi] with f(lo) ≤ 0 ≤ f(hi), f monotone increasing in p."""
        bl, br = self._br
        scale = max(abs(bl.p0), abs(br.p0),
                    (bl.state.rho * bl.c0 + br.state.rho * br.c0) * abs(br.state.u - bl.state.u),
                    1e-300)
        lo, hi = max(min(bl.p0, br.p0), p_floor), max(bl.p0, br.p0)
        while f(lo) > 0.0:
            if lo - p_floor <= 1e-9 * scale:
                raise ValueError(
                    f"no star pressure above p_floor = {p_floor}: the states separate into a "
                    "cavity (vacuum) or need tension below the floor"
                )
            lo = p_floor + 0.1 * (lo - p_floor)
        step = scale
        while f(hi) < 0.0:
            hi, step = hi + step, 2.0 * step
        return lo, hi

    def _wave(self, side: int) -> Wave:
        """Wave type, star density and energy and edge speeds on ``side``."""
        b, p = self._br[side], self.p_star
        st, sign = b.state, (-1.0 if side == LEFT else 1.0)
        if p > b.p0:
            rho = b.hugoniot_density(p)
            e = st.e + 0.5 * (p + b.p0) * (1.0 / st.rho - 1.0 / rho)
            mass_flux = np.sqrt((p - b.p0) / (1.0 / st.rho - 1.0 / rho))
            speed = st.u + sign * mass_flux / st.rho
            return Wave("shock", rho, e, speed, speed)
        if p == b.p0:
            speed = st.u + sign * b.c0  # a wave of zero strength: an acoustic front, no fan
            return Wave("shock", st.rho, st.e, speed, speed)
        path = b.isentrope(p, nodes=64)
        self._paths[side] = path
        rho, e = path.y[0, -1], path.y[1, -1]
        c_star = float(st.eos.sound_speed(np.float64(rho), np.float64(e)))
        return Wave("rarefaction", rho, e, st.u + sign * b.c0, self.u_star + sign * c_star)

    def _characteristic(self, side: int, p: FloatArray, y: FloatArray) -> FloatArray:
        """u ∓ c on the isentrope of ``side`` (− for the left fan, + for the right)."""
        b = self._br[side]
        sign = -1.0 if side == LEFT else 1.0
        u = b.state.u + sign * y[2]
        return u + sign * b.state.eos.sound_speed(y[0], y[1])

    def _fan(self, side: int, xi: FloatArray) -> tuple[FloatArray, ...]:
        b, path = self._br[side], self._paths[side]
        assert path is not None  # a fan is only sampled on a rarefaction side
        lam = self._characteristic(side, path.t, path.y)  # monotone along the path
        order = np.argsort(lam)
        k = np.clip(np.searchsorted(lam[order], xi), 1, lam.size - 1)
        i0, i1 = order[k - 1], order[k]
        p_lo, p_hi = path.t[i0], path.t[i1]  # λ(p_lo) ≤ ξ ≤ λ(p_hi), one step of the path

        def mismatch(p: FloatArray, xi: FloatArray) -> FloatArray:
            return self._characteristic(side, p, path.sol(p)) - xi

        root = elementwise.find_root(mismatch, (p_lo, p_hi), args=(xi,))
        if not np.all(root.success):
            raise ValueError(f"no fan state found for xi = {xi[~root.success]}")
        p = root.x
        y = path.sol(p)
        sign = -1.0 if side == LEFT else 1.0
        return y[0], b.state.u + sign * y[2], p, y[1]


def eos_riemann(
    left: MaterialState, right: MaterialState, *, p_floor: float = 0.0, rtol: float = 1e-12
) -> EosRiemann:
    """Exact Riemann solution between two materials, each with its own convex EoS.

    ``p_floor`` (dyne/cm²) is the lowest pressure a rarefaction may reach; ``rtol`` the relative
    tolerance of the isentrope integration.
    """
    return EosRiemann(left, right, p_floor=p_floor, rtol=rtol)
