"""Plan, run and resume a dataset: the samples of this part, their shards and the manifest.

`generate(config, out)` is idempotent: rerun with the same config and out directory it skips
every sample already stored (or recorded as failed), assembles shards whose samples are all
done, and finishes the rest. Part `i` of `N` owns the shards k with k mod N = i.
"""

from __future__ import annotations

import functools
import subprocess
import sys
import time
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

from hydro import load_scene
from hydro.solver import UnsupportedSceneError
from r2pvae.data.schema import RADIOGRAPH_KINDS, ShardLayout

from . import executors, store
from .check import merge
from .config import DatasetConfig, from_mapping
from .sampling import assign_split, draw_parameters
from .simulate import (
    Runner,
    SampleResult,
    SampleTask,
    check_config,
    default_runner,
    grid_centres,
    layout_noise_names,
    make_sample,
)


class ConfigMismatchError(ValueError):
    """The out directory holds a dataset made with another config."""


@dataclass
class Report:
    """What a run did: samples made now, skipped (already done), failed (all recorded)."""

    made: int = 0
    skipped: int = 0
    failed: list[dict[str, Any]] = field(default_factory=list)
    shards_written: int = 0
    seconds: float = 0.0
    sample_seconds: list[float] = field(default_factory=list)
    manifest: Path | None = None


def code_version() -> str:
    """Package versions and, if available, the git commit of the workflows."""
    parts = [f"{p} {metadata.version(p)}" for p in ("hydro", "radiography", "r2pvae")]
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, timeout=10, cwd=Path(__file__).parent).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    return ", ".join(parts + ([f"workflows git {commit}"] if commit else []))


def shard_layout(config: DatasetConfig) -> ShardLayout:
    """The shard layout: speeds, times (s), grid cell centres (cm), materials, noise names."""
    sc = config.scene
    scene = load_scene(sc.name, {"grid.nr": sc.nr, "grid.nz": sc.nz})
    z, r = grid_centres(scene)
    return ShardLayout(velocities=sc.velocities, times=sc.times, z=tuple(z.tolist()),
                       r=tuple(r.tolist()), materials=config.materials,
                       radiograph_kinds=RADIOGRAPH_KINDS, noise_names=layout_noise_names())


def tasks_for(config: DatasetConfig) -> list[SampleTask]:
    """Every sample's task (id, split, parameters), fixed by the seed."""
    params = draw_parameters(config.n_samples, config.seed, config.sampling, config.box)
    split = assign_split(config.n_samples, config.seed, config.split)
    return [SampleTask(i, int(split[i]), tuple(float(v) for v in params[i]))
            for i in range(config.n_samples)]


def shard_ids(config: DatasetConfig, index: int) -> list[int]:
    lo = index * config.shard_size
    return list(range(lo, min(lo + config.shard_size, config.n_samples)))


def prepare_out(config: DatasetConfig, out: Path) -> None:
    """Create the directory, or check that it holds this config (before touching it)."""
    path = out / "config.json"
    if path.exists():
        stored = from_mapping(store.read_json(path))
        if stored.digest() != config.digest():
            a, b = stored.to_dict(), config.to_dict()
            diff = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
            raise ConfigMismatchError(
                f"{out} holds a dataset made with another config (differs in {diff}); "
                "use a new out directory")
    store.make_dirs(out)
    if not path.exists():
        store.write_json(path, config.to_dict())


def generate(config: DatasetConfig, out: str | Path, *, workers: int | None = None,
             scheduler: str | None = None, dask: bool = False, part: int = 0, of: int = 1,
             runner: Runner = default_runner, progress: bool = True) -> Report:
    """Make (or finish) part `part` of `of` of the dataset in `out`; merge it if `of` is 1.

    `workers` defaults to every available core; `dask` (or a `scheduler` address) runs the
    samples on Dask instead of a local process pool. Failed samples are recorded, not retried.
    """
    if not 0 <= part < of:
        raise ValueError(f"--shard {part} --of {of}: need 0 ≤ shard < of")
    out = Path(out)
    start = time.perf_counter()
    check_config(config)
    prepare_out(config, out)
    with store.part_lock(out, part, of):
        return _generate(config, out, part, of, workers or executors.available_cores(),
                         scheduler, dask, runner, progress, start)


def _generate(config: DatasetConfig, out: Path, part: int, of: int, workers: int,
              scheduler: str | None, dask: bool, runner: Runner, progress: bool,
              start: float) -> Report:
    run = _Run(config, out, part, of)
    todo = run.pending_tasks()
    fn = functools.partial(make_sample, config=config, runner=runner,
                           noise_names=run.layout.noise_names)
    if progress and todo:
        _announce_compilation()
    results = _executor(fn, todo, workers, scheduler, dask)
    bar = _progress(len(todo), config.name, progress)
    try:
        for result in results:
            run.add(result)
            bar.update(1)
    finally:
        bar.close()
    run.finish_complete_shards()
    run.report.failed = [f for r in run.part["shards"].values() for f in r["failed"]]
    run.report.seconds = time.perf_counter() - start
    if of == 1:
        run.report.manifest = merge([out], out)
    return run.report


def _executor(fn, todo, workers, scheduler, dask):
    if not todo:
        return iter(())
    if dask or scheduler:
        return executors.run_dask(fn, todo, scheduler, workers)
    if workers == 1:
        return executors.run_serial(fn, todo)
    return executors.run_pool(fn, todo, workers)


def _announce_compilation() -> None:
    """One line before the first samples if the flyer-plate kernels must compile first (each
    worker's first sample then waits for them; the bar's rate smooths it out)."""
    from hydro.solver.kernel_cache import compile_note

    note = compile_note(multi=True)
    if note is not None:
        print(note, file=sys.stderr, flush=True)


def _progress(total: int, name: str, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, desc=f"dataset {name}", unit="sample", disable=not enabled,
                smoothing=0.1)


class _Run:
    """Book-keeping of one part: which shards it owns, what is left, writing shards."""

    def __init__(self, config: DatasetConfig, out: Path, part: int, of: int) -> None:
        self.config, self.out = config, out
        self.layout = shard_layout(config)
        self.config_text = config.to_json()
        self.code_version = code_version()
        self.report = Report()
        self.part_path = store.part_file(out, part, of)
        if self.part_path.exists():
            self.part = store.read_json(self.part_path)
        else:
            self.part = store.new_part(config.digest(), part, of)
        self.shards = [k for k in range(config.n_shards) if k % of == part]
        self.remaining = {k: set(shard_ids(config, k)) for k in self.shards
                          if str(k) not in self.part["shards"]}
        for k in self.part["shards"]:  # a crash may have come before their deletion
            store.drop_samples(out, shard_ids(config, int(k)))
        store.remove_stale(out, {k: sorted(ids) for k, ids in self.remaining.items()},
                           self.part_path)

    def pending_tasks(self) -> list[SampleTask]:
        tasks = tasks_for(self.config)
        todo = []
        for ids in self.remaining.values():
            ids -= {i for i in ids if store.is_done(self.out, i)}
            todo += [tasks[i] for i in sorted(ids)]
        self.report.skipped = sum(len(shard_ids(self.config, k)) for k in self.shards) - len(todo)
        self.finish_complete_shards()
        return todo

    def add(self, result: SampleResult) -> None:
        if result.fatal is not None:
            raise UnsupportedSceneError(*result.fatal)
        store.save_result(self.out, result)
        sample_id = result.task.sample_id
        if result.error is None:
            self.report.made += 1
            self.report.sample_seconds.append(result.seconds)
        else:
            self.report.failed.append(store.failure_record(result.task, result.velocity,
                                                           result.error))
        k = sample_id // self.config.shard_size
        self.remaining[k].discard(sample_id)
        if not self.remaining[k]:
            self._write_shard(k)

    def finish_complete_shards(self) -> None:
        for k in [k for k, ids in self.remaining.items() if not ids]:
            self._write_shard(k)

    def _write_shard(self, k: int) -> None:
        ids = shard_ids(self.config, k)
        record = store.assemble_shard(self.out, k, ids, self.layout, self.config_text,
                                      self.code_version, self.config.compression)
        self.part["shards"][str(k)] = record
        store.write_json(self.part_path, self.part)
        store.drop_samples(self.out, ids)
        del self.remaining[k]
        self.report.shards_written += 1
