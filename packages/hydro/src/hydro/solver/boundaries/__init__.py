"""The sides of the grid: ghost layers, inflow, outflow, and what crosses the sides.

`halo` (ghost-layer kernels: reflect, axis, outflow, inflow), `inflow` (the prescribed state
of inflow sides), `void_inflow` (outflow sides let only void in), `ghost_fluxes` (tangential
fluxes in the ghost cells of outflow sides), `free_surface` (receding outflow sides and `free`
sides as vacuum), `side_fluxes` (mass, energy, momentum and work through the sides).
"""
