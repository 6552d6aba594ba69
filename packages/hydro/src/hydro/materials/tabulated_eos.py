"""`TabulatedEos`: the parameter object of a (ρ, T) table, its packing and its range errors.

Scene TOML (relative paths resolve against the scene file's directory):

    eos = { model = "table", path = "al.ses", material_id = 3719 }

`material_id` may be left out when the file holds one material. The table's 201 record (ρ0,
K0) makes it a solid: it can carry P–α porosity and strength, with cs = √(K0/ρ0) in the P–α
elastic law and the shear modulus. The interpolant and the e → T inversion: `tabulated`; the
nodal data: `table_build`; the file format: `sesame`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from hydro.materials import layout as L
from hydro.materials import tabulated as tab
from hydro.materials.parameters import _EosMethods
from hydro.materials.sesame import SesameTable, read_sesame
from hydro.materials.table_build import consistency, node_data


class TableRangeError(ValueError):
    """A state outside a table: `material`, `variable` ("density", "temperature", "specific
    energy", "pressure"), `value` and the table's `bounds` of that variable."""

    def __init__(self, material: str, variable: str, value: float, bounds: tuple[float, float],
                 unit: str) -> None:
        self.material = material
        self.variable = variable
        self.value = value
        self.bounds = bounds
        super().__init__(f"material {material!r}: {variable} {value:.6g} {unit} outside its "
                         f"table [{bounds[0]:.6g}, {bounds[1]:.6g}] {unit}")


@dataclass(frozen=True, eq=False)
class TabulatedEos(_EosMethods):
    """A tabulated EoS (`tabulated`): a `SesameTable` and where it came from."""

    table: SesameTable
    path: str = ""
    packed: np.ndarray = field(init=False, repr=False)

    model_id: ClassVar[int] = L.TABULATED
    model: ClassVar[str] = "table"

    def __post_init__(self) -> None:
        t = self.table
        data = node_data(t.rho, t.t, t.p, t.e)
        packed = np.zeros(L.EOS_NPARAM + t.rho.size + t.t.size + data.size)
        packed[L.TB_NR] = t.rho.size
        packed[L.TB_NT] = t.t.size
        packed[L.TB_RHO0] = t.rho0 or 0.0
        packed[L.TB_K0] = t.k0 or 0.0
        packed[L.EOS_NPARAM:L.EOS_NPARAM + t.rho.size] = t.rho
        packed[L.EOS_NPARAM + t.rho.size:L.EOS_NPARAM + t.rho.size + t.t.size] = t.t
        packed[L.EOS_NPARAM + t.rho.size + t.t.size:] = data.ravel()
        packed.flags.writeable = False
        object.__setattr__(self, "packed", packed)

    @classmethod
    def from_file(cls, path: str | Path, material_id: int | None = None) -> TabulatedEos:
        """Read table 301 (and 201) of `material_id` from the Sesame ASCII file `path`."""
        return cls(read_sesame(path, material_id), path=str(path))

    def pack(self) -> np.ndarray:
        return self.packed

    @property
    def material_id(self) -> int:
        return self.table.material_id

    @property
    def reference_density(self) -> float | None:
        """ρ0 of the 201 record, g/cm³ (None without one: not a solid)."""
        return self.table.rho0 if self.table.rho0 and self.table.k0 else None

    @property
    def rho0(self) -> float | None:
        return self.reference_density

    @property
    def bulk_modulus(self) -> float | None:
        """K0 of the 201 record, dyne/cm²."""
        return self.table.k0 if self.reference_density else None

    @property
    def cs(self) -> float | None:
        """Bulk sound speed cs = √(K0/ρ0), cm/s."""
        if self.reference_density is None:
            return None
        return math.sqrt(self.table.k0 / self.table.rho0)

    def free_energy(self, rho: float, t: float) -> tuple[float, ...]:
        """(F, F_ρ, F_T, F_ρρ, F_ρT, F_TT) of the interpolant (erg/g and its derivatives)."""
        return tab.free_energy(self.packed, float(rho), float(t))

    def check(self, material: str, rho: float, e: float) -> None:
        """Raise `TableRangeError` (naming `material`) if (ρ, E) lies outside the table: ρ off
        the density grid or E above the last isotherm (below the first is the cold
        continuation, `tabulated`)."""
        t = self.table
        if not t.rho[0] <= rho <= t.rho[-1]:
            raise TableRangeError(material, "density", rho, (t.rho[0], t.rho[-1]), "g/cm³")
        e_hi = float(self.energy_from_temperature(rho, t.t[-1]))
        if not e <= e_hi:
            raise TableRangeError(material, f"specific energy (at density {rho:.6g} g/cm³)", e,
                                  (-math.inf, e_hi), "erg/g")

    def consistency(self) -> float:
        """How far the file's P and E are from deriving from one F: the Maxwell relation
        ρ² ∂E/∂ρ|_T = P − T ∂P/∂T|_ρ at the nodes (`table_build.consistency`; relative to
        max |P|)."""
        t = self.table
        return consistency(t.rho, t.t, t.p, t.e)


def stack_eos_params(materials) -> np.ndarray:
    """(n_materials, N) packed EoS rows, each padded with zeros to the longest (a table's
    row is longer than `layout.EOS_NPARAM`; without a table N = EOS_NPARAM)."""
    rows = [np.asarray(m.eos_params) for m in materials]
    width = max(r.size for r in rows)
    out = np.zeros((len(rows), width))
    for k, r in enumerate(rows):
        out[k, :r.size] = r
    return out


def explain(name: str, material, rho: float, e: float, alpha: float = 1.0) -> str | None:
    """Why a table material's state (ρ, E, α) is outside its table: the `TableRangeError`
    text, or None if the material is not tabulated or the state is inside its table."""
    if not isinstance(material.eos, TabulatedEos):
        return None
    try:
        material.eos.check(name, alpha * rho, e)
    except TableRangeError as error:
        return str(error)
    return None
