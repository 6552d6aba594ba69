"""Packed-parameter layout of every material model: model ids and index constants.

The solver's Numba kernels never see Python objects. Each material is handed to them as

* an integer EoS model id and a float64 array of length `EOS_NPARAM` (`eos_params`),
* a float64 array of length `POR_NPARAM` (`porosity_params`, all zero without porosity),
* a float64 array of length `STR_NPARAM` (`strength_params`, all zero without strength).

Arrays of one kind have the same length for every model, so the solver can stack the materials
of a scene into 2-D arrays `(n_materials, N)`. Units are CGS, temperature in eV. This file is the
one place that fixes the meaning of each slot; kernels index with these names only.
"""

from typing import Final

# ---- EoS model ids ---------------------------------------------------------------------------
IDEAL_GAS: Final = 0
STIFFENED_GAS: Final = 1
MIE_GRUNEISEN: Final = 2
TABULATED: Final = 3

EOS_NPARAM: Final = 16

# ideal gas: P = (γ − 1) ρ E, E = cv T
IG_GAMMA: Final = 0  # adiabatic index γ (−)
IG_CV: Final = 1  # specific heat, erg/(g eV)

# stiffened gas: P = (γ − 1) ρ E − γ p_inf, E = cv T + p_inf/ρ
SG_GAMMA: Final = 0  # (−)
SG_P_INF: Final = 1  # dyne/cm²
SG_CV: Final = 2  # erg/(g eV)

# Mie–Grüneisen, CTH isentrope form
MG_RHO0: Final = 0  # reference density ρ0, g/cm³
MG_CS: Final = 1  # bulk sound speed cs (Us = cs + s up), cm/s
MG_S: Final = 2  # Hugoniot slope s (−)
MG_GAMMA0: Final = 3  # Grüneisen Γ0 at ρ0 (−), Γρ = Γ0 ρ0
MG_CV: Final = 4  # specific heat, erg/(g eV)
MG_T0: Final = 5  # reference temperature T0, eV (E = 0 at ρ0, T0)
MG_A0: Final = 6  # a0..a4: coefficients of Y(μ) = Σ a_k μ^k (−), slots 6..10
MG_A1: Final = 7
MG_A2: Final = 8
MG_A3: Final = 9
MG_A4: Final = 10
MG_MU_CAP: Final = 11  # μ beyond which E_R(μ) is continued by its quadratic Taylor polynomial
MG_K0: Final = 12  # reference bulk modulus K0 = ρ0 cs², dyne/cm²

# tabulated F(ρ, T) (`tabulated`): these header slots, then the ρ grid, the T grid and 9 values
# per node from slot EOS_NPARAM on; the array is longer than EOS_NPARAM (the solver pads the
# other materials' rows to the longest, `tabulated_eos.stack_eos_params`)
TB_NR: Final = 0  # number of densities NR (−)
TB_NT: Final = 1  # number of temperatures NT (−)
TB_RHO0: Final = 2  # reference density ρ0 (Sesame 201 record), g/cm³; 0 if none
TB_K0: Final = 3  # reference bulk modulus K0 (Sesame 201 record), dyne/cm²; 0 if none

# 1 − s μ_cap: the CTH series is used for μ ≤ μ_cap = (1 − MG_CAP_MARGIN)/s
MG_CAP_MARGIN: Final = 0.1

# ---- porosity (P–α) --------------------------------------------------------------------------
NO_POROSITY: Final = -1
P_ALPHA: Final = 0

POR_NPARAM: Final = 12

PA_RHO_P: Final = 0  # porous (bulk) reference density ρ_p, g/cm³
PA_PE: Final = 1  # elastic limit Pe, dyne/cm²
PA_PS: Final = 2  # full-compaction pressure Ps, dyne/cm²
PA_N: Final = 3  # crush-curve exponent n (−)
PA_CE: Final = 4  # elastic (porous) sound speed ce at α0, cm/s
PA_ALPHA0: Final = 5  # α0 = ρ0/ρ_p (−)
PA_CS: Final = 6  # solid bulk sound speed cs, cm/s
PA_K0: Final = 7  # solid reference bulk modulus K0 = ρ0 cs², dyne/cm²
PA_RHO0: Final = 8  # solid reference density ρ0, g/cm³
PA_H_SLOPE: Final = 9  # b = (ce − cs)/(cs (α0 − 1)) in h = 1 + b (α − 1) (0 when α0 → 1)
PA_INV_K0: Final = 10  # 1/K0, cm²/dyne

# α0 − 1 below this counts as fully dense: no P–α work, α = 1 (guards α0 → 1)
ALPHA0_MIN_DISTENSION: Final = 1.0e-9
# RK4 on the elastic branch dα/dP within an update: substeps of at most this change in α
# (estimated from the slope at the start), at most ELASTIC_MAX_SUBSTEPS; a solver step that
# changes P by ~1e8 dyne/cm² takes one substep
ELASTIC_DALPHA_STEP: Final = 2.0e-3
ELASTIC_MAX_SUBSTEPS: Final = 64
# RK4 substeps of the elastic branch on the quasi-static loading curve (Hugoniot utility)
LOADING_SUBSTEPS: Final = 256

# ---- strength --------------------------------------------------------------------------------
NO_STRENGTH: Final = -1
VON_MISES: Final = 0

STR_NPARAM: Final = 4

VM_SHEAR_MODULUS: Final = 0  # G, dyne/cm²
VM_YIELD: Final = 1  # yield strength Y, dyne/cm²
VM_POISSON: Final = 2  # Poisson's ratio ν (−)

# ---- deviatoric stress components (axisymmetric r–z), order of the solver's state arrays ------
S_RR: Final = 0
S_ZZ: Final = 1
S_TT: Final = 2  # hoop (θθ) component; s_rr + s_zz + s_θθ = 0
S_RZ: Final = 3
N_STRESS: Final = 4
