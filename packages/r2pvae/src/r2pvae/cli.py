"""``r2pvae`` command line.

* ``r2pvae fit|validate|test|predict --config CONFIG.yaml [--data.paths DIR] ...`` — Lightning
  CLI; CONFIG may also name a shipped config (``r2pvae configs`` lists them).
* ``r2pvae sample CHECKPOINT INPUT... [--n 1000] [--seed 0] [-o OUT.npz]`` — posterior samples
  in physical units, their mean and central credible intervals (see :mod:`r2pvae.io` for the
  input formats).
* ``r2pvae evaluate CHECKPOINT SHARD... [--split test] [--out DIR]`` — Pearson r, MAPE and
  coverage on a split, with parity, calibration and posterior figures.
* ``r2pvae configs`` — the shipped configs and the folder they are in.
"""

from __future__ import annotations

import argparse
import importlib.util
import re
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

CONFIG_DIR = Path(__file__).parent / "configs"


class UsageError(Exception):
    """Bad input, named in one line; `main` prints it and exits with status 2."""


def _one_line(error: BaseException, limit: int = 200) -> str:
    text = " ".join(str(error.args[0] if isinstance(error, KeyError) and error.args
                        else error).split()) or type(error).__name__
    return text if len(text) <= limit else text[:limit - 1] + "…"


def shipped_configs() -> dict[str, Path]:
    """Name → path of the YAML configs shipped in the package."""
    return {p.stem: p for p in sorted(CONFIG_DIR.glob("*.yaml"))}


def resolve_config_args(argv: list[str]) -> list[str]:
    """Replace ``--config NAME`` by the shipped config's path when NAME is not a file."""
    out = list(argv)
    configs = shipped_configs()
    for i, arg in enumerate(out):
        value, prefix = None, ""
        if arg == "--config" and i + 1 < len(out):
            value, i = out[i + 1], i + 1
        elif arg.startswith("--config="):
            value, prefix = arg.split("=", 1)[1], "--config="
        if value is None or Path(value).exists():
            continue
        name = Path(value).stem if value.endswith(".yaml") else value
        if name in configs:
            out[i] = prefix + str(configs[name])
    return out


def check_config_files(argv: list[str]) -> None:
    """Every ``--config`` file exists and is valid YAML, else `UsageError` naming it."""
    import yaml

    for i, arg in enumerate(argv):
        if arg == "--config" and i + 1 < len(argv):
            value = argv[i + 1]
        elif arg.startswith("--config="):
            value = arg.split("=", 1)[1]
        else:
            continue
        path = Path(value)
        if not path.is_file():
            raise UsageError(f"--config {value}: no such file or shipped config (shipped: "
                             f"{', '.join(shipped_configs())})")
        try:
            yaml.safe_load(path.read_text(encoding="utf-8"))
        except yaml.YAMLError as error:
            raise UsageError(f"{path}: not valid YAML: {_one_line(error)}") from None


def _check_data_paths(config) -> None:
    from r2pvae.data.dataset import resolve_paths

    paths = config.get("data", {}).get("paths") if config.get("data") else None
    if paths is None:
        return
    try:
        resolve_paths(paths)
    except FileNotFoundError as error:
        raise UsageError(f"--data.{_one_line(error)}") from None


#: the posterior estimators (r2pvae README): ``model.class_path`` of the shipped configs
ESTIMATOR_CLASSES = ("r2pvae.modules.VAEModule", "r2pvae.modules.SigmaPerParamVAEModule",
                     "r2pvae.modules.FlowModule")


def _model_choices() -> dict[str, tuple[str, ...]]:
    from r2pvae.models.blocks import NORMS
    from r2pvae.models.flow import FLOWS
    from r2pvae.modules.estimator import LR_SCHEDULES

    return {"flow": tuple(FLOWS), "lr_schedule": LR_SCHEDULES, "norm": tuple(NORMS)}


def _check_model_choices(config) -> None:
    """Choice-valued model arguments (flow, lr_schedule, norm) are known, else `UsageError`
    naming the key and value: checked before the trainer is built or the seed is set."""
    model = config.get("model") if config else None
    init_args = model.get("init_args") if model is not None and hasattr(model, "get") else None
    if init_args is None:
        return
    for key, allowed in _model_choices().items():
        value = init_args.get(key) if hasattr(init_args, "get") else None
        if value is not None and value not in allowed:
            raise UsageError(f"--model.init_args.{key}: unknown {value!r}, expected one of "
                             f"{' | '.join(allowed)}")


_PARSER_NOISE = ("Does not validate", "Subtypes:", "Errors:", "Given value", "Expected a <class "
                 "'NoneType'>", "Expected a path but", "Problem with given class_path",
                 "Parser key")


def _parser_error_line(error: BaseException) -> str:
    """jsonargparse's nested, multi-line error as one line: the key, the value and the cause."""
    text = str(error)
    keys = re.findall(r'Parser key "([^"]+)"', text)
    if not keys:
        return _one_line(error)
    key = keys[0] if len(keys) == 1 else f"{keys[0]}.init_args.{keys[-1]}"
    value = re.search(r"Given value: (.+)", text)
    value = value.group(1).strip() if value else ""
    nested = re.fullmatch(r"NestedArg\(key='([^']*)', val='(.*)'\)", value)
    if nested:
        key, value = f"{keys[0]}.init_args.{nested.group(1)}", nested.group(2)
    causes = [line.strip(" -") for line in text.splitlines()
              if line.strip() and not any(noise in line for noise in _PARSER_NOISE)]
    line = f"--{key} {value}: {'; '.join(causes)}"
    if keys[0] == "model":
        line += f" (estimators: {' | '.join(ESTIMATOR_CLASSES)})"
    return _one_line(line, 300)


def _instantiation_error_line(error: BaseException) -> str:
    """The first cause jsonargparse lists for a class that refused its arguments, with the
    class named: "--model r2pvae.modules.FlowModule: input_shape: ... too small ..."."""
    text = str(error)
    causes = re.findall(r"^\s*- (.+)$", text, flags=re.MULTILINE)
    causes = [c for c in causes if "Expected a <class 'NoneType'>" not in c]
    class_path = re.search(r"class_path='([^']+)'", text)
    where = f"--model {class_path.group(1)}" if class_path else "--model"
    return _one_line(f"{where}: {causes[0] if causes else _one_line(error)}", 300)


def run_lightning(argv: list[str]) -> None:
    """LightningCLI over any LightningModule with the shard DataModule."""
    import pytorch_lightning as pl
    from pytorch_lightning.cli import LightningCLI

    from r2pvae.data.datamodule import ShardDataModule

    check_config_files(argv)

    class CLI(LightningCLI):
        def parse_arguments(self, parser, args) -> None:
            super().parse_arguments(parser, args)  # then the seed is set: check before it
            subcommand = self.config.get("subcommand")
            config = self.config.get(subcommand) if subcommand else self.config
            _check_data_paths(config)
            _check_model_choices(config)

        def add_arguments_to_parser(self, parser) -> None:
            parser.link_arguments("data.input_shape", "model.init_args.input_shape",
                                  apply_on="instantiate")

        def instantiate_classes(self) -> None:
            try:
                super().instantiate_classes()
            except ValueError as error:  # a class's own check, wrapped by jsonargparse
                if "Does not validate against any of the Union subtypes" not in str(error):
                    raise
                raise UsageError(_instantiation_error_line(error)) from None

        def instantiate_trainer(self, **kwargs) -> pl.Trainer:
            trainer = super().instantiate_trainer(**kwargs)
            if importlib.util.find_spec("tensorboard") is not None and trainer.loggers:
                from pytorch_lightning.loggers import TensorBoardLogger

                if not any(isinstance(lg, TensorBoardLogger) for lg in trainer.loggers):
                    root = trainer.loggers[0].save_dir
                    trainer.loggers = [*trainer.loggers, TensorBoardLogger(root, name="tb")]
            return trainer

    with warnings.catch_warnings():
        # argv is sys.argv with shipped config names resolved: passing both is intended
        warnings.filterwarnings("ignore", message="LightningCLI's args parameter")
        # parse errors are raised (not printed with the usage) and shown as one line
        no_exit = {"exit_on_error": False}
        parser_kwargs = {**no_exit, **{name: no_exit for name in LightningCLI.subcommands()}}
        try:
            CLI(pl.LightningModule, ShardDataModule, subclass_mode_model=True,
                seed_everything_default=0, args=argv, save_config_kwargs={"overwrite": True},
                parser_kwargs=parser_kwargs)
        except argparse.ArgumentError as error:
            raise UsageError(_parser_error_line(error)) from None


def _sample_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="r2pvae sample", description="Posterior samples from an "
                                "estimator's checkpoint for radiograph (or density) files.")
    p.add_argument("checkpoint")
    p.add_argument("inputs", nargs="+", help=".npy, .nc (one per velocity) or .h5 shards")
    p.add_argument("--n", type=int, default=1000, help="samples per input (default 1000)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--levels", type=float, nargs="+", default=[0.5, 0.9, 0.95])
    p.add_argument("--split", default="test", help="split to read from .h5 shards")
    p.add_argument("-o", "--output", default=None, help="write samples and summary (.npz)")
    return p


def load_posterior(path: str):
    """The checkpoint's `Posterior`, or `UsageError` naming a file that is not one."""
    from r2pvae.inference import Posterior

    if not Path(path).is_file():
        raise UsageError(f"{path}: no such checkpoint file")
    try:
        return Posterior.from_checkpoint(path)
    except Exception as error:  # torch.load and Lightning raise many kinds on a non-checkpoint
        raise UsageError(f"{path}: not a posterior checkpoint of r2pvae fit "
                         f"({type(error).__name__}: {_one_line(error, 120)})") from None


def read_user_inputs(paths: Sequence[str], post, split: str):
    """`r2pvae.io.read_inputs` for the checkpoint, with unreadable files as `UsageError`."""
    import h5py

    from r2pvae.io import read_inputs

    for path in paths:
        p = Path(path)
        if not p.exists():
            raise UsageError(f"{p}: no such file or folder")
        if p.is_file() and p.suffix in (".nc", ".h5"):
            try:
                h5py.File(p, "r").close()
            except OSError as error:
                kind = "netCDF-4" if p.suffix == ".nc" else "HDF5 shard"
                raise UsageError(f"{p}: not a readable {kind} file ({_one_line(error)})"
                                 ) from None
    try:
        return read_inputs(paths, post.observable, post.data.get("times"), split,
                           post.data.get("velocities"))
    except (OSError, KeyError, ValueError) as error:
        raise UsageError(_one_line(error)) from None


def run_sample(argv: list[str]) -> dict[str, np.ndarray]:
    """The ``sample`` subcommand; returns what it writes."""
    args = _sample_parser().parse_args(argv)
    post = load_posterior(args.checkpoint)
    x, truth = read_user_inputs(args.inputs, post, args.split)
    s = post.summarize(x, args.n, args.seed, args.levels)
    out = {"samples": s.samples, "mean": s.mean, "std": s.std,
           "parameter_names": np.array(s.parameter_names), "units": np.array(post.units)}
    for level, (lo, hi) in s.intervals.items():
        out[f"lower_{level:g}"], out[f"upper_{level:g}"] = lo, hi
    if truth is not None:
        out["truth"] = truth
    _print_summary(s, post.units, max(args.levels))
    if args.output:
        np.savez(args.output, **out)
    return out


def _print_summary(s, units: Sequence[str], level: float) -> None:
    lo, hi = s.intervals[float(level)]
    for b in range(min(len(s.mean), 5)):
        print(f"input {b}: mean and {level:.0%} central interval")
        for d, name in enumerate(s.parameter_names):
            print(f"  {name:>7s} = {s.mean[b, d]:.5g}  [{lo[b, d]:.5g}, {hi[b, d]:.5g}] {units[d]}")
    if len(s.mean) > 5:
        print(f"... {len(s.mean) - 5} more inputs")


def run_evaluate(argv: list[str]) -> dict:
    """The ``evaluate`` subcommand; returns the metrics it writes."""
    from r2pvae.evaluate import evaluate

    p = argparse.ArgumentParser(prog="r2pvae evaluate", description="Metrics and figures of an "
                                "estimator's checkpoint on one split of dataset shards.")
    p.add_argument("checkpoint")
    p.add_argument("shards", nargs="+")
    p.add_argument("--split", default="test")
    p.add_argument("--n", type=int, default=1000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="evaluation")
    args = p.parse_args(argv)
    post = load_posterior(args.checkpoint)
    x, truth = read_user_inputs(args.shards, post, args.split)
    if truth is None:
        raise UsageError("needs .h5 shards (they hold the true parameters)")
    if len(truth) < 2:
        raise UsageError(f"--split {args.split}: {len(truth)} case(s) in {' '.join(args.shards)}"
                         "; Pearson r and coverage need at least 2")
    result = evaluate(post, x, truth, args.out, args.n, args.seed)
    for name in result["parameter_names"]:
        print(f"{name:>7s}  r = {result['pearson_r'][name]:.3f}  "
              f"MAPE = {result['mape_percent'][name]:.3f} %")
    print(f"figures and metrics.json in {args.out}")
    return result


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``r2pvae`` script."""
    argv = list(sys.argv[1:] if argv is None else argv)
    command = argv[0] if argv else ""
    try:
        if command == "sample":
            run_sample(argv[1:])
        elif command == "evaluate":
            run_evaluate(argv[1:])
        elif command == "configs":
            print(f"configs in {CONFIG_DIR}:")
            for name in shipped_configs():
                print(f"  {name}")
        else:
            run_lightning(resolve_config_args(argv))
    except UsageError as error:
        print(f"r2pvae {command}: error: {error}".replace("  ", " "), file=sys.stderr)
        raise SystemExit(2) from None


if __name__ == "__main__":
    main()
