"""`Material`: one named material of a scene, cross-validated, with its packed arrays.

A material is an EoS plus optional P–α porosity and optional von Mises strength, and an optional
tension limit P_min (dyne/cm², ≤ 0; −inf for no cutoff; None: the solver's default,
`hydro.solver.cell_physics.tension.default_tension_limit`). Porosity and
strength need a solid reference state (ρ0, cs), so they require the Mie–Grüneisen EoS or a
table with a 201 record (`TabulatedEos`, cs = √(K0/ρ0)). The
cross-constraints ρ_p < ρ0 and ce ≤ cs are checked here and reported with dotted fields
(``"porosity.rho_p"``, ``"porosity.ce"``). ce = cs is legal (no elastic pore collapse).

Initial state (DESIGN): P = 0, E = 0 at the reference density; the porous material starts at
ρ_p with α = α0 = ρ0/ρ_p, so its solid is at ρ0.
"""

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np

from hydro.materials import layout as L
from hydro.materials.errors import ParameterError
from hydro.materials.parameters import (
    IdealGas,
    MieGruneisen,
    PAlpha,
    StiffenedGas,
    VonMises,
)
from hydro.materials.tabulated_eos import TabulatedEos

_EOS_TYPES = (IdealGas, StiffenedGas, MieGruneisen, TabulatedEos)


def _is_solid(eos) -> bool:
    """Whether `eos` has a solid reference state (ρ0, cs)."""
    return isinstance(eos, MieGruneisen) or (isinstance(eos, TabulatedEos)
                                             and eos.reference_density is not None)


@dataclass(frozen=True)
class Material:
    """A named material: `eos`, optional `porosity` (`PAlpha`), optional `strength` (`VonMises`),
    optional `tension_limit` (dyne/cm², ≤ 0, −inf: no cutoff; None: the solver's default)."""

    name: str
    eos: IdealGas | StiffenedGas | MieGruneisen | TabulatedEos
    porosity: PAlpha | None = None
    strength: VonMises | None = None
    tension_limit: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError("name", self.name, "must be a non-empty string")
        if not isinstance(self.eos, _EOS_TYPES):
            raise ParameterError("eos", self.eos, "must be an EoS parameter object")
        if self.porosity is not None:
            self._check_porosity()
        if self.strength is not None:
            if not isinstance(self.strength, VonMises):
                raise ParameterError("strength", self.strength, "must be a VonMises object")
            if not _is_solid(self.eos):
                raise ParameterError("strength", self.strength.model, _NEEDS_SOLID)
        if self.tension_limit is not None:
            self._check_tension_limit()

    def _check_tension_limit(self) -> None:
        p_min = self.tension_limit
        if isinstance(p_min, bool) or not isinstance(p_min, Real) or math.isnan(p_min):
            raise ParameterError("tension_limit", p_min, 'must be a number ≤ 0 or "none"')
        if p_min > 0.0:
            raise ParameterError("tension_limit", p_min,
                                 "a tension limit is a pressure ≤ 0 (dyne/cm²)")
        object.__setattr__(self, "tension_limit", float(p_min))

    def _check_porosity(self) -> None:
        por = self.porosity
        if not isinstance(por, PAlpha):
            raise ParameterError("porosity", por, "must be a PAlpha object")
        if not _is_solid(self.eos):
            raise ParameterError("porosity", por.model, _NEEDS_SOLID)
        if por.rho_p >= self.eos.rho0:
            raise ParameterError("porosity.rho_p", por.rho_p, f"must be < rho0 = {self.eos.rho0!r}")
        if por.ce > self.eos.cs:
            raise ParameterError("porosity.ce", por.ce, f"must be ≤ cs = {self.eos.cs!r}")

    @property
    def reference_density(self) -> float | None:
        """Initial (bulk) density, g/cm³: ρ_p if porous, else ρ0; None for the gases."""
        if self.porosity is not None:
            return self.porosity.rho_p
        return self.eos.reference_density

    @property
    def initial_alpha(self) -> float:
        """α0 = ρ0/ρ_p for a porous material, 1 otherwise."""
        return self.porosity.alpha0(self.eos) if self.porosity is not None else 1.0

    @property
    def eos_id(self) -> int:
        return self.eos.model_id

    @property
    def eos_params(self) -> np.ndarray:
        """Packed EoS parameters, float64[`layout.EOS_NPARAM`]."""
        return self.eos.pack()

    @property
    def porosity_id(self) -> int:
        """`layout.P_ALPHA`, or `layout.NO_POROSITY`."""
        return L.NO_POROSITY if self.porosity is None else self.porosity.model_id

    @property
    def porosity_params(self) -> np.ndarray:
        """Packed P–α parameters, float64[`layout.POR_NPARAM`] (zeros without porosity)."""
        if self.porosity is None:
            return np.zeros(L.POR_NPARAM)
        return self.porosity.pack(self.eos)

    @property
    def strength_id(self) -> int:
        """`layout.VON_MISES`, or `layout.NO_STRENGTH`."""
        return L.NO_STRENGTH if self.strength is None else self.strength.model_id

    @property
    def strength_params(self) -> np.ndarray:
        """Packed strength parameters, float64[`layout.STR_NPARAM`] (zeros without strength)."""
        if self.strength is None:
            return np.zeros(L.STR_NPARAM)
        return self.strength.pack(self.eos)


_NEEDS_SOLID = ("needs a solid EoS with a reference state (model 'mie_gruneisen', or 'table' "
                "with a 201 record)")
