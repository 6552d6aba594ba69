"""The r2pvae command line: shipped configs parse, fit writes a checkpoint, sample reads it."""

from __future__ import annotations

import numpy as np
import pytest

from r2pvae.cli import main, resolve_config_args, run_evaluate, run_sample, shipped_configs
from r2pvae.data import ShardDataset

PAPER_MODELS = {"d2p_low", "d2p_medium", "d2p_high", "d2p_high_time_series", "d2p_high_medium",
                "d2p_high_low", "r2p_clean", "r2p_noisy", "r2d_net"}
#: the per-parameter estimators on the R2P-VAE's data (r2pvae README, "Estimators")
ESTIMATOR_CONFIGS = {"r2p_noisy_flow", "r2p_noisy_sigma_per_param"}
#: sized for a machine without a GPU (the study scales): the paper's U-Net, 16 channels
CPU_CONFIGS = {"r2d_net_cpu"}


def test_every_paper_model_has_a_shipped_config(capsys):
    assert set(shipped_configs()) == PAPER_MODELS | ESTIMATOR_CONFIGS | CPU_CONFIGS
    for name in PAPER_MODELS | ESTIMATOR_CONFIGS | CPU_CONFIGS:
        with pytest.raises(SystemExit) as exit_info:
            main(["fit", "--config", name, "--print_config"])
        assert exit_info.value.code in (0, None)
        printed = capsys.readouterr().out
        assert "r2pvae.modules." in printed and "ModelCheckpoint" in printed
        assert "EarlyStopping" in printed and "CSVLogger" in printed
    assert resolve_config_args(["fit", "--config", "r2p_noisy"])[2].endswith("r2p_noisy.yaml")
    assert resolve_config_args(["fit", "--config=nope.yaml"]) == ["fit", "--config=nope.yaml"]


CONFIG = """seed_everything: 3
trainer:
  accelerator: auto
  devices: 1
  max_steps: 6
  log_every_n_steps: 1
  enable_progress_bar: false
  logger:
    class_path: pytorch_lightning.loggers.CSVLogger
    init_args: {{save_dir: {out}, name: fit}}
  callbacks:
    - class_path: pytorch_lightning.callbacks.ModelCheckpoint
      init_args: {{dirpath: {out}/ckpt, monitor: val_loss, save_last: true}}
    - class_path: pytorch_lightning.callbacks.EarlyStopping
      init_args: {{monitor: val_loss, patience: 5}}
model:
  class_path: r2pvae.modules.VAEModule
  init_args: {{lr: 1.0e-3}}
data:
  paths: [{shards}]
  observable: noisy
  velocities: [high, low]
  batch_size: 4
"""


def test_fit_then_sample_from_the_checkpoint(shard_dir, tmp_path):
    out = tmp_path / "run"
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(CONFIG.format(out=out, shards=shard_dir))
    main(["fit", "--config", str(cfg)])
    ckpt = out / "ckpt" / "last.ckpt"
    assert ckpt.exists()
    assert list((out / "fit").glob("version_*/metrics.csv"))
    result = run_sample([str(ckpt), str(shard_dir / "shard-000.h5"), str(shard_dir /
                         "shard-001.h5"), "--n", "300", "-o", str(tmp_path / "post.npz")])
    test = ShardDataset(shard_dir, "noisy", ["high", "low"], split="test")
    truth = np.stack([test[i]["theta"].numpy() for i in range(len(test))])
    saved = np.load(tmp_path / "post.npz")
    assert saved["samples"].shape == (len(test), 300, 9)
    np.testing.assert_array_equal(saved["truth"], truth)
    np.testing.assert_allclose(saved["mean"], result["samples"].mean(1))
    assert np.all(saved["lower_0.9"] <= saved["upper_0.9"])
    assert saved["parameter_names"].tolist()[0] == "rho0"
    metrics = run_evaluate([str(ckpt), str(shard_dir), "--n", "200", "--out",
                            str(tmp_path / "eval")])
    names = set(saved["parameter_names"].tolist())
    assert set(metrics["pearson_r"]) == set(metrics["mape_percent"]) == names
    assert len(metrics["coverage_overall"]) == 19
    for name in ("metrics.json", "parity.png", "calibration.png", "posterior_median_case.png"):
        assert (tmp_path / "eval" / name).stat().st_size > 0


@pytest.mark.parametrize("name", ["d2p_high_time_series", "r2p_noisy", "r2d_net",
                                  "r2p_noisy_flow", "r2p_noisy_sigma_per_param"])
def test_shipped_configs_instantiate_and_run_one_batch(name, shard_dir, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the configs log under ./runs
    main(["fit", "--config", name, "--data.paths", str(shard_dir), "--data.num_workers", "0",
          "--data.batch_size", "2", "--trainer.fast_dev_run", "true",
          "--trainer.accelerator", "cpu"])


@pytest.mark.parametrize("module", ["SigmaPerParamVAEModule", "FlowModule"])
def test_new_estimators_fit_then_sample_through_posterior(module, shard_dir, tmp_path):
    """`r2pvae fit` on the same shards and config layout, then `Posterior.from_checkpoint`
    and `r2pvae sample` give samples in physical units (near the box, untrained)."""
    from r2pvae.inference import Posterior

    out = tmp_path / "run"
    cfg = tmp_path / "tiny.yaml"
    text = CONFIG.format(out=out, shards=shard_dir)
    cfg.write_text(text.replace("r2pvae.modules.VAEModule", f"r2pvae.modules.{module}"))
    main(["fit", "--config", str(cfg)])
    ckpt = out / "ckpt" / "last.ckpt"
    post = Posterior.from_checkpoint(ckpt)
    assert type(post.module).__name__ == module
    result = run_sample([str(ckpt), str(shard_dir), "--n", "50"])
    assert result["samples"].shape[1:] == (50, 9)
    rho0 = result["samples"][..., 0]
    assert np.all(np.isfinite(result["samples"])) and 1.0 < np.median(rho0) < 5.0  # g/cm³
