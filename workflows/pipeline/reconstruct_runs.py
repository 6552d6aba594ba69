"""The hydro runs of the reconstruction: parameter vectors back through the flyer-plate scene.

One `RunTask` is one parameter vector (a posterior draw, or the posterior mean) of one test
case and one radiograph kind; its result is the aluminium partial density (g/cm³) at the
dataset's last stored time at each speed, saved as `runs/<kind>/case<c>_<label>.npz` (written to
a temporary file, then renamed). `run_all` skips every task whose file exists and holds its
parameters, so an interrupted stage resumes where it stopped; tasks run on the dataset
machinery's executors (`datagen.executors`: one process per core, or serially).
"""

from __future__ import annotations

import functools
import time
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class RunTask:
    """Case `case` (index into the test split), radiograph `kind`, `label` ('mean' or the
    draw's number), its nine parameters (CGS, `r2pvae.parameters.PARAMETER_NAMES` order)."""

    case: int
    kind: str
    label: str
    parameters: tuple[float, ...]

    def path(self, root: Path) -> Path:
        return root / self.kind / f"case{self.case:04d}_{self.label}.npz"


def run_one(task: RunTask, dataset, velocities: Sequence[str]) -> tuple[RunTask, dict, str]:
    """(task, {velocity: (nz, nr) float32 aluminium density}, error text or '')."""
    from datagen.simulate import scene_for

    from hydro import run
    from r2pvae.parameters import PARAMETER_NAMES

    named = dict(zip(PARAMETER_NAMES, task.parameters, strict=True))
    fields = {}
    try:
        for velocity in velocities:
            ds = run(scene_for(dataset, named, velocity))
            rho = ds["partial_density"].sel(material="aluminum").isel(time=-1)
            values = np.asarray(rho.transpose("z", "r").values, np.float32)
            if not np.all(np.isfinite(values)):
                raise FloatingPointError(f"non-finite aluminium density at {velocity}")
            fields[velocity] = values
    except Exception as error:  # a draw outside what the scene accepts, a solver stop
        return task, {}, "".join(traceback.format_exception_only(error)).strip()
    return task, fields, ""


def save(task: RunTask, root: Path, fields: dict, error: str, seconds: float) -> None:
    path = task.path(root)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.npz")
    arrays = {f"density_{v}": a for v, a in fields.items()}
    np.savez(tmp, parameters=np.asarray(task.parameters), error=np.asarray(error),
             seconds=np.asarray(seconds), **arrays)
    tmp.replace(path)


def done(task: RunTask, root: Path) -> bool:
    """Whether `task` has a file holding its own parameters (another draw's is redone)."""
    path = task.path(root)
    if not path.is_file():
        return False
    with np.load(path) as f:
        return bool(np.array_equal(f["parameters"], np.asarray(task.parameters)))


def load(task: RunTask, root: Path) -> tuple[dict, str]:
    """({velocity: field}, error) of a finished task."""
    with np.load(task.path(root)) as f:
        fields = {k.removeprefix("density_"): f[k] for k in f.files if k.startswith("density_")}
        return fields, str(f["error"])


def _timed(task: RunTask, dataset, velocities: Sequence[str]):
    start = time.perf_counter()
    return (*run_one(task, dataset, velocities), time.perf_counter() - start)


def run_all(tasks: Iterable[RunTask], root: Path, dataset, velocities: Sequence[str],
            workers: int, progress: bool = True) -> dict[str, float]:
    """Run every task without a file under `root`; {'ran', 'skipped', 'failed', 'cpu_s'}."""
    from datagen import executors
    from tqdm import tqdm

    tasks = list(tasks)
    todo = [t for t in tasks if not done(t, root)]
    fn = functools.partial(_timed, dataset=dataset, velocities=tuple(velocities))
    results = (executors.run_serial(fn, todo) if workers == 1 or len(todo) < 2
               else executors.run_pool(fn, todo, workers))
    failed, cpu = 0, 0.0
    with tqdm(total=len(todo), desc="reconstruct: hydro runs", unit="run",
              disable=not progress) as bar:
        for task, fields, error, seconds in results:
            save(task, root, fields, error, seconds)
            failed += bool(error)
            cpu += seconds
            bar.update(1)
    return {"ran": len(todo), "skipped": len(tasks) - len(todo), "failed": failed,
            "cpu_s": round(cpu, 1)}
