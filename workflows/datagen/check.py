"""Check a dataset (checksums, schema, coverage) and merge the parts of a split run.

`merge(sources, dest)` gathers the part manifests of one dataset (one directory on a shared
file system, or several copied back from a cluster), copies shards into `dest` if needed,
verifies every shard and writes `dest/manifest.json`. `check(dest)` re-verifies a merged
dataset and returns the problems, each naming its shard or sample.
"""

from __future__ import annotations

import contextlib
import shutil
from collections import Counter
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from r2pvae.data.schema import SchemaError, validate_shard

from . import store
from .config import from_mapping


class DatasetError(RuntimeError):
    """A dataset fails its check or cannot be merged; the message lists every problem."""


def merge(sources: list[str | Path], dest: str | Path) -> Path:
    """Merge the parts found in `sources` into `dest/manifest.json`; raise if anything is off."""
    dest = Path(dest)
    sources = [Path(s) for s in sources]
    configs = {s: store.read_json(s / "config.json") for s in sources}
    config = from_mapping(configs[sources[0]])
    for s, c in configs.items():
        if from_mapping(c).digest() != config.digest():
            raise DatasetError(f"{s}: config differs from {sources[0]}'s")
    store.make_dirs(dest)
    if not (dest / "config.json").exists():
        store.write_json(dest / "config.json", config.to_dict())
    records, problems = _gather(sources, dest, config.digest())
    missing = sorted(set(range(config.n_shards)) - set(records))
    problems += [f"shard {k:05d}: not made by any part" for k in missing]
    manifest = _manifest(config, records)
    problems += _verify(dest, manifest)
    if problems:
        raise DatasetError("cannot merge:\n  " + "\n  ".join(problems))
    path = dest / "manifest.json"
    store.write_json(path, manifest)
    return path


def _gather(sources: list[Path], dest: Path, digest: str
            ) -> tuple[dict[int, dict[str, Any]], list[str]]:
    records: dict[int, dict[str, Any]] = {}
    problems = []
    for source in sources:
        for path in sorted((source / "parts").glob("part-*-of-*.json")):
            part = store.read_json(path)
            if part.get("config_digest") != digest:
                problems.append(f"{path}: made with another config")
                continue
            for key, record in part["shards"].items():
                k = int(key)
                if k in records:
                    problems.append(f"shard {k:05d}: in more than one part ({path})")
                    continue
                if record["file"] and source.resolve() != dest.resolve():
                    target = dest / record["file"]
                    tmp = target.with_name(target.name + ".tmp")
                    shutil.copyfile(source / record["file"], tmp)
                    tmp.replace(target)
                records[k] = record
    return records, problems


def _manifest(config, records: dict[int, dict[str, Any]]) -> dict[str, Any]:
    shards = [records[k] for k in sorted(records)]
    failed = [f for r in shards for f in r["failed"]]
    return {
        "format": store.MANIFEST_FORMAT, "version": store.FORMAT_VERSION,
        "name": config.name, "config": config.to_dict(), "config_digest": config.digest(),
        "n_samples": config.n_samples, "parameter_units": store.parameter_units(),
        "shards": shards, "failed": failed,
        "n_stored": sum(len(r["sample_ids"]) for r in shards), "n_failed": len(failed),
    }


def check(dest: str | Path) -> list[str]:
    """Problems of the merged dataset in `dest` (empty if it is sound)."""
    dest = Path(dest)
    path = dest / "manifest.json"
    if not path.exists():
        return [f"{path}: missing (run `generate.py merge` first)"]
    manifest = store.read_json(path)
    return _verify(dest, manifest) + _leftovers(dest) + _strays(dest, manifest)


def summary(dest: str | Path) -> str:
    """One line of what the merged dataset in `dest` holds: shards, samples, failures, bytes."""
    manifest = store.read_json(Path(dest) / "manifest.json")
    files = [r for r in manifest["shards"] if r["file"]]
    size = sum(r["bytes"] for r in files)
    return (f"{len(files)} shards, {manifest['n_stored']} samples stored, "
            f"{manifest['n_failed']} failed, {size} bytes ({size / 1e9:.3g} GB)")


def _leftovers(dest: Path) -> list[str]:
    """Per-sample files in a merged dataset: every shard is recorded, so they are left over."""
    return [f"{p.relative_to(dest)}: left behind after its shard was written "
            "(`generate.py repair` deletes it)"
            for p in sorted((dest / "samples").glob("*")) if p.is_file()]


def _strays(dest: Path, manifest: dict[str, Any]) -> list[str]:
    known = {r["file"] for r in manifest["shards"] if r["file"]}
    return [f"{p.relative_to(dest)}: stray file in shards/ (not in the manifest)"
            for p in sorted((dest / "shards").glob("*"))
            if str(p.relative_to(dest)) not in known]


def repair(dest: str | Path) -> list[str]:
    """Make a rerun remake what `check` rejects; return what was done, one line each.

    Every part's lock is taken (no part may be running). A shard whose file is missing,
    corrupt or off the schema loses its file and its record in the part manifest, so the
    rerun of that part simulates its samples again; per-sample files of recorded shards and
    the temporaries (`*.partial`, `*.tmp`) in shards/ are deleted; the merged manifest goes
    when a shard is dropped (the rerun, or `merge`, writes it again). Other files are left.
    """
    dest = Path(dest)
    if not (dest / "config.json").exists():
        raise DatasetError(f"{dest}: no config.json (not a dataset directory)")
    with contextlib.ExitStack() as locks:
        for lock in sorted((dest / "parts").glob("part-*-of-*.lock")):
            part, of = (int(v) for v in lock.stem.removeprefix("part-").split("-of-"))
            locks.enter_context(store.part_lock(dest, part, of))
        return _repair_locked(dest)


def _repair_locked(dest: Path) -> list[str]:
    done, recorded = [], set()
    for path in sorted((dest / "parts").glob("part-*-of-*.json")):
        part = store.read_json(path)
        for key, record in list(part["shards"].items()):
            problems = _verify_shard(dest, record) if record["file"] else []
            if problems:
                (dest / record["file"]).unlink(missing_ok=True)
                del part["shards"][key]
                done.append(f"dropped {problems[0]}")
            else:
                recorded.update(record["sample_ids"] + [f["sample_id"] for f in record["failed"]])
        store.write_json(path, part)
    for p in sorted((dest / "samples").glob("sample-*")):
        if p.is_file() and int(p.name.split(".")[0].removeprefix("sample-")) in recorded:
            p.unlink()
            done.append(f"deleted {p.relative_to(dest)} (its shard is recorded)")
    for p in sorted((dest / "shards").glob("*")):
        if p.name.endswith((".partial", ".tmp")):
            p.unlink()
            done.append(f"deleted {p.relative_to(dest)} (a temporary)")
    if any(line.startswith("dropped") for line in done):
        (dest / "manifest.json").unlink(missing_ok=True)
    return done


def _verify(dest: Path, manifest: dict[str, Any]) -> list[str]:
    problems = []
    for record in manifest["shards"]:
        if record["file"]:
            problems += _verify_shard(dest, record)
    counts = Counter(i for r in manifest["shards"] for i in r["sample_ids"])
    counts.update(f["sample_id"] for f in manifest["failed"])
    n = manifest["n_samples"]
    duplicates = sorted(i for i, c in counts.items() if c > 1)
    missing = sorted(set(range(n)) - set(counts))
    if duplicates:
        problems.append(f"samples stored more than once: {duplicates[:20]}")
    if missing:
        problems.append(f"samples missing: {missing[:20]} ({len(missing)} in all)")
    return problems


def _verify_shard(dest: Path, record: dict[str, Any]) -> list[str]:
    path = dest / record["file"]
    name = record["file"]
    if not path.exists():
        return [f"{name}: file missing"]
    digest = store.sha256(path)
    if digest != record["sha256"]:
        return [f"{name}: checksum mismatch (sha256 {digest[:12]}…, manifest "
                f"{record['sha256'][:12]}…)"]
    try:
        validate_shard(path)
        with h5py.File(path, "r") as f:
            ids = np.asarray(f["sample_id"]).tolist()
    except (SchemaError, OSError, KeyError) as error:
        return [f"{name}: {error}"]
    if ids != record["sample_ids"]:
        return [f"{name}: sample ids {ids[:5]}… differ from the manifest's"]
    return []
