"""DeBar's kinetic-energy correction that keeps the specific internal energy from going negative.

The conservative momentum remap loses kinetic energy; `momentum.advect_velocity_*` records the
loss at every node (erg) and it is returned to the cells as heat (DeBar 1974, UCID-17366; Benson
1992, Comput. Methods Appl. Mech. Eng. 99, 235). Summed over the grid the loss is positive, but
with limited (second-order) face velocities a single node can gain kinetic energy. Here a node's
positive loss is shared equally among its four cells (DeBar's plain quarter shares), and a
negative one among the same cells in proportion to their internal energy m E, so it is taken
from the hot side of a shock and not from the cold gas ahead of it. A node gives its interior
cells the same total as the plain correction (all of it inside, half on a side, a quarter at a
corner, as the grid's kinetic energy counts that node), so total energy is conserved. A node
whose interior cells hold no internal energy (below `layout.TINY` erg) keeps a negative loss
undeposited: there is nothing to take it from (a round-off amount in a cold uniform flow, or the
underflowing foot of a shock in a solid at rest, where share / heat would overflow).
"""

from typing import Final

import numpy as np
from numba import njit, prange

from hydro.solver.grid.layout import NG, TINY
from hydro.solver.threads import row_kernel

#: Return the kinetic energy the momentum remap destroys to the cells as heat (DeBar 1974).
KINETIC_ENERGY_FIX: Final = True


@njit(cache=True, error_model="numpy", inline="always")
def _heat(density, post_vol, energy, k, j):
    return max(density[k, j] * post_vol[k, j] * energy[k, j], 0.0)


@row_kernel
def deposit_kinetic_energy_nonnegative(ke_lost, density, post_vol, energy, nr, nz):
    """Add each node's lost kinetic energy (erg) to its cells' specific energy (erg/g).

    Every node gives its interior cells the same total share as DeBar's plain correction (a
    quarter per interior cell); only a negative loss is
    split among them by their internal energy instead of equally. Branch-free loops (maxima
    and minima instead of tests) so that they vectorise.
    """
    # per node: its interior cells' share of it (a quarter each) over their heat m E, or 0
    share_per_heat = np.empty(ke_lost.shape)
    for i_k in prange(nz + 1):
        k = NG + i_k
        below, above = (1.0 if i_k > 0 else 0.0), (1.0 if i_k < nz else 0.0)
        for i_j in range(nr + 1):
            j = NG + i_j
            left, right = (1.0 if i_j > 0 else 0.0), (1.0 if i_j < nr else 0.0)
            around = (below * (left * _heat(density, post_vol, energy, k - 1, j - 1)
                               + right * _heat(density, post_vol, energy, k - 1, j))
                      + above * (left * _heat(density, post_vol, energy, k, j - 1)
                                 + right * _heat(density, post_vol, energy, k, j)))
            share = 0.25 * (below + above) * (left + right)
            # a heat below TINY (denormal: the decayed numerical foot of a shock in a cold
            # solid at rest) would make share / heat overflow to inf and inf × 0 NaN
            share_per_heat[k, j] = share / around if around > TINY else 0.0
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            gain, loss = 0.0, 0.0
            for n_k in (k, k + 1):
                for n_j in (j, j + 1):
                    lost = ke_lost[n_k, n_j]
                    gain += max(lost, 0.0)
                    loss += min(lost, 0.0) * share_per_heat[n_k, n_j]
            own = _heat(density, post_vol, energy, k, j)
            energy[k, j] += (0.25 * gain + loss * own) / (density[k, j] * post_vol[k, j])
