"""`r2pvae` user errors are one line on stderr with exit status 2, never a traceback.

Before: a truncated or non-netCDF input and a file that is not a checkpoint ended in
tracebacks, a YAML syntax error printed several lines, `fit` with a missing data folder
failed deep inside the trainer, `evaluate` on one case gave r = nan and a RuntimeWarning,
and every Lightning call printed a warning about its own `args`.
"""

from __future__ import annotations

import subprocess
import sys
import warnings

import pytest

from r2pvae.cli import main
from r2pvae.data.synthetic import make_layout, write_synthetic

FIT = """seed_everything: 3
trainer:
  default_root_dir: {out}
  max_steps: 2
  enable_progress_bar: false
  enable_model_summary: false
  logger: false
  callbacks:
    - class_path: pytorch_lightning.callbacks.ModelCheckpoint
      init_args: {{dirpath: {out}, save_last: true}}
model:
  class_path: r2pvae.modules.VAEModule
data:
  paths: [{shards}]
  observable: noisy
  velocities: [high, low]
  batch_size: 4
"""


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """Synthetic shards, a fit config over them and its checkpoint (two steps)."""
    root = tmp_path_factory.mktemp("trained")
    shards = root / "shards"
    shards.mkdir()
    layout = make_layout()
    write_synthetic(shards / "shard-000.h5", layout, 10, first_id=0, seed=1)
    write_synthetic(shards / "shard-001.h5", layout, 10, first_id=10, seed=2)
    config = root / "fit.yaml"
    config.write_text(FIT.format(out=root / "ckpt", shards=shards))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        main(["fit", "--config", str(config)])
    return {"root": root, "shards": shards, "config": config,
            "ckpt": root / "ckpt" / "last.ckpt", "layout": layout}


def fails_on_one_line(argv: list[str], capsys, *needles: str) -> str:
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize("damage", ["truncated", "text"])
def test_sample_refuses_an_unreadable_netcdf_input(damage, trained, tmp_path, capsys):
    bad = tmp_path / "bad.nc"
    shard = (trained["shards"] / "shard-000.h5").read_bytes()
    bad.write_bytes(shard[:3000] if damage == "truncated" else b"time,rho\n0,1\n")
    fails_on_one_line(["sample", str(trained["ckpt"]), str(bad), "--n", "5"], capsys,
                      "r2pvae sample: error:", str(bad))


@pytest.mark.parametrize("what", ["text", "missing", "shard"])
def test_sample_refuses_a_file_that_is_not_a_checkpoint(what, trained, tmp_path, capsys):
    path = {"text": tmp_path / "notes.ckpt", "missing": tmp_path / "none.ckpt",
            "shard": trained["shards"] / "shard-000.h5"}[what]
    if what == "text":
        path.write_text("not a checkpoint")
    fails_on_one_line(["sample", str(path), str(trained["shards"]), "--n", "5"], capsys,
                      str(path), "checkpoint")


def test_evaluate_refuses_a_split_of_one_case(trained, tmp_path, capsys):
    one = tmp_path / "one"
    one.mkdir()
    write_synthetic(one / "shard-000.h5", trained["layout"], 5, seed=3)  # one test case
    fails_on_one_line(["evaluate", str(trained["ckpt"]), str(one), "--n", "20", "--out",
                       str(tmp_path / "eval")], capsys, "test", "1 case", "at least 2")
    assert not (tmp_path / "eval").exists()


def test_fit_with_a_missing_data_folder_is_one_line(trained):
    """In a subprocess: Lightning's own log lines (the seed) must not come first."""
    result = subprocess.run([sys.executable, "-m", "r2pvae.cli", "fit", "--config",
                             str(trained["config"]), "--data.paths", "/no/such/dir"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert lines[0].startswith("r2pvae fit: error:") and "/no/such/dir" in lines[0]


def test_fit_with_a_yaml_syntax_error_is_one_line(tmp_path, capsys):
    bad = tmp_path / "broken.yaml"
    bad.write_text("trainer:\n  max_steps: [1\n")
    fails_on_one_line(["fit", "--config", str(bad)], capsys, str(bad), "YAML")


def test_fit_with_a_missing_config_is_one_line(tmp_path, capsys):
    fails_on_one_line(["fit", "--config", str(tmp_path / "nope.yaml")], capsys, "nope.yaml")


def test_lightning_calls_print_no_warning_about_their_arguments():
    result = subprocess.run([sys.executable, "-m", "r2pvae.cli", "fit", "--config", "d2p_low",
                             "--print_config"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "args parameter" not in result.stderr and result.stderr.strip() == "", result.stderr


@pytest.mark.parametrize(("args", "needles"), [
    (["--model", "r2pvae.modules.NoSuchModule"], ["--model r2pvae.modules.NoSuchModule",
                                                  "FlowModule"]),
    (["--model.init_args.flow", "realnvp"], ["--model.init_args.flow", "'realnvp'", "nsf"]),
    (["--model.init_args.lr_schedule", "step"], ["--model.init_args.lr_schedule", "'step'"]),
    (["--model.init_args.no_such_key", "3"], ["--model.init_args.no_such_key", "not accepted"]),
    (["--model.init_args.transforms", "abc"], ["--model.init_args.transforms abc", "int"]),
])
def test_fit_with_a_bad_model_setting_is_one_line(args, needles, trained, capsys):
    """An unknown estimator class, flow kind, schedule or key: one line naming key and value."""
    fails_on_one_line(["fit", "--config", "r2p_noisy_flow", "--data.paths",
                       str(trained["shards"]), *args], capsys, "r2pvae fit: error:", *needles)


def test_posterior_names_an_unknown_estimator_kind(trained, tmp_path):
    import torch

    from r2pvae.inference import Posterior

    ckpt = torch.load(trained["ckpt"], weights_only=False)
    ckpt["r2pvae_estimator"] = "gp"
    bad = tmp_path / "bad.ckpt"
    torch.save(ckpt, bad)
    with pytest.raises(ValueError, match="r2pvae_estimator: unknown 'gp'"):
        Posterior.from_checkpoint(bad)


@pytest.mark.parametrize("config", ["r2p_noisy", "r2p_noisy_flow"])
def test_fit_with_a_model_that_refuses_the_data_shape_is_one_error_line(config, trained, capsys):
    """A class's own check at instantiation (here: too deep for 64 × 64): one error line, no
    traceback (Lightning's seed line may come before it)."""
    capsys.readouterr()
    with pytest.raises(SystemExit) as info:
        main(["fit", "--config", config, "--data.paths", str(trained["shards"]),
              "--model.init_args.n_blocks", "9"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if "error:" in line]
    assert "Traceback" not in err and len(errors) == 1, err
    assert "r2pvae.modules." in errors[0] and "too small for 9" in errors[0]
