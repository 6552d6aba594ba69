"""The staggered grid and what lives on it: index layout, mesh, state arrays, initial state.

`layout` (array layout, boundary kinds, sides, geometry ids), `mesh` (cell volumes and face
areas), `state` (bulk arrays of one step), `mixed_state` (per-material arrays of a
multi-material run), `initial` (the scene's regions painted onto the cells), `alloc` (array
allocation without 4 KiB aliasing).
"""
