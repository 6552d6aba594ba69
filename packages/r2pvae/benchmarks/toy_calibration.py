"""The three estimators on the unequal-width toy, trained by `r2pvae fit` on HDF5 shards.

Writes the toy (`r2pvae.toy.unequal_width_problem`: exact posterior sds 0.08 … 0.9 prior sds,
correlations up to −0.69) as dataset shards (the aluminium density of one velocity and time
holds the image, 2.8 g/cm³ × y, so the network input is y), trains the paper σ-VAE
(`r2p_noisy`), the σ-VAE with a σ per parameter (`r2p_noisy_sigma_per_param`) and the flow
(`r2p_noisy_flow`) with the same overrides (small encoder, lr, schedule, steps), loads each
with `Posterior.from_checkpoint` and compares its samples of the test split with the exact
posterior (`r2pvae.calibration.compare_to_exact`). Prints Markdown tables and writes
``OUT/toy_calibration.json``.

    OMP_NUM_THREADS=1 python packages/r2pvae/benchmarks/toy_calibration.py --out out/toy_cal
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch

from r2pvae.calibration import compare_to_exact
from r2pvae.cli import main as r2pvae_main
from r2pvae.data.schema import Sample, ShardLayout, ShardWriter
from r2pvae.inference import Posterior
from r2pvae.io import read_inputs
from r2pvae.parameters import PARAMETER_NAMES
from r2pvae.toy import unequal_width_problem

DENSITY_SCALE = 2.8  # g/cm³: the density observable's normalisation (x = ρ / 2.8)
ESTIMATORS = {"paper σ-VAE": "r2p_noisy", "σ per parameter": "r2p_noisy_sigma_per_param",
              "flow": "r2p_noisy_flow"}
OVERRIDES = ["--model.init_args.n_blocks", "2", "--model.init_args.base_channels", "8",
             "--model.init_args.channel_step", "8", "--model.init_args.norm", "none",
             "--model.init_args.lr", "3e-3", "--model.init_args.lr_schedule", "cosine"]
FLOW_OVERRIDES = ["--model.init_args.flow_hidden", "[64, 64]"]


def write_toy_shards(folder: Path, n_train: int, n_val: int, n_test: int, seed: int = 0
                     ) -> Path:
    """The toy's draws as one shard (splits train, validation, test, in that order)."""
    problem = unequal_width_problem()
    h, w = problem.shape
    n = n_train + n_val + n_test
    theta, y = problem.simulate(n, seed)
    layout = ShardLayout(velocities=("high",), times=(12e-6,),
                         z=tuple((np.arange(h) + 0.5) * 0.025),
                         r=tuple((np.arange(w) + 0.5) * 0.025),
                         materials=("aluminum",), radiograph_kinds=("clean",))
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "toy-000.h5"
    ones = np.ones((1, h, 2 * w), np.float32)
    splits = ["train"] * n_train + ["validation"] * n_val + ["test"] * n_test
    with ShardWriter(path, layout, n, config="unequal-width toy", code_version="bench") as out:
        for i in range(n):
            out.write(i, Sample(i, splits[i], theta[i],
                                {("aluminum", "high"): DENSITY_SCALE * y[i]},
                                {("clean", "high"): ones}))
    return path


def fit(config: str, shards: Path, out: Path, epochs: int) -> Path:
    """`r2pvae fit --config CONFIG` on the toy shards; returns the last checkpoint."""
    args = ["fit", "--config", config, "--data.paths", str(shards),
            "--data.observable", "density", "--data.velocities", "[high]",
            "--data.batch_size", "128", "--data.num_workers", "0",
            "--trainer.accelerator", "cpu", "--trainer.devices", "1",
            "--trainer.max_epochs", str(epochs), "--trainer.enable_progress_bar", "false",
            "--trainer.logger.init_args.save_dir", str(out), *OVERRIDES]
    if config.endswith("flow"):
        args += FLOW_OVERRIDES
    r2pvae_main(args)
    return max((out / config).glob("version_*/checkpoints/last.ckpt"),
               key=lambda p: p.stat().st_mtime)


def _table(results: dict[str, dict], exact_sd: np.ndarray, exact_corr: np.ndarray) -> str:
    names = list(PARAMETER_NAMES)
    lines = ["| estimator | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|",
             "| exact sd (prior sds) | " + " | ".join(f"{s:.3f}" for s in exact_sd) + " |"]
    lines += [f"| {k}: sd ratio | " + " | ".join(f"{r:.2f}" for r in m["sd_ratio"]) + " |"
              for k, m in results.items()]
    for level in (0.5, 0.9):
        lines += [f"| {k}: coverage {level:.0%} | " + " | ".join(
            f"{c:.2f}" for c in m["coverage_per_parameter"][level]) + " |"
            for k, m in results.items()]
    lines += [f"| {k}: SBC χ² (9 dof) | " + " | ".join(f"{c:.0f}" for c in m["sbc_chi2"]) + " |"
              for k, m in results.items()]
    lines += ["", "| estimator | coverage 50 % | coverage 90 % | SBC p < 0.01 "
              "| largest correlation error | training s |", "|---|---|---|---|---|---|"]
    lines += [f"| {k} | {m['coverage'][0.5]:.3f} | {m['coverage'][0.9]:.3f} | "
              f"{int(np.sum(m['sbc_p'] < 0.01))} of 9 | {m['correlation_error']:.2f} | "
              f"{m.get('train_seconds', float('nan')):.0f} |" for k, m in results.items()]
    iu = [(i, j) for i in range(len(names)) for j in range(i + 1, len(names))
          if abs(exact_corr[i, j]) >= 0.4]
    lines += ["", "| pair | exact | " + " | ".join(results) + " |",
              "|---" * (len(results) + 2) + "|"]
    lines += [f"| {names[i]}–{names[j]} | {exact_corr[i, j]:.2f} | "
              + " | ".join(f"{m['correlation'][i, j]:.2f}" for m in results.values()) + " |"
              for i, j in iu]
    return "\n".join(lines)


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    return value.tolist() if isinstance(value, np.ndarray) else value


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="out/toy_calibration")
    p.add_argument("--n-train", type=int, default=80_000)
    p.add_argument("--epochs", type=int, default=2)
    p.add_argument("--n-test", type=int, default=200)
    p.add_argument("--n-samples", type=int, default=1000)
    p.add_argument("--tables-only", action="store_true",
                   help="print the tables of OUT/toy_calibration.json again, without training")
    args = p.parse_args()
    torch.set_num_threads(1)
    out = Path(args.out)
    problem = unequal_width_problem()
    _, cov_u = problem.posterior_u(np.zeros((1, problem.A.shape[0])))
    if args.tables_only:
        saved = json.loads((out / "toy_calibration.json").read_text())
        results = {k: {f: (np.asarray(v) if isinstance(v, list) else v) for f, v in m.items()}
                   for k, m in saved.items()}
        for m in results.values():
            for key in ("coverage", "coverage_per_parameter"):
                m[key] = {float(k): np.asarray(v) for k, v in m[key].items()}
        print(_table(results, np.sqrt(np.diag(cov_u)), results["flow"]["exact_correlation"]))
        return
    shard = write_toy_shards(out / "shards", args.n_train, 2000, args.n_test)
    results: dict[str, dict] = {}
    for name, config in ESTIMATORS.items():
        start = time.perf_counter()
        ckpt = fit(config, shard.parent, out / "runs", args.epochs)
        seconds = time.perf_counter() - start
        modes = [(name, True)] + ([("paper σ-VAE, decoder means", False)]
                                  if config == "r2p_noisy" else [])
        for label, noise in modes:
            post = Posterior.from_checkpoint(ckpt, decoder_noise=noise)
            x, truth = read_inputs([str(shard)], post.observable, post.data.get("times"),
                                   "test", post.data.get("velocities"))
            y = np.asarray(x, np.float64).reshape(len(truth), -1)
            mean, cov = problem.posterior(y)
            samples = post.sample(x, args.n_samples, seed=0)
            results[label] = compare_to_exact(samples, truth, mean, cov)
            results[label]["train_seconds"] = seconds
            results[label]["checkpoint"] = str(ckpt)
    table = _table(results, np.sqrt(np.diag(cov_u)), results["flow"]["exact_correlation"])
    print(table)
    (out / "toy_calibration.json").write_text(json.dumps(_jsonable(results), indent=1))
    (out / "toy_calibration.md").write_text(table + "\n")


if __name__ == "__main__":
    main()
