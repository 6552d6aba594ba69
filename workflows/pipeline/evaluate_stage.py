"""Stage `evaluate`: every trained experiment on the test split, with `r2pvae.evaluate`.

Per experiment `OUT/evaluate/NAME/`: `metrics.json` (Pearson r and MAPE of the posterior mean
per parameter, as the paper defines them; central-interval coverage at 0.05 … 0.95 with the
binomial band; SBC rank p-values), `parity.png`, `calibration.png`, `sbc_ranks.png` and
`posterior_median_case.png`: the figures of the paper's R2P-VAE section.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

from .config import StudyConfig
from .generate_stage import shard_dir
from .train_stage import checkpoint


def evaluate_experiment(config: StudyConfig, out: Path, experiment: str) -> dict[str, Any]:
    """Metrics and figures of one experiment; returns its metrics with timings added."""
    from r2pvae.evaluate import evaluate
    from r2pvae.inference import Posterior
    from r2pvae.io import read_inputs

    post = Posterior.from_checkpoint(checkpoint(out, experiment))
    x, truth = read_inputs([str(shard_dir(out))], post.observable, post.data.get("times"),
                           "test", post.data.get("velocities"))
    if truth is None:
        raise ValueError(f"evaluate: no true parameters in {shard_dir(out)}")
    start = time.perf_counter()
    target = out / "evaluate" / experiment
    result = evaluate(post, x, truth, target, config.evaluate.n_posterior, config.evaluate.seed)
    wall = time.perf_counter() - start
    result["ms_per_case"] = round(1e3 * wall / truth.shape[0], 2)
    result["input_shape"] = list(post.module.net.input_shape)
    result["n_blocks"] = int(post.module.net.n_blocks)
    result["sigma_star"] = float(post.module.sigma_star_sq.sqrt())
    (target / "metrics.json").write_text(json.dumps(result, indent=2))
    return result
