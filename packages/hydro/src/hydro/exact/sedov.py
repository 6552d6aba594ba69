"""Sedov–Taylor point blast in a uniform cold gas: self-similar solution by direct integration.

An energy E is released at t = 0 at the origin (a plane, a line or a point: geometry index
ν = 1, 2, 3) of an ideal gas of adiabatic index γ, uniform density ρ0 and zero pressure. The
shock radius is

    R(t) = (E t² / (α ρ0))^(1/(ν+2)),     Ṙ = δ R/t,  δ = 2/(ν + 2),

and behind it, with λ = r/R ∈ [0, 1],

    ρ = ρ0 G(λ),   u = Ṙ λ W(λ),   p = ρ0 Ṙ² P(λ).

Substituting into the Euler equations (continuity, momentum, entropy along particle paths) and
writing s = ln λ, κ = (δ − 1)/δ = −ν/2, gives the autonomous system

    L  = [ (mW(W − 1) − κW) / Y + 2κ/(W − 1) ] / (γ − (W − 1)²/Y),    Y = P/(G λ²),
    dW/ds = −(m + 1) W − (W − 1) L,   d ln G/ds = L,   d ln P/ds = γ L − 2κ/(W − 1),

(m = ν − 1) started from the strong-shock jump conditions at λ = 1,
W = P = 2/(γ + 1), G = (γ + 1)/(γ − 1), and integrated inward with SciPy's adaptive
Dormand–Prince 8(5,3) integrator (`solve_ivp`, DOP853). In these variables the centre is a
fixed point (W → 1/γ, P → const, G ∝ λ^(ν/(γ−1))), a saddle: the integration stops where the
path is closest to it (|W − 1/γ| ≲ 1e-9 for 1.1 ≤ γ ≤ 5/3, ≤ 1e-6 required) and the core
power laws take over inside. Along the way it accumulates the energy and mass integrals

    α = δ² σ_ν ∫₀¹ (½ G λ² W² + P/(γ − 1)) λ^m dλ,    ∫₀¹ G λ^m dλ = 1/ν (mass check),

with σ_ν = 2, 2π, 4π: E is the total energy — per unit area for the planar blast (both sides of
the plane; a half-space blast against a reflecting wall with E/2 on its side has the same R),
per unit length for the line blast. The part of the integrals inside the end of the path is
added in its limiting power-law form.

The solution also obeys Sedov's energy first integral (no energy flux through any similarity
surface), Y = (γ − 1)(1 − W) W²/(2(γW − 1)); the tests use it as an independent check.

At the centre the density vanishes and the specific internal energy diverges (e ∝ λ^(−ν/(γ−1)),
the hot, evacuated core); ρ, u and p are finite everywhere.

References: L. I. Sedov, *Similarity and Dimensional Methods in Mechanics* (1959), ch. IV;
G. I. Taylor, Proc. R. Soc. A 201 (1950) 159; J. R. Kamm & F. X. Timmes, "On efficient
generation of numerically robust Sedov solutions", LA-UR-07-2849 (2007) (tables of α);
Ya. B. Zel'dovich & Yu. P. Raizer, *Physics of Shock Waves* (1967), ch. I §25.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import OdeSolution, solve_ivp

FloatArray = NDArray[np.float64]
SedovGeometry = Literal["planar", "cylindrical", "spherical"]
_NU: dict[str, int] = {"planar": 1, "cylindrical": 2, "spherical": 3}
_SIGMA: dict[int, float] = {1: 2.0, 2: 2.0 * np.pi, 3: 4.0 * np.pi}
_S_MIN = np.log(1e-10)  # innermost similarity coordinate ever integrated, s = ln λ
_CORE_TOLERANCE = 1e-6  # largest |W − 1/γ| accepted where the core power laws take over
# components of the integrated state
_W, _LNG, _LNP, _EKIN, _EINT, _MASS = range(6)


@dataclass(frozen=True)
class SedovProfile:
    """Sampled Sedov solution: ``rho``, ``u`` (radial), ``p``, ``e`` arrays (e = ∞ at r = 0)."""

    rho: FloatArray
    u: FloatArray
    p: FloatArray
    e: FloatArray


@dataclass(frozen=True)
class _Path:
    """The integrated trajectory: its last node ``s_end``, ``y_end`` and its dense output."""

    s_end: float
    y_end: FloatArray
    dense: OdeSolution


@dataclass(frozen=True)
class Sedov:
    """Sedov–Taylor blast of energy ``energy`` in gas ``gamma``, density ``rho0``.

    ``energy`` is erg (spherical), erg/cm (cylindrical) or erg/cm² (planar, both sides).
    """

    geometry: SedovGeometry = "spherical"
    gamma: float = 1.4
    energy: float = 1.0
    rho0: float = 1.0
    _path: _Path = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.geometry not in _NU:
            raise ValueError(f"geometry must be one of {sorted(_NU)}, got {self.geometry!r}")
        if not (np.isfinite(self.gamma) and self.gamma > 1.0):
            raise ValueError(f"gamma must exceed 1, got {self.gamma}")
        for name in ("energy", "rho0"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} must be positive and finite, got {value}")
        object.__setattr__(self, "_path", self._integrate())

    def _integrate(self) -> _Path:
        """Integrate inward from the shock until the core fixed point W = 1/γ is reached.

        The centre is a saddle of the system: the Sedov trajectory is the one that ends on it,
        and round-off excites the other branch, which grows like λ^(−ν) inward. The integration
        therefore goes in chunks of Δs = 0.5 (`scipy.integrate.solve_ivp`, DOP853) and keeps the
        path up to the node closest to the fixed point; inside, the core power laws hold to that
        node's accuracy.
        """
        g = self.gamma
        y = np.array([2.0 / (g + 1.0), np.log((g + 1.0) / (g - 1.0)), np.log(2.0 / (g + 1.0)),
                      0.0, 0.0, 0.0])
        chunks = []
        s, best = 0.0, np.inf
        while s > _S_MIN:
            s_next = max(s - 0.5, _S_MIN)
            with np.errstate(all="ignore"):  # a diverging core branch is detected below
                chunk = solve_ivp(self._rhs, (s, s_next), y, method="DOP853", rtol=1e-12,
                                  atol=1e-14, max_step=0.05, first_step=5e-4, dense_output=True)
            if not (chunk.success and np.all(np.isfinite(chunk.y[:, -1]))):
                break
            chunks.append(chunk)
            s, y = s_next, chunk.y[:, -1]
            deviation = abs(y[_W] - 1.0 / g)
            if deviation > 10.0 * best:
                break
            best = min(best, deviation)
        t = np.concatenate([chunks[0].t] + [c.t[1:] for c in chunks[1:]])
        ys = np.concatenate([chunks[0].y] + [c.y[:, 1:] for c in chunks[1:]], axis=1)
        dense = OdeSolution(t, [piece for c in chunks for piece in c.sol.interpolants])
        end = int(np.argmin(np.abs(ys[_W] - 1.0 / g))) + 1
        if abs(ys[_W, end - 1] - 1.0 / g) > _CORE_TOLERANCE:
            raise ValueError(
                f"the Sedov integration for gamma={g}, geometry={self.geometry!r} did not reach "
                f"the core fixed point W = 1/gamma (closest |W - 1/gamma| = "
                f"{abs(ys[_W, end - 1] - 1.0 / g):.1e}); very stiff gases are not supported"
            )
        return _Path(float(t[end - 1]), ys[:, end - 1], dense)

    @property
    def nu(self) -> int:
        """Geometry index ν: 1 planar, 2 cylindrical, 3 spherical."""
        return _NU[self.geometry]

    @property
    def delta(self) -> float:
        """Expansion exponent δ = 2/(ν + 2): R ∝ t^δ."""
        return 2.0 / (self.nu + 2.0)

    def _rhs(self, s: FloatArray, y: FloatArray) -> FloatArray:
        g, nu = self.gamma, self.nu
        m, kappa = nu - 1, -0.5 * nu
        w, lng, lnp = y[_W], y[_LNG], y[_LNP]
        lam = np.exp(s)
        inv_y = np.exp(lng - lnp + 2.0 * s)  # 1/Y = G λ²/P, → 0 at the centre
        wm1 = w - 1.0
        ell = ((m * w * wm1 - kappa * w) * inv_y + 2.0 * kappa / wm1) / (g - wm1**2 * inv_y)
        gg, pp = np.exp(lng), np.exp(lnp)
        lam_nu = lam**nu  # dλ λ^m = λ^ν ds
        return np.array([
            -(m + 1.0) * w - wm1 * ell,
            ell,
            g * ell - 2.0 * kappa / wm1,
            lam_nu * 0.5 * gg * (lam * w) ** 2,
            lam_nu * pp / (g - 1.0),
            lam_nu * gg,
        ])

    def _integrals(self) -> tuple[float, float, float]:
        """(kinetic, internal, mass) similarity integrals over 0 ≤ λ ≤ 1, with the core tail."""
        y = self._path.y_end
        lam, nu, g = np.exp(self._path.s_end), self.nu, self.gamma
        gg, pp = np.exp(y[_LNG]), np.exp(y[_LNP])
        exp_g = nu / (g - 1.0)  # G ∝ λ^(ν/(γ−1)) inside the core
        tail_int = pp / (g - 1.0) * lam**nu / nu  # P ≈ const
        tail_mass = gg * lam**nu / (nu + exp_g)
        tail_kin = 0.5 * gg * (lam * y[_W]) ** 2 * lam**nu / (nu + exp_g + 2.0)
        # the path runs from s = 0 to s < 0, so its accumulated integrals carry a minus sign
        return (-y[_EKIN] + tail_kin, -y[_EINT] + tail_int, -y[_MASS] + tail_mass)

    @property
    def alpha(self) -> float:
        """Energy constant α in E = α ρ0 R^(ν+2)/t² (dimensionless)."""
        kin, internal, _ = self._integrals()
        return self.delta**2 * _SIGMA[self.nu] * (kin + internal)

    @property
    def mass_integral(self) -> float:
        """∫₀¹ G λ^(ν−1) dλ; mass conservation requires 1/ν."""
        return self._integrals()[2]

    @property
    def xi0(self) -> float:
        """ξ0 = α^(−1/(ν+2)) in R = ξ0 (E t²/ρ0)^(1/(ν+2))."""
        return self.alpha ** (-1.0 / (self.nu + 2.0))

    def shock_radius(self, t: float) -> float:
        """R(t) in cm for t in s."""
        _check_time(t)
        return (self.energy * t**2 / (self.alpha * self.rho0)) ** (1.0 / (self.nu + 2.0))

    def shock_speed(self, t: float) -> float:
        """Ṙ(t) = δ R/t in cm/s."""
        return self.delta * self.shock_radius(t) / t

    def similarity(self, lam: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(G, W, P) at λ = r/R in [0, 1]; G = 0 and W = 1/γ at the centre."""
        lam = np.atleast_1d(np.asarray(lam, dtype=float))
        if np.any((lam < 0.0) | (lam > 1.0)):
            raise ValueError("lambda = r/R must lie in [0, 1]")
        s_min = self._path.s_end
        s = np.log(np.maximum(lam, np.exp(s_min)))
        y = self._path.dense(s) if s.size else np.empty((len(self._path.y_end), 0))
        gg, w, pp = np.exp(y[_LNG]), y[_W], np.exp(y[_LNP])
        core = lam < np.exp(s_min)
        if np.any(core):  # inside the integrated path: the limiting power laws of the centre
            ratio = lam[core] / np.exp(s_min)
            gg[core] = gg[core] * ratio ** (self.nu / (self.gamma - 1.0))
            w[core] = 1.0 / self.gamma
        return gg, w, pp

    def sample(self, r: ArrayLike, t: float) -> SedovProfile:
        """Exact state at distances ``r`` ≥ 0 (cm) from the origin at time ``t`` > 0 (s)."""
        r = np.atleast_1d(np.asarray(r, dtype=float))
        if np.any(r < 0.0):
            raise ValueError("r must be a distance (r >= 0)")
        radius, speed = self.shock_radius(t), self.shock_speed(t)
        rho, u, p = np.full_like(r, self.rho0), np.zeros_like(r), np.zeros_like(r)
        inside = r <= radius
        lam = r[inside] / radius
        gg, w, pp = self.similarity(lam)
        rho[inside], u[inside] = self.rho0 * gg, speed * lam * w
        p[inside] = self.rho0 * speed**2 * pp
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.where(inside, p / ((self.gamma - 1.0) * rho), 0.0)
        e[inside & (rho == 0.0)] = np.inf
        return SedovProfile(rho, u, p, e)


def _check_time(t: float) -> None:
    if not (np.isfinite(t) and t > 0.0):
        raise ValueError(f"t must be positive and finite, got {t}")
