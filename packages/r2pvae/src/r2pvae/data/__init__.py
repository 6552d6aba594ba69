"""Dataset shards: schema and writer, lazy reader, input normalisation, Lightning DataModule.

The schema, the writer and the normalisation need only h5py and NumPy; `ShardDataset` and
`ShardDataModule` (torch, pytorch_lightning) are imported on first use, so the dataset
generator and `generate.py check` never load torch.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from r2pvae.data.normalization import DENSITY_SCALE, T_FLOOR, normalize_input
from r2pvae.data.schema import (
    SCHEMA_VERSION,
    Sample,
    SchemaError,
    ShardLayout,
    ShardWriter,
    validate_shard,
    write_shard,
)

if TYPE_CHECKING:
    from r2pvae.data.datamodule import ShardDataModule
    from r2pvae.data.dataset import ShardDataset

_LAZY = {"ShardDataModule": "r2pvae.data.datamodule", "ShardDataset": "r2pvae.data.dataset"}

__all__ = [
    "DENSITY_SCALE", "SCHEMA_VERSION", "T_FLOOR", "Sample", "SchemaError", "ShardDataModule",
    "ShardDataset", "ShardLayout", "ShardWriter", "normalize_input", "validate_shard",
    "write_shard",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
