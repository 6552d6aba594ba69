"""radiography: synthetic radiographs of axisymmetric density fields (Abel projection, noise).

Public API: `radiograph` (hydro dataset → areal density, clean and noisy radiographs),
`RadiographConfig`, the noise `PRESETS` and `COMPONENTS`, the attenuation `SPECTRA`,
`load_measured` (experimental radiograph → model detector grid), `plot_radiograph`,
`write_netcdf` / `read_netcdf`, `RadiographyInputError`, and the classical baseline
(radiograph → density without learning): `areal_density`, `TikhonovAbel`, `choose_weight`
(`radiography.inversion`) with `radiography.calibration.background_dark`.
"""

__version__ = "0.1.0"

from radiography.attenuation import SPECTRA
from radiography.config import RadiographConfig
from radiography.errors import RadiographyInputError
from radiography.figures import plot_radiograph
from radiography.inversion import TikhonovAbel, areal_density, choose_weight
from radiography.io import read_netcdf, write_netcdf
from radiography.measured import load_measured
from radiography.pipeline import radiograph
from radiography.presets import COMPONENTS, PRESETS

__all__ = [
    "COMPONENTS",
    "PRESETS",
    "SPECTRA",
    "RadiographConfig",
    "RadiographyInputError",
    "TikhonovAbel",
    "__version__",
    "areal_density",
    "choose_weight",
    "load_measured",
    "plot_radiograph",
    "radiograph",
    "read_netcdf",
    "write_netcdf",
]
