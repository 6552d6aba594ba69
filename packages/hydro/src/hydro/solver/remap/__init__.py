"""The remap phase: the Lagrangian state carried back to the fixed grid, one direction a sweep.

`remap` (cell mass and energy, van Leer), `momentum` (node momentum), `kinetic_energy`
(DeBar's correction), `interface` (Youngs' PLIC reconstruction), `mixed_remap` (per-material
fluxes and update). What a material model carries through the remap (α, deviatoric stress)
lives with the model in `hydro.solver.cell_physics`.
"""
