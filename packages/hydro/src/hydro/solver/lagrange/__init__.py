"""The Lagrangian phase: PdV work, node acceleration, artificial viscosity, time step.

`lagrange` (the predictor–corrector scheme and the node mass), `lagrange_directional` (PdV and
acceleration with the viscosity as two uniaxial stresses), `mixed_lagrange` (the volume change
of mixed cells shared among materials and void), `viscosity` (quadratic + linear, limited),
`timestep` (CFL step).
"""
