"""The estimators of the study's tables: train, evaluate, ensemble.

Each shipped r2pvae config of `estimators.experiments` is trained once per seed, as a user
would: `r2pvae fit --config NAME --seed_everything SEED --data.paths [SHARDS, BANK]` with the
study's `train.set` flags and then `estimators.set`, into `OUT/train/est_<NAME>_s<SEED>/`
with its own manifest. `BANK` (`OUT/train/noise_bank/`, made once, `noise_bank.py`) holds
`estimators.noise_draws` fresh noise draws of every training sample. An experiment's digest
covers the dataset, both flag sets, the bank, its config and seed, not the list of
estimators: adding one trains only it. With several seeds the evaluation also pools their
samples (equal weights) as `est_<NAME>_ensemble`.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from . import manifest
from .config import StudyConfig
from .generate_stage import shard_dir

#: shipped r2pvae config → the estimator it trains (report label)
ESTIMATOR_CONFIGS: dict[str, str] = {
    "r2p_noisy": "σ-VAE, one σ* (the paper's)",
    "r2p_noisy_sigma_per_param": "σ-VAE, σ per parameter",
    "r2p_noisy_flow": "conditional flow (zuko NSF)",
}
#: the bank's inputs: every estimator config reads noisy radiographs at these speeds, last time
BANK_VELOCITIES: tuple[str, ...] = ("high", "low")


def member(experiment: str, seed: int) -> str:
    """The run (and evaluation) name of one trained estimator."""
    return f"est_{experiment}_s{seed}"


def ensemble(experiment: str) -> str:
    return f"est_{experiment}_ensemble"


def members(config: StudyConfig) -> list[tuple[str, int, str]]:
    """(config name, seed, run name) of every estimator run."""
    est = config.estimators
    return [(e, s, member(e, s)) for e in est.experiments for s in est.seeds]


def evaluations(config: StudyConfig) -> list[tuple[str, list[str]]]:
    """(evaluation name, the runs it pools) in table order: each run, then each ensemble."""
    est = config.estimators
    out = []
    for e in est.experiments:
        out += [(member(e, s), [member(e, s)]) for s in est.seeds]
        if len(est.seeds) > 1:
            out.append((ensemble(e), [member(e, s) for s in est.seeds]))
    return out


def _sha(document: Any) -> str:
    return hashlib.sha256(json.dumps(document, sort_keys=True).encode()).hexdigest()


def bank_digest(config: StudyConfig, generate_digest: str) -> str:
    return _sha({"dataset": generate_digest, "noise_draws": config.estimators.noise_draws,
                 "velocities": BANK_VELOCITIES})


def run_digest(config: StudyConfig, generate_digest: str, experiment: str, seed: int) -> str:
    """One estimator run's digest: dataset, flags, bank, config and seed (not the list)."""
    return _sha({"dataset": generate_digest, "train_set": config.train.set,
                 "estimator_set": config.estimators.set,
                 "bank": bank_digest(config, generate_digest), "experiment": experiment,
                 "seed": seed})


def bank_dir(out: Path) -> Path:
    return out / "train" / "noise_bank"


def make_bank(config: StudyConfig, out: Path, generate_digest: str) -> dict[str, Any] | None:
    """The noise bank (or None without draws); skipped when its manifest matches."""
    from tqdm import tqdm

    from . import noise_bank

    draws = config.estimators.noise_draws
    if draws == 0:
        return None
    key, digest = "train/noise_bank", bank_digest(config, generate_digest)
    if manifest.is_current(out, key, digest):
        return manifest.read(out, key)
    shutil.rmtree(bank_dir(out), ignore_errors=True)
    seed = _dataset_seed(out)
    start, rows, outputs = time.perf_counter(), 0, []
    for source in tqdm(sorted(shard_dir(out).glob("*.h5")), desc="noise bank", unit="shard"):
        target = bank_dir(out) / f"bank-{source.name}"
        rows += noise_bank.write_bank_shard(source, target, draws, BANK_VELOCITIES, [-1], seed)
        outputs.append(str(target.relative_to(out)))
    return manifest.write(out, key, digest, outputs=outputs, wall_s=time.perf_counter() - start,
                          extra={"rows": rows, "draws": draws, "seed": seed,
                                 "velocities": list(BANK_VELOCITIES)})


def _dataset_seed(out: Path) -> int:
    """The generator's seed, from the first shard's config attribute."""
    import h5py

    first = sorted(shard_dir(out).glob("*.h5"))[0]
    with h5py.File(first, "r") as f:
        return int(json.loads(f.attrs["config"]).get("seed", 0))


def fit_command(config: StudyConfig, out: Path, experiment: str, seed: int) -> list[str]:
    """The `r2pvae fit` command line of one estimator run."""
    run_dir = out / "train" / member(experiment, seed)
    paths = [str(shard_dir(out))]
    if config.estimators.noise_draws:
        paths.append(str(bank_dir(out)))
    cmd = [sys.executable, "-m", "r2pvae.cli", "fit", "--config", experiment,
           "--seed_everything", str(seed), "--data.paths", json.dumps(paths),
           "--trainer.default_root_dir", str(run_dir),
           "--trainer.logger.init_args.save_dir", str(run_dir),
           "--trainer.logger.init_args.name", "logs",
           "--trainer.logger.init_args.version", "run",
           "--trainer.callbacks+=r2pvae.callbacks.ThroughputLog"]
    from .train_stage import _flag

    for key, value in {**config.train.set, **config.estimators.set}.items():
        cmd += [f"--{key}", _flag(value)]
    return cmd


def resumable(run_dir: Path, digest: str) -> Path | None:
    """The last checkpoint of an unfinished run begun with this digest, or None.

    Lightning's CSV logger starts a new metrics.csv on resume: the old one is kept as
    `metrics-<n>.csv` beside it."""
    started = run_dir / "started.json"
    last = run_dir / "logs" / "run" / "checkpoints" / "last.ckpt"
    if not (started.is_file() and last.is_file()):
        return None
    if json.loads(started.read_text()).get("digest") != digest:
        return None
    metrics = last.parent.parent / "metrics.csv"
    if metrics.is_file():
        n = len(list(metrics.parent.glob("metrics-*.csv")))
        metrics.rename(metrics.with_name(f"metrics-{n}.csv"))
    return last


def train(config: StudyConfig, out: Path, generate_digest: str, n_train: int
          ) -> dict[str, dict]:
    """Train every estimator run not already current; returns run name → its manifest."""
    from .train_stage import _epochs, _samples_per_s, checkpoint

    bank = make_bank(config, out, generate_digest)
    n_rows = n_train + (bank["rows"] if bank else 0)
    done = {}
    for experiment, seed, name in members(config):
        key, digest = f"train/{name}", run_digest(config, generate_digest, experiment, seed)
        if manifest.is_current(out, key, digest):
            done[name] = manifest.read(out, key)
            print(f"  train {name}: up to date, skipped")
            continue
        run_dir = out / "train" / name
        command = fit_command(config, out, experiment, seed)
        last = resumable(run_dir, digest)
        if last is not None:  # a killed run of the same digest: go on from its last epoch
            command += ["--ckpt_path", str(last)]
            print(f"  train {name}: resuming from {last.name}")
        else:
            shutil.rmtree(run_dir, ignore_errors=True)
            run_dir.mkdir(parents=True)
            manifest.write_json(run_dir / "started.json", {"digest": digest})
        start = time.perf_counter()
        subprocess.run(command, check=True)
        wall = time.perf_counter() - start
        ckpt = checkpoint(out, name)
        epochs = _epochs(run_dir)
        done[name] = manifest.write(
            out, key, digest, outputs=[str(ckpt.relative_to(out))], wall_s=wall,
            extra={"experiment": experiment, "seed": seed, "checkpoint": str(ckpt.relative_to(out)),
                   "resumed_from": str(last.relative_to(out)) if last is not None else None,
                   "epochs": epochs, "n_train": n_rows, "n_train_vectors": n_train,
                   "train_samples_per_s": _samples_per_s(run_dir, epochs, n_rows, wall)})
        print(f"  train {name}: {epochs} epochs, {wall:.0f} s")
    if bank:
        done["noise_bank"] = bank
    return done


def evaluate(config: StudyConfig, out: Path) -> dict[str, dict]:
    """Metrics and figures of every run and ensemble, `OUT/evaluate/<name>/metrics.json`."""
    from tqdm import tqdm

    from r2pvae.evaluate import evaluate_samples
    from r2pvae.inference import Posterior
    from r2pvae.io import read_inputs

    from .train_stage import checkpoint

    n, seed = config.evaluate.n_posterior, config.evaluate.seed
    results: dict[str, dict] = {}
    cache: dict[str, tuple[Posterior, np.ndarray, np.ndarray]] = {}
    for name, runs in tqdm(evaluations(config), desc="evaluate estimators", unit="model"):
        start = time.perf_counter()
        parts = []
        # an ensemble of M runs pools the first n / M of each run's n samples (iid draws)
        share = [n // len(runs) + (i < n % len(runs)) for i in range(len(runs))]
        for run, count in zip(runs, share, strict=True):
            if run not in cache:
                post = Posterior.from_checkpoint(checkpoint(out, run))
                x, truth = read_inputs([str(shard_dir(out))], post.observable,
                                       post.data.get("times"), "test",
                                       post.data.get("velocities"))
                cache[run] = (post, post.sample(x, n, seed), truth)
            post, drawn, truth = cache[run]
            parts.append(drawn[:, :count])
        samples = np.concatenate(parts, axis=1)
        target = out / "evaluate" / name
        result = evaluate_samples(samples, truth, list(post.parameter_names),
                                  post.module.stats.std.numpy(), target)
        result |= {"runs": runs, "estimator": post.kind,
                   "ms_per_case": round(1e3 * (time.perf_counter() - start) / truth.shape[0], 2)}
        if hasattr(post.module, "sigma_star_sq"):
            result["sigma_star"] = float(post.module.sigma_star_sq.sqrt())
        (target / "metrics.json").write_text(json.dumps(result, indent=2))
        results[name] = result
    return results
