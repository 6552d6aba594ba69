"""Exact and semi-analytic reference solutions for verifying the hydrocode.

Everything here is independent of the solver, written in NumPy with SciPy's root finders
(`scipy.optimize.brentq`, `elementwise.find_root`) and ODE integrator (`scipy.integrate.solve_ivp`,
DOP853). Units are CGS
(g/cm³, cm/s, dyne/cm², erg/g) wherever a problem has physical units.

Riemann problems (self-similar in ξ = (x − x0)/t; ``.sample(x, t, x0)`` → :class:`Profile`
with ``rho, u, p, e, material``; ``.breakpoints(t, x0)`` gives the wave positions):

- :func:`ideal_gas_riemann` — Toro's exact solver for one ideal gas.
- :func:`stiffened_gas_riemann` — closed form for p = (γ − 1)ρe − γp∞, a (γ, p∞) per side.
- :func:`eos_riemann` — any convex EoS given as vectorised ``pressure(rho, e)`` and
  ``sound_speed(rho, e)`` callables, a different material on each side (e.g. Mie–Grüneisen
  steel against aluminium): Rankine–Hugoniot shock branch by Brent's method, isentrope
  rarefaction branch by adaptive Dormand–Prince integration.

Converging and blast waves (radially symmetric; ``.sample(r, t)``):

- :class:`Noh` — Noh's implosion, planar / cylindrical / spherical.
- :class:`Sedov` — Sedov–Taylor point, line or plane blast, energy constant ``alpha`` and
  profiles from the similarity ODEs.

Planar pistons and impacts with porosity and strength (uniform states between plane shocks;
``.sample(z, t, z0, direction, frame_velocity)`` → :class:`TrainProfile`):

- :func:`porous_piston` — precursor + compaction shock into P–α material; :func:`release_alpha`.
- :func:`elastic_plastic_piston` — elastic precursor (HEL) + plastic shock, von Mises;
  :func:`hugoniot_elastic_limit`, :func:`merge_velocity`.
- :func:`planar_impact` — impedance match of a flyer and a target, each with its own waves.

Comparison helpers: :func:`cell_averages`, :func:`cell_averages_rz` (Gauss quadrature per cell,
volume-weighted in cylindrical and spherical geometry, cells split at known discontinuities),
:func:`error_norms`, :func:`error_norms_rz` → :class:`ErrorNorms` (``l1``, ``linf``).

Physics, conventions and references: ``packages/hydro/docs/exact_solutions.md``.
"""

from hydro.exact.elastic_plastic import (
    ElasticPlasticPiston,
    HugoniotElasticLimit,
    elastic_plastic_piston,
    hugoniot_elastic_limit,
    merge_velocity,
)
from hydro.exact.impact import PlanarImpact, piston_train, planar_impact
from hydro.exact.noh import Noh, NohProfile
from hydro.exact.norms import (
    ErrorNorms,
    cell_averages,
    cell_averages_rz,
    error_norms,
    error_norms_rz,
)
from hydro.exact.piston import PorousPiston, porous_piston, release_alpha
from hydro.exact.riemann_common import PrimitiveState, Profile, RiemannSolution, Wave
from hydro.exact.riemann_eos import Eos, EosCallables, EosRiemann, MaterialState, eos_riemann
from hydro.exact.riemann_stiffened import (
    StiffenedGas,
    StiffenedGasRiemann,
    ideal_gas_riemann,
    stiffened_gas_riemann,
)
from hydro.exact.sedov import Sedov, SedovProfile
from hydro.exact.shock_train import Front, PlaneState, ShockTrain, TrainProfile

__all__ = [
    "ElasticPlasticPiston",
    "Eos",
    "EosCallables",
    "EosRiemann",
    "ErrorNorms",
    "Front",
    "HugoniotElasticLimit",
    "MaterialState",
    "Noh",
    "NohProfile",
    "PlanarImpact",
    "PlaneState",
    "PorousPiston",
    "PrimitiveState",
    "Profile",
    "RiemannSolution",
    "Sedov",
    "SedovProfile",
    "ShockTrain",
    "StiffenedGas",
    "StiffenedGasRiemann",
    "TrainProfile",
    "Wave",
    "cell_averages",
    "cell_averages_rz",
    "elastic_plastic_piston",
    "eos_riemann",
    "error_norms",
    "error_norms_rz",
    "hugoniot_elastic_limit",
    "ideal_gas_riemann",
    "merge_velocity",
    "piston_train",
    "planar_impact",
    "porous_piston",
    "release_alpha",
    "stiffened_gas_riemann",
]
