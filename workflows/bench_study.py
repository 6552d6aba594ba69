"""Benchmark of the study pipeline: each stage's cost per sample, and the paper's projection.

Runs a small study at the `study` scale's grid (16 × 122, three speeds, the time series;
160 samples, the D2P high + low and R2P noisy experiments for 5 epochs) through `study.py`, or
reads a finished study (`--study OUT`), and prints one markdown section (BENCHMARKS.md via
workflows/bench.py):

* generation: CPU s per sample (three speeds; every process of `generate.py`, start-up and
  Numba cache loads included);
* training: samples/s of each `r2pvae fit` (epochs × training samples / the fit's wall time,
  process start-up and validation included);
* evaluation: ms per test case (posterior sampling, metrics and figures);
* the projected wall time of `paper` on 8 × 32-core nodes and 8 GPUs, from the paper-resolution
  CPU s per sample measured by bench_generate (BENCHMARKS.md "Dataset generation") and the
  paper's own GPU training times.

Usage: python workflows/bench_study.py [--study OUT] [--paper-cpu-s 27]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

WORKFLOWS = Path(__file__).resolve().parent
SMALL = ["-s", "dataset.set.n_samples=160", "-s", "dataset.set.shard_size=80",
         "-s", "dataset.set.name=bench-study",
         "-s", "train.experiments=[d2p_high_low, r2p_noisy]",
         "-s", "train.set.trainer.max_epochs=5",
         "-s", "train.set.trainer.enable_progress_bar=false",
         "-s", "evaluate.n_posterior=200"]
#: the paper's GPU training (8 RTX 2080 Ti, 2,000 epochs with early stopping): 6–12 h per σ-VAE
PAPER_VAE_GPU_HOURS = (6.0, 12.0)


def _run_small(out: Path) -> None:
    cmd = [sys.executable, str(WORKFLOWS / "study.py"), "run", "study", "--out", str(out), *SMALL]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _read(out: Path, stage: str) -> dict:
    return json.loads((out / stage / "manifest.json").read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--study", type=Path, default=None, help="a finished study directory")
    parser.add_argument("--paper-cpu-s", type=float, default=27.0,
                        help="CPU s per paper-resolution sample (bench_generate)")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        out = args.study
        start = time.perf_counter()
        if out is None:
            out = Path(tmp) / "study"
            _run_small(out)
        wall = time.perf_counter() - start
        gen, train = _read(out, "generate"), _read(out, "train")
        scene = gen["dataset"]["scene"]
        evals = {p.parent.name: json.loads(p.read_text())
                 for p in sorted((out / "evaluate").glob("*/metrics.json"))}
    what = f"reading the finished study `{args.study}`" if args.study else (
        f"a small study through `study.py run study {' '.join(SMALL)}` ({wall:.0f} s wall)")
    print("## Study pipeline: cost of each stage\n")
    before = "" if args.study else f"{load:.2f} before it ran, "
    print(f"Measured by {what}; grid {scene['nr']} × {scene['nz']}, speeds "
          f"{', '.join(scene['velocities'])}, {gen['n_stored']} samples; 1-minute load "
          f"{before}{gen['load_1min']} when generation finished.\n")
    print("| stage | measure | value |")
    print("|---|---|---|")
    print(f"| generate | CPU s per sample (3 speeds, all processes) | "
          f"{gen['cpu_s_per_sample']:.2f} |")
    print(f"| generate | stage wall time | {gen['wall_s']:.0f} s |")
    for name, info in train["experiments"].items():
        rate = info["train_samples_per_s"]
        print(f"| train {name} | samples/s in the training epochs ({info['epochs']} × "
              f"{info['n_train']}); over the whole fit | {rate['training_loop']}; "
              f"{rate['whole_fit']} |")
    for name, m in evals.items():
        print(f"| evaluate {name} | ms per test case ({m['n_cases']} cases, {m['n_samples']} "
              f"posterior samples, depth {m['n_blocks']}, figures included) | "
              f"{m['ms_per_case']:.1f} |")
    cores, nodes, n = 32, 8, 10_000
    gen_h = n * args.paper_cpu_s / (cores * nodes) / 3600
    lo, hi = PAPER_VAE_GPU_HOURS
    print(f"\n**Paper scale projected** (10,000 vectors × 3 speeds at 64 × 488; 8 nodes of "
          f"{cores} cores; 8 GPUs): generation {n} × {args.paper_cpu_s:.0f} CPU s / "
          f"{cores * nodes} cores = **{gen_h:.1f} h**; training the eight σ-VAEs one after "
          f"another on all 8 GPUs (DDP) at the paper's {lo:.0f}–{hi:.0f} h each = "
          f"**{8 * lo:.0f}–{8 * hi:.0f} h**; evaluation 1,000 cases × the ms above × 8 models: "
          "minutes. No GPU was available here to measure a GPU's rate; the training figure is "
          "the paper's.")


if __name__ == "__main__":
    main()
