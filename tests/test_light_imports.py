"""The dataset generator and the shard schema do not import torch or pytorch_lightning.

`generate.py check` and a config typo took 10–20 s because `r2pvae.data` pulled in torch and
Lightning; the schema, the writer and the generator need neither.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

WORKFLOWS = Path(__file__).resolve().parent.parent / "workflows"
HEAVY = ("torch", "pytorch_lightning", "lightning_fabric")


def imported_after(statements: str) -> set[str]:
    code = (f"import sys; sys.path.insert(0, {str(WORKFLOWS)!r}); {statements}; "
            "print(' '.join(sorted({m.split('.')[0] for m in sys.modules})))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=120, check=True)
    return set(result.stdout.split())


@pytest.mark.parametrize("statements", [
    "import r2pvae.data; from r2pvae.data import ShardWriter, validate_shard, SCHEMA_VERSION",
    "import datagen.check, datagen.config, datagen.store",
    "import datagen.generate",
])
def test_schema_and_generator_import_without_torch(statements):
    assert not imported_after(statements) & set(HEAVY)


def test_the_lazy_names_of_r2pvae_data_still_resolve():
    import r2pvae.data
    from r2pvae.data.dataset import ShardDataset

    assert r2pvae.data.ShardDataset is ShardDataset
    assert "ShardDataModule" in r2pvae.data.__all__
    with pytest.raises(AttributeError, match="NoSuchThing"):
        r2pvae.data.NoSuchThing  # noqa: B018
