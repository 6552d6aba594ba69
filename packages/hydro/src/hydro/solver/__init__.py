"""The Lagrange-remap solver: staggered-grid Lagrangian step, split van Leer remap.

`Simulation` is the step and time loop every run shares; `SingleMaterialSimulation` runs a
single-material scene (no interface code); `MultiMaterialSimulation` runs scenes with several
materials or void (mixed-cell closure, Youngs PLIC remap); `build_simulation` picks one for a
scene, and `hydro.run` wraps it into the output dataset.
Errors: `SolverError` (a run that cannot go on) and `UnsupportedSceneError` (a capability still
missing). Algorithm, coefficients and verification: docs/solver.md.

Folders, one part of the step each: `grid` (layout, mesh, state, initial state), `lagrange`
(PdV, acceleration, viscosity, time step), `remap` (cell and node remap, PLIC interfaces),
`cell_physics` (EoS, porosity, strength, tension cutoff), `boundaries` (ghost layers, inflow,
outflow, what crosses the sides). `simulation`, `single`, `multi` and `build` hold the runs
themselves.
"""

from hydro.solver.build import build_simulation
from hydro.solver.errors import SolverError, UnsupportedSceneError
from hydro.solver.multi import MultiMaterialSimulation
from hydro.solver.simulation import RunStats, Simulation
from hydro.solver.single import SingleMaterialSimulation

__all__ = ["MultiMaterialSimulation", "RunStats", "Simulation", "SingleMaterialSimulation",
           "SolverError", "UnsupportedSceneError", "build_simulation"]
