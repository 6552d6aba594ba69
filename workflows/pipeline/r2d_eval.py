"""R2D-Net in the `reconstruct` stage: radiographs straight to density, scored as the hydro
reconstructions are (the paper's appendix C comparison).

The shipped R2D-Net config (`reconstruct.r2d_net`, default `r2d_net_cpu`) is trained by
`train_stage.run_experiment` (its own manifest, `OUT/train/NAME/`), then every test case's
noisy and OOD radiographs (the speeds and times it was trained on; the last stored time by
default) are mapped to aluminium densities and scored against the shard's with
`density_metrics.region_errors`, case by case and averaged over the cases, whole field and
the speed's ROI. Writes `OUT/reconstruct/r2d_net/metrics.json`.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from .density_metrics import region_errors
from .generate_stage import shard_dir
from .manifest import write_json
from .train_stage import checkpoint


def predict(module, x) -> np.ndarray:
    """Densities (N, C, nz, nr) g/cm³ of normalised inputs x (N, C, nz, 2 nr), in batches."""
    import torch

    from r2pvae.data.normalization import denormalize_density

    module.eval()
    out = []
    with torch.no_grad():
        for start in range(0, x.shape[0], 64):
            out.append(denormalize_density(module(x[start:start + 64])).numpy())
    return np.concatenate(out).astype(np.float64)


def evaluate_r2d(out: Path, name: str, kinds: tuple[str, ...] = ("noisy", "ood")
                 ) -> dict[str, Any]:
    """Case-averaged errors of R2D-Net `name` per radiograph kind and speed (module doc)."""
    import torch

    from r2pvae.data.dataset import ShardDataset
    from r2pvae.data.normalization import DENSITY_SCALE
    from r2pvae.modules import R2DModule

    path = checkpoint(out, name)
    data = torch.load(path, map_location="cpu", weights_only=False).get(
        "datamodule_hyper_parameters", {})
    module = R2DModule.load_from_checkpoint(path, map_location="cpu")
    velocities = tuple(data.get("velocities") or ("high", "low"))
    target = out / "reconstruct" / "r2d_net"
    target.mkdir(parents=True, exist_ok=True)
    times = data.get("times")
    result: dict[str, Any] = {"experiment": name, "checkpoint": str(path.relative_to(out)),
                              "levels": int(module.hparams.levels),
                              "base_channels": int(module.hparams.base_channels), "kinds": {}}
    for kind in kinds:
        ds = ShardDataset([str(shard_dir(out))], kind, velocities, times, split="test",
                          target="density", in_memory=True)
        x = torch.stack([ds[i]["x"] for i in range(len(ds))])
        y = torch.stack([ds[i]["y"] for i in range(len(ds))]).numpy().astype(np.float64)
        start = time.perf_counter()
        pred = predict(module, x)
        nt = len(ds.time_index)
        z, r = np.asarray(ds.layout.z), np.asarray(ds.layout.r)
        speeds = {}
        for v, speed in enumerate(velocities):
            c = v * nt + nt - 1  # channels velocity-major, then time: the last time
            regions = ("whole", f"roi_{speed}")
            per_case = [region_errors(pred[i, c], y[i, c] * DENSITY_SCALE, z, r, regions)
                        for i in range(pred.shape[0])]
            speeds[speed] = {g: {m: float(np.mean([e[g][m] for e in per_case]))
                                 for m in ("rmse", "mae", "linf")} for g in regions}
        if kind == "noisy":
            _figures(out, pred, y * DENSITY_SCALE, z, r, velocities, nt)
        result["kinds"][kind] = {"speeds": speeds, "n_cases": int(pred.shape[0]),
                                 "ms_per_case": round(1e3 * (time.perf_counter() - start)
                                                      / max(pred.shape[0], 1), 2)}
    write_json(target / "metrics.json", result)
    return result


def _figures(out: Path, pred: np.ndarray, true: np.ndarray, z: np.ndarray, r: np.ndarray,
             velocities: tuple[str, ...], nt: int) -> None:
    """For the case the hydro reconstruction's figure shows (`figure_cases` of
    `reconstruct/metrics.json`): truth, R2D-Net's output and its error, beside the error of
    the mean of the posterior's hydro runs, `reconstruct/r2d_net/r2d_<speed>.png`."""
    from .field_figure import field_figure
    from .reconstruct_runs import RunTask, load

    recon = json.loads((out / "reconstruct" / "metrics.json").read_text())
    for v, speed in enumerate(velocities):
        case = recon.get("figure_cases", {}).get(speed)
        if case is None or case >= pred.shape[0]:
            continue
        c = v * nt + nt - 1
        runs = sorted((out / "reconstruct" / "runs" / "noisy").glob(f"case{case:04d}_[0-9]*.npz"))
        hydro = [load(RunTask(case, "noisy", p.stem.split("_")[1], ()), out / "reconstruct"
                      / "runs") for p in runs]
        good = [f[speed] for f, e in hydro if not e]
        panels = [("truth", true[case, c], "density"), ("R2D-Net", pred[case, c], "density"),
                  ("R2D-Net − truth", pred[case, c] - true[case, c], "error")]
        if good:
            panels.append(("hydro mean − truth", np.mean(good, axis=0) - true[case, c],
                           "error"))
        field_figure(out / "reconstruct" / "r2d_net" / f"r2d_{speed}.png", panels, z, r,
                     f"R2D-Net beside the hydro reconstruction, {speed} speed, test case "
                     f"{case}, noisy radiographs")
