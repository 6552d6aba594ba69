"""Command line: `hydro list`, `hydro show NAME_OR_TOML [-s key=value]...`,
`hydro impedance NAME_OR_TOML [-s ...] [--flyer steel --target aluminum] -o FIG.png`,
`hydro run NAME_OR_TOML [-s key=value]... -o OUT.nc [--progress]`."""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence

from hydro.scene import SceneError, load_scene
from hydro.scene.overrides import parse_assignment
from hydro.scenes import builtin_scenes, scene_description


def _overrides(assignments: Sequence[str]) -> dict:
    return dict(parse_assignment(a) for a in assignments)


def _cmd_list(args: argparse.Namespace) -> int:
    for name in builtin_scenes():
        print(f"{name:24s} {scene_description(name)}")
    return 0


def _cmd_show(args: argparse.Namespace) -> int:
    scene = load_scene(args.scene, _overrides(args.set))
    print(scene.toml, end="")
    return 0


def _cmd_impedance(args: argparse.Namespace) -> int:
    from hydro.figures.impedance import impedance_table, plot_impedance_match
    from hydro.output import check_writable

    if args.output:
        check_writable(args.output)
    scene = load_scene(args.scene, _overrides(args.set))
    flyer_region = scene.region(args.flyer_region)
    speed = abs(flyer_region.velocity_z) if args.speed is None else args.speed
    flyer = scene.materials[flyer_region.material]
    target = scene.materials[args.target]
    rows = impedance_table(flyer, target, [speed])
    for row in rows:
        print(
            ", ".join(
                f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in row.items()
            )
        )
    if args.output:
        plot_impedance_match(flyer, target, {f"{speed:.3g} cm/s": speed}, args.output)
        print(f"wrote {args.output}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from hydro.output import check_writable, write_netcdf
    from hydro.run import run
    from hydro.solver import SolverError, UnsupportedSceneError

    check_writable(args.output)
    overrides = _overrides(args.set)
    if args.threads is not None:
        overrides["solver.threads"] = args.threads
    scene = load_scene(args.scene, overrides)
    try:
        ds = run(scene, progress=args.progress)
    except (SolverError, UnsupportedSceneError) as error:
        print(f"hydro: run failed: {error}", file=sys.stderr)
        return 3
    write_netcdf(ds, args.output)
    print(f"wrote {args.output}: {ds.attrs['steps']} steps, {ds.attrs['wall_seconds']:.2f} s")
    return 0


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line, `hydro: warning: ...`, on stderr."""
    print(f"hydro: warning: {message}", file=sys.stderr if file is None else file)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hydro", description="Eulerian Lagrange-remap hydrocode")
    sub = parser.add_subparsers(dest="command", required=True)

    sub.add_parser("list", help="list the built-in scenes").set_defaults(func=_cmd_list)

    show = sub.add_parser("show", help="validate a scene and print its resolved TOML")
    show.add_argument("scene", help="built-in scene name or TOML path")
    show.add_argument(
        "-s",
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="dotted-key override, e.g. -s regions.flyer.velocity_z=-5e4",
    )
    show.set_defaults(func=_cmd_show)

    imp = sub.add_parser("impedance", help="planar impedance match of a scene's flyer on a target")
    imp.add_argument("scene", help="built-in scene name or TOML path")
    imp.add_argument("-s", "--set", action="append", default=[], metavar="KEY=VALUE")
    imp.add_argument("--flyer-region", default="flyer", help="region whose material and speed fly")
    imp.add_argument("--target", default="aluminum", help="target material name")
    imp.add_argument(
        "--speed", type=float, default=None, help="impact speed, cm/s (default: the flyer's)"
    )
    imp.add_argument("-o", "--output", default=None, help="PNG of the P–u plane")
    imp.set_defaults(func=_cmd_impedance)

    runp = sub.add_parser("run", help="run a scene and write its output dataset (netCDF4)")
    runp.add_argument("scene", help="built-in scene name or TOML path")
    runp.add_argument("-s", "--set", action="append", default=[], metavar="KEY=VALUE")
    runp.add_argument("-o", "--output", required=True, help="netCDF file to write")
    runp.add_argument("--progress", action="store_true", help="progress bar in simulated time")
    runp.add_argument("--threads", type=int, default=None, metavar="N",
                      help="threads of the run (sets solver.threads; fields identical for any N)")
    runp.set_defaults(func=_cmd_run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `hydro` command."""
    args = build_parser().parse_args(argv)
    warnings.showwarning = _show_warning
    try:
        return args.func(args)
    except (SceneError, KeyError, ValueError) as error:
        print(f"hydro: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
