"""Stage `generate`: the dataset, made by `workflows/generate.py` exactly as a user runs it.

The study's dataset section (a datagen config and its overrides) is resolved into
`OUT/generate/dataset.yaml`; locally the stage runs `generate.py run dataset.yaml --out
OUT/generate/data` (its process pool, its progress bar, its resume), at cluster scale it
writes the SLURM array script and the merge and check commands instead of running them.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from .config import StudyConfig

WORKFLOWS = Path(__file__).resolve().parent.parent


def dataset_document(config: StudyConfig) -> dict[str, Any]:
    """The resolved datagen config (its canonical dict), validated by datagen itself."""
    from datagen.config import load_config

    return load_config(config.dataset.config, config.dataset.set).to_dict()


def data_dir(out: Path) -> Path:
    return out / "generate" / "data"


def shard_dir(out: Path) -> Path:
    return data_dir(out) / "shards"


def write_dataset_config(config: StudyConfig, out: Path) -> Path:
    """`OUT/generate/dataset.yaml` (written only if its content changes)."""
    import yaml

    path = out / "generate" / "dataset.yaml"
    text = yaml.safe_dump(dataset_document(config), sort_keys=True)
    if not path.is_file() or path.read_text() != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".yaml.tmp")
        tmp.write_text(text)
        tmp.replace(path)
    return path


def commands(config: StudyConfig, out: Path) -> list[list[str]]:
    """The commands of this stage: one local run, or N SLURM parts, a merge and a check."""
    script = str(WORKFLOWS / "generate.py")
    dataset = str(out / "generate" / "dataset.yaml")
    target = str(data_dir(out))
    cluster = config.dataset.cluster
    if cluster:
        parts = int(cluster.get("parts", 1))
        runs = [[sys.executable, script, "run", dataset, "--out", target, "--shard", str(i),
                 "--of", str(parts), "--no-progress"] for i in range(parts)]
        return [*runs, [sys.executable, script, "merge", target],
                [sys.executable, script, "check", target]]
    run = [sys.executable, script, "run", dataset, "--out", target]
    if config.dataset.workers:
        run += ["--workers", str(config.dataset.workers)]
    return [run]


def slurm_script(config: StudyConfig, out: Path) -> str:
    """A SLURM array script running every part of a cluster-scale dataset."""
    cluster = config.dataset.cluster or {}
    parts = int(cluster.get("parts", 1))
    cpus = int(cluster.get("cpus_per_task", 32))
    hours = int(cluster.get("hours", 12))
    dataset, target = out / "generate" / "dataset.yaml", data_dir(out)
    return "\n".join([
        "#!/bin/bash",
        f"#SBATCH --array=0-{parts - 1} --cpus-per-task={cpus} --time={hours}:00:00",
        f"python {WORKFLOWS / 'generate.py'} run {dataset} --out {target} "
        f"--shard $SLURM_ARRAY_TASK_ID --of {parts} --no-progress",
        f"# then, once every part is done: python {WORKFLOWS / 'generate.py'} merge {target}"
        f" && python {WORKFLOWS / 'generate.py'} check {target}",
        "",
    ])


def summary(out: Path) -> dict[str, Any]:
    """Samples and failures from the dataset's merged manifest."""
    manifest = json.loads((data_dir(out) / "manifest.json").read_text())
    return {"n_samples": manifest["n_samples"], "n_stored": manifest["n_stored"],
            "n_failed": manifest["n_failed"], "n_shards": len(manifest["shards"])}
