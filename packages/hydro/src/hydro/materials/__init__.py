"""Material models of hydro: EoS, P–α porosity, von Mises strength, Hugoniots.

Parameter classes (`IdealGas`, `StiffenedGas`, `MieGruneisen`, `TabulatedEos`, `PAlpha`,
`VonMises`, `Material`) validate themselves and pack into float64 arrays laid out in
`layout`; the solver's Numba kernels call the point functions of `eos`, `porosity` and
`strength` with those arrays and integer model ids. `hugoniot` computes shock states and
impedance matches; `sesame` reads and writes Sesame ASCII tables (`tabulated`: their
interpolant). Units CGS, temperature in eV. See docs/materials.md for the physics and the
choices made.
"""

from hydro.materials import eos, layout, porosity, strength
from hydro.materials.errors import ParameterError
from hydro.materials.hugoniot import (
    HugoniotState,
    ImpedanceMatch,
    hugoniot_curve,
    hugoniot_state,
    impedance_match,
    precursor_state,
    two_wave_state,
)
from hydro.materials.material import Material
from hydro.materials.parameters import (
    EOS_MODELS,
    POROSITY_MODELS,
    ROOM_TEMPERATURE_EV,
    STRENGTH_MODELS,
    IdealGas,
    MieGruneisen,
    PAlpha,
    StiffenedGas,
    VonMises,
    y_coefficients,
)
from hydro.materials.sesame import SesameError, SesameTable, read_sesame, tabulate, write_sesame
from hydro.materials.tabulated_eos import TableRangeError, TabulatedEos

__all__ = [
    "EOS_MODELS",
    "POROSITY_MODELS",
    "ROOM_TEMPERATURE_EV",
    "STRENGTH_MODELS",
    "HugoniotState",
    "IdealGas",
    "ImpedanceMatch",
    "Material",
    "MieGruneisen",
    "PAlpha",
    "ParameterError",
    "SesameError",
    "SesameTable",
    "StiffenedGas",
    "TableRangeError",
    "TabulatedEos",
    "VonMises",
    "eos",
    "hugoniot_curve",
    "hugoniot_state",
    "impedance_match",
    "layout",
    "porosity",
    "precursor_state",
    "read_sesame",
    "strength",
    "tabulate",
    "two_wave_state",
    "write_sesame",
    "y_coefficients",
]
