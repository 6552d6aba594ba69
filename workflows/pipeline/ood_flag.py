"""An out-of-distribution flag: how unlike the training radiographs a radiograph is.

The score is the squared Mahalanobis distance of the R2P-VAE's image embedding
(`ConditionalVAE.features`, the 256 numbers every posterior draw is conditioned on) from the
Gaussian fitted to the training split's embeddings: d² = (h − μ)ᵀ Σ⁻¹ (h − μ), with Σ shrunk
toward its mean eigenvalue (Σ + ε tr(Σ)/D I, ε = `SHRINK`) so that it inverts with fewer
training cases than dimensions. For in-population inputs d² is close to χ²(D)-distributed
(mean D); an input the networks never saw lies further out. The `reconstruct` stage scores
the test split's in-population (`noisy`) and OOD-noise (`ood`) radiographs and gives the ROC
of the flag (in-population = negative, OOD = positive): its area (the probability that an OOD
case scores above an in-population one) and the true-positive rate at a 5 % false-positive
rate, with the threshold that gives it. Writes `OUT/reconstruct/ood/metrics.json` and
`ood.png`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .generate_stage import shard_dir
from .manifest import write_json
from .train_stage import checkpoint

#: covariance shrinkage toward the mean eigenvalue (fraction of tr(Σ)/D on the diagonal)
SHRINK = 1.0e-2
#: the false-positive rate at which the flag's threshold and true-positive rate are reported
FPR = 0.05


def embeddings(net, x) -> np.ndarray:
    """Image embeddings (N, D) of normalised inputs x (N, C, H, W), in batches."""
    import torch

    net.eval()
    with torch.no_grad():
        return np.concatenate([net.features(x[i:i + 128]).double().numpy()
                               for i in range(0, x.shape[0], 128)])


def fit_gaussian(h: np.ndarray, shrink: float = SHRINK) -> tuple[np.ndarray, np.ndarray]:
    """(mean (D,), precision (D, D)) of embeddings h (N, D), the covariance shrunk."""
    mean = h.mean(axis=0)
    cov = np.cov(h, rowvar=False).reshape(h.shape[1], h.shape[1])
    cov = cov + shrink * np.trace(cov) / h.shape[1] * np.eye(h.shape[1])
    return mean, np.linalg.inv(cov)


def mahalanobis2(h: np.ndarray, mean: np.ndarray, precision: np.ndarray) -> np.ndarray:
    """Squared Mahalanobis distances (N,) of h (N, D)."""
    d = h - mean
    return np.einsum("ni,ij,nj->n", d, precision, d)


def roc(negative: np.ndarray, positive: np.ndarray) -> dict[str, Any]:
    """ROC of `score > threshold` flagging positives: (fpr, tpr) over every threshold, the area
    (P(positive > negative) + ½ P(tie), the Mann–Whitney statistic), and the TPR and threshold
    at the largest FPR ≤ `FPR`."""
    thresholds = np.unique(np.concatenate([negative, positive]))[::-1]
    fpr = np.array([0.0, *[(negative >= t).mean() for t in thresholds]])
    tpr = np.array([0.0, *[(positive >= t).mean() for t in thresholds]])
    greater = (positive[:, None] > negative[None, :]).mean()
    ties = (positive[:, None] == negative[None, :]).mean()
    at = np.flatnonzero(fpr <= FPR)[-1]
    return {"auc": float(greater + 0.5 * ties), "fpr": fpr.tolist(), "tpr": tpr.tolist(),
            "tpr_at_fpr": float(tpr[at]), "fpr_used": float(fpr[at]),
            "threshold": float(thresholds[at - 1]) if at > 0 else float("inf")}


def evaluate_ood(out: Path, experiment: str) -> dict[str, Any]:
    """The flag of `experiment`'s embedding on the test split (module doc)."""
    from r2pvae.inference import Posterior
    from r2pvae.io import read_inputs

    post = Posterior.from_checkpoint(checkpoint(out, experiment))
    net = post.module.net
    if not hasattr(net, "features"):
        raise ValueError(f"ood flag: {experiment!r} has no image embedding (features)")
    times, speeds = post.data.get("times"), post.data.get("velocities")
    train, _ = read_inputs([str(shard_dir(out))], post.observable, times, "train", speeds)
    mean, precision = fit_gaussian(embeddings(net, train))
    scores = {}
    for kind in ("noisy", "ood"):
        x, _ = read_inputs([str(shard_dir(out))], kind, times, "test", speeds)
        scores[kind] = mahalanobis2(embeddings(net, x), mean, precision)
    curve = roc(scores["noisy"], scores["ood"])
    result = {"experiment": experiment, "embedding_dim": int(mean.size),
              "n_train": int(train.shape[0]), "n_test": int(scores["noisy"].size),
              "shrink": SHRINK, "median_d2": {k: float(np.median(v)) for k, v in scores.items()},
              **{k: v for k, v in curve.items() if k not in ("fpr", "tpr")}}
    target = out / "reconstruct" / "ood"
    target.mkdir(parents=True, exist_ok=True)
    write_json(target / "metrics.json", result)
    _figure(target / "ood.png", scores, curve, result)
    return result


def _figure(path: Path, scores: dict[str, np.ndarray], curve: dict[str, Any],
            result: dict[str, Any]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    bins = np.logspace(np.log10(max(min(v.min() for v in scores.values()), 1e-3)),
                       np.log10(max(v.max() for v in scores.values())), 40)
    for kind, label in (("noisy", "in-population noise"), ("ood", "OOD noise")):
        a.hist(scores[kind], bins=bins, alpha=0.6, label=label)
    if np.isfinite(result["threshold"]):
        a.axvline(result["threshold"], color="k", lw=1, label=f"threshold (FPR {FPR:.0%})")
    a.set_xscale("log")
    a.set_xlabel("squared Mahalanobis distance of the embedding")
    a.set_ylabel("test cases")
    a.legend(fontsize=8)
    b.plot(curve["fpr"], curve["tpr"])
    b.plot([0, 1], [0, 1], "k:", lw=0.8)
    b.set_xlabel("false-positive rate")
    b.set_ylabel("true-positive rate")
    b.set_title(f"ROC, area {curve['auc']:.3f}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
