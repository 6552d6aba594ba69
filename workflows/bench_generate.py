"""Benchmark of dataset generation: seconds per sample, 1 vs 2 workers, paper-scale projection.

Prints one markdown section (collected into BENCHMARKS.md by workflows/bench.py). Measures, on
the real flyer-plate scene with the real radiographs and shard writing:

* CPU and wall seconds per sample (3 speeds) at demo resolution (8 × 61, 12 µs), one worker,
  after one warm-up sample (Numba cache load / compilation reported separately);
* CPU seconds per sample at paper resolution (64 × 488, 3 speeds, 0–12 µs time series), one
  sample; if the solver fails there, scaled by cells × steps from 32 × 244 or 16 × 122;
* the same demo-resolution dataset made with 1 and with 2 local worker processes (end to end:
  pool start, results, shards, manifest) and the speed-up (target ≥ 1.8× on 2 cores);
* the projected wall time of the paper dataset (10,000 samples) here, on a 32-core node and on
  8 such nodes: CPU seconds per sample × 10,000 / cores.

Usage: python workflows/bench_generate.py [--samples 64] [--skip-paper]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from datagen.config import load_config
from datagen.executors import available_cores
from datagen.generate import generate, tasks_for
from datagen.simulate import layout_noise_names, make_sample

from hydro.solver import UnsupportedSceneError

PAPER_SAMPLES = 10_000


class SampleFailed(RuntimeError):
    """A benchmark sample's simulation failed (the message holds its error)."""


def per_sample_seconds(config, count: int) -> tuple[float, float, float]:
    """(first sample's wall s incl. Numba cache load, then the mean wall s and mean CPU s of
    the next `count` samples; with count 0 the first sample's)."""
    tasks = tasks_for(config)
    names = layout_noise_names()
    wall, cpu = [], []
    for task in tasks[: count + 1]:
        start, cpu0 = time.perf_counter(), time.process_time()
        result = make_sample(task, config, noise_names=names)
        if result.fatal:
            raise UnsupportedSceneError(*result.fatal)
        if result.error:
            raise SampleFailed(f"{config.scene.nr} × {config.scene.nz}: "
                               f"{result.error.splitlines()[-1]}")
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - cpu0)
    n = max(len(wall) - 1, 1)
    return wall[0], sum(wall[-n:]) / n, sum(cpu[-n:]) / n


def paper_cpu_seconds(paper) -> tuple[float, str]:
    """CPU s per paper sample: measured at 64 × 488, or scaled by cells × steps (dt ∝ cell
    size, so cost ∝ (nr nz) nz) from the finest of 32 × 244, 16 × 122 that runs."""
    notes = []
    for factor in (1, 2, 4):
        nr, nz = paper.scene.nr // factor, paper.scene.nz // factor
        config = load_config("paper", {"n_samples": 1, "scene.nr": nr, "scene.nz": nz})
        try:
            _, _, cpu = per_sample_seconds(config, 0)
        except SampleFailed as error:
            notes.append(f"failed {error}")
            continue
        scale = factor**3
        how = "measured" if factor == 1 else f"{nr} × {nz} measured {cpu:.1f} s × {scale}"
        return cpu * scale, "; ".join([*notes, how])
    raise SampleFailed("; ".join(notes))


def dataset_seconds(config, workers: int) -> tuple[float, float]:
    """(wall s, CPU s of this process and its workers) of making `config` end to end."""
    with tempfile.TemporaryDirectory() as out:
        start, cpu0 = time.perf_counter(), os.times()
        generate(config, out, workers=workers, progress=False)
        cpu1 = os.times()
        cpu = sum(getattr(cpu1, k) - getattr(cpu0, k)
                  for k in ("user", "system", "children_user", "children_system"))
        return time.perf_counter() - start, cpu


def hours(seconds: float) -> str:
    return f"{seconds / 3600:.1f} h" if seconds >= 3600 else f"{seconds / 60:.1f} min"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    # 64 samples: enough that the workers' one-off start (imports, Numba cache load) is
    # amortised as in a real dataset run of thousands
    parser.add_argument("--samples", type=int, default=64, help="samples of the 1-vs-2 run")
    parser.add_argument("--skip-paper", action="store_true", help="no 64 × 488 sample")
    args = parser.parse_args()
    print("## Dataset generation (workflows/generate.py)\n")
    print("Real flyer-plate runs, in_population and ood radiographs and HDF5 shards; seconds per "
          "sample cover its 3 speeds on one core.\n")
    demo = load_config("demo", {"n_samples": max(args.samples, 4), "shard_size": 4})
    try:
        first, demo_wall, demo_cpu = per_sample_seconds(demo, 4)
    except UnsupportedSceneError as error:
        print(f"Not measurable yet: the solver cannot run the flyer plate ({error}).")
        return
    load_before = os.getloadavg()[0]
    one, cpu_one = dataset_seconds(demo, 1)
    two, cpu_two = dataset_seconds(demo, 2)
    speedup = one / two
    rows = [("demo resolution 8 × 61, 12 µs: CPU s / wall s per sample",
             f"{demo_cpu:.3f} / {demo_wall:.3f}"),
            ("first demo sample, wall s (Numba cache load / compile)", f"{first:.2f}"),
            (f"{demo.n_samples} demo samples, 1 worker: wall s", f"{one:.1f}"),
            (f"{demo.n_samples} demo samples, 2 workers: wall s", f"{two:.1f}"),
            ("speed-up 2 workers / 1 (target ≥ 1.8)", f"{speedup:.2f}"),
            ("CPU s (all processes), 1 worker / 2 workers", f"{cpu_one:.1f} / {cpu_two:.1f}"),
            ("cores busy on average during the 2-worker run", f"{cpu_two / two:.2f}"),
            ("1-minute load average before (other jobs)", f"{load_before:.2f}")]
    if not args.skip_paper:
        paper = load_config("paper", {"n_samples": 1})
        try:
            paper_s, how = paper_cpu_seconds(paper)
        except SampleFailed as error:
            rows.append(("paper resolution: CPU s per sample", f"not measurable: {error}"))
            paper_s = None
        if paper_s is not None:
            total = PAPER_SAMPLES * paper_s
            here = available_cores()
            rows += [("paper resolution 64 × 488, 0–12 µs series: CPU s per sample",
                      f"{paper_s:.0f} ({how})"),
                     ("paper dataset (10,000 samples): core-hours", f"{total / 3600:.0f}"),
                     (f"paper dataset on this machine ({here} dedicated cores)",
                      hours(total / here)),
                     ("paper dataset on one 32-core node", hours(total / 32)),
                     ("paper dataset on 8 × 32-core nodes", hours(total / 256))]
    print("| quantity | value |\n|---|---|")
    for name, value in rows:
        print(f"| {name} | {value} |")
    print("\nTarget: two local workers on this 2-core machine at least 1.8× faster "
          f"than one — measured {speedup:.2f}×, with {cpu_two / cpu_one:.2f}× the CPU seconds of "
          f"the 1-worker run and {cpu_two / two:.2f} cores busy on average: the wall-clock "
          "gain is bounded by the cores other jobs leave free. Projections assume one sample "
          "per dedicated core.")


if __name__ == "__main__":
    main()
