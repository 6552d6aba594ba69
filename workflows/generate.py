"""Generate the σ-VAE training data: sampled parameters → flyer-plate runs → radiographs → shards.

    python workflows/generate.py run demo --out data/demo            # all cores, local pool
    python workflows/generate.py run paper --out /scratch/al --dask  # Dask LocalCluster
    python workflows/generate.py run paper --out /scratch/al --scheduler tcp://head:8786
    python workflows/generate.py run paper --out /scratch/al --shard 3 --of 8   # SLURM array
    python workflows/generate.py merge /scratch/al                   # after all shards
    python workflows/generate.py check /scratch/al
    python workflows/generate.py repair /scratch/al   # then rerun: remakes what check rejects

`CONFIG` is `demo`, `paper` or a .yaml/.toml file; `-s key=value` overrides a dotted key (the
value read as YAML, numbers as written: `-s n_samples=20 -s scene.velocities=[high]
-s sampling.box.ce=[5.1e5,5.2e5]`). The whole config is checked before the out directory is
touched. Rerunning the same command resumes; a second run of the same part is refused.
Exit status: 0 done (failed samples are listed, and counted in the manifest), 1 a check or
merge found problems, 2 bad input (or the part is already running), 3 the solver cannot run
the scene yet. See workflows/README.md.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

# One sample per core: keep BLAS/OpenMP pools single-threaded in this process and in every
# worker it forks or spawns (set before numpy loads; an explicit setting wins).
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
sys.path.insert(0, str(Path(__file__).resolve().parent))

from datagen.check import DatasetError, check, merge, repair, summary  # noqa: E402
from datagen.config import ConfigError, load_config, parse_overrides  # noqa: E402
from datagen.store import PartBusyError  # noqa: E402


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="generate.py", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="generate (or resume) a dataset")
    run.add_argument("config", help="demo | paper | a .yaml/.toml file")
    run.add_argument("--out", required=True, type=Path, help="dataset directory")
    run.add_argument("-s", "--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a config key (repeatable)")
    run.add_argument("--workers", type=int, default=None,
                     help="processes (local pool) or LocalCluster workers; default all cores")
    run.add_argument("--dask", action="store_true", help="run on a Dask LocalCluster")
    run.add_argument("--scheduler", default=None, metavar="ADDRESS",
                     help="run on the Dask scheduler at ADDRESS (e.g. tcp://head:8786)")
    run.add_argument("--shard", type=int, default=0, help="this part's index i (0-based)")
    run.add_argument("--of", type=int, default=1, help="number of parts N")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    merge_p = sub.add_parser("merge", help="check and merge the parts of a split run")
    merge_p.add_argument("sources", nargs="+", type=Path, help="directories holding parts")
    merge_p.add_argument("--out", type=Path, default=None, help="destination (default: first)")
    check_p = sub.add_parser("check", help="verify checksums, schema and coverage")
    check_p.add_argument("out", type=Path)
    repair_p = sub.add_parser("repair", help="drop what check rejects, so a rerun remakes it")
    repair_p.add_argument("out", type=Path)
    return parser


def _check(out: Path) -> int:
    problems = check(out)
    for problem in problems:
        print(f"BAD {problem}")
    if problems:
        print(f"{len(problems)} problem(s); `generate.py repair {out}` and a rerun of the "
              "run command remake bad shards")
        return 1
    print(f"ok: {summary(out)}")
    return 0


def _repair(out: Path) -> int:
    done = repair(out)
    for line in done:
        print(line)
    if any(line.startswith("dropped") for line in done):
        print(f"now rerun the run command (each part) with --out {out} to remake the "
              "dropped shards")
    elif not done:
        print("nothing to repair")
    return 0


def _run(args: argparse.Namespace) -> int:
    config = load_config(args.config, parse_overrides(args.set))
    if args.workers is not None and args.workers < 1:
        raise ConfigError("--workers", f"must be ≥ 1, got {args.workers}")
    from datagen.generate import generate  # hydro and radiography: after the config's check

    report = generate(config, args.out, workers=args.workers, scheduler=args.scheduler,
                      dask=args.dask, part=args.shard, of=args.of,
                      progress=not args.no_progress)
    print(f"{config.name}: {report.made} samples made, {report.skipped} already done, "
          f"{report.shards_written} shards written in {report.seconds:.1f} s")
    for failure in report.failed:
        print(f"FAILED sample {failure['sample_id']} ({failure['velocity']}): "
              f"{failure['error'].splitlines()[-1]}")
    if report.manifest:
        print(f"manifest: {report.manifest}")
    elif args.of > 1:
        print(f"part {args.shard} of {args.of} done; run `generate.py merge {args.out}` "
              "when every part is")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.command == "run":
            return _run(args)
        if args.command == "merge":
            path = merge(args.sources, args.out or args.sources[0])
            print(f"merged: {path}")
            return 0
        return _check(args.out) if args.command == "check" else _repair(args.out)
    except DatasetError as error:
        print(error, file=sys.stderr)
        return 1
    except PartBusyError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    except NotImplementedError as error:  # hydro's UnsupportedSceneError
        print(f"error: the solver cannot run this scene yet: {error}", file=sys.stderr)
        return 3
    except (ConfigError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
