"""What the materials do in their cells: EoS, P–α porosity, von Mises strength, tension cutoff.

EoS: `eos_update` (P and c of a material's cells, every model), `table_check` (a tabulated
material outside its table stops the run). Porosity: `porosity_step` (the plug-in the step
calls), `porous_update` (α with the pressure, fixed-α EoS), `alpha_remap` (α with its material
through the remap). Strength: `strength` (the plug-in), `strength_kernels` (strain rates, stress
update, work, node forces), `strength_remap` (the deviator with its material). `tension` (spall:
the tension cutoff).
"""
