"""Work-array allocation that avoids 4 KiB aliasing between the arrays of one kernel.

Large NumPy arrays come from the allocator page-aligned (all at the same offset modulo 4096
bytes). A kernel that reads a[k, j] and writes b[k, j] of equal shape then makes every load
look like it depends on the store before it (the CPU compares the low 12 address bits): on
this machine a masked EoS loop ran 17× slower with freshly allocated outputs than with copies
at other offsets. `zeros` carves all arrays of a state from one buffer and starts each at a
different cache-line offset modulo 4096.
"""

from __future__ import annotations

import numpy as np

_PAGE = 4096  # bytes
_STAGGER = 5 * 64  # bytes between the page offsets of consecutive arrays (5 cache lines)


def zeros(shapes: dict[str, tuple[int, ...]]) -> dict[str, np.ndarray]:
    """Zeroed, C-contiguous float64 arrays of the given shapes, each at its own page offset."""
    starts, end = {}, 0
    for i, (name, shape) in enumerate(shapes.items()):
        base = -(-end // _PAGE) * _PAGE  # next page boundary, in bytes
        starts[name] = base + (i * _STAGGER) % _PAGE
        end = starts[name] + 8 * int(np.prod(shape))
    buffer = np.zeros(end // 8 + 1)
    return {name: buffer[starts[name] // 8: starts[name] // 8 + int(np.prod(shape))].reshape(shape)
            for name, shape in shapes.items()}
