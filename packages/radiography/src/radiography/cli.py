"""Command line: `radiography make`, `radiography figure`, `radiography measured`."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tomllib
from collections.abc import Sequence
from pathlib import Path

from radiography.config import RadiographConfig
from radiography.errors import RadiographyInputError
from radiography.io import read_netcdf, write_netcdf
from radiography.presets import COMPONENTS, PRESETS


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="radiography", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    make = sub.add_parser("make", help="synthetic radiographs of a hydro output file")
    make.add_argument("input", type=Path, help="hydro output netCDF (partial_density)")
    make.add_argument("-o", "--output", type=Path, required=True, help="radiograph netCDF")
    make.add_argument("--noise", choices=sorted(PRESETS), default="in_population")
    make.add_argument("--seed", type=int, default=0, help="non-negative integer")
    make.add_argument("--config", type=Path, help="TOML file of RadiographConfig fields")
    make.add_argument("--spectrum", help="mass-attenuation preset (overrides the config)")
    make.add_argument("--point-sampled", action="store_true", help="chords at column centres")
    make.add_argument(
        "--disable",
        action="append",
        default=[],
        choices=COMPONENTS,
        help="switch a noise component off (repeatable)",
    )

    fig = sub.add_parser("figure", help="density, clean, noisy side by side with line-outs")
    fig.add_argument("radiograph", type=Path, help="output of `radiography make`")
    fig.add_argument("-o", "--output", type=Path, required=True, help="image file (png, pdf)")
    fig.add_argument("--density", type=Path, help="the hydro file the radiograph came from")
    fig.add_argument("--time", type=int, default=-1, help="frame index (default: last)")
    fig.add_argument("--x", type=float, default=0.0, help="line-out column position, cm")
    fig.add_argument("--material", help="show this material's partial density")

    meas = sub.add_parser("measured", help="experimental radiograph → model detector grid")
    meas.add_argument("image", type=Path, help="TIFF, PNG or NPY")
    meas.add_argument("--like", type=Path, required=True, help="a radiograph file with the grid")
    meas.add_argument("-o", "--output", type=Path, required=True)
    meas.add_argument("--pixel-pitch", type=float, required=True, help="cm at the detector")
    meas.add_argument("--magnification", type=float, default=1.0)
    meas.add_argument("--axis-column", type=float, required=True)
    meas.add_argument("--z0-row", type=float, required=True)
    meas.add_argument("--flat", type=Path)
    meas.add_argument("--dark", type=Path)
    meas.add_argument("--z-down", action="store_true", help="z grows with the row index")
    return parser


def _make(args: argparse.Namespace) -> None:
    from radiography.pipeline import radiograph

    data = tomllib.loads(args.config.read_text()) if args.config else {}
    cfg = RadiographConfig.from_mapping(data)
    overrides = {"disable": (*cfg.disable, *args.disable)}
    if args.spectrum:
        overrides["spectrum"] = args.spectrum
    if args.point_sampled:
        overrides["pixel_average"] = False
    cfg = dataclasses.replace(cfg, **overrides)
    out = radiograph(read_netcdf(args.input), config=cfg, noise=args.noise, seed=args.seed)
    path = write_netcdf(out, args.output)
    nt, nz, nx = out["noisy"].shape
    print(f"wrote {path}: {nt} frames of {nz} x {nx} detector pixels (clean, noisy, "
          f"areal_density), noise {args.noise}, seed {args.seed}")


def _figure(args: argparse.Namespace) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from radiography.figures import plot_radiograph

    density = read_netcdf(args.density) if args.density else None
    fig = plot_radiograph(
        read_netcdf(args.radiograph), density, time=args.time, x=args.x, material=args.material
    )
    fig.savefig(args.output, dpi=150)


def _measured(args: argparse.Namespace) -> None:
    from radiography.measured import load_measured

    out = load_measured(
        args.image,
        pixel_pitch=args.pixel_pitch,
        magnification=args.magnification,
        axis_column=args.axis_column,
        z0_row=args.z0_row,
        like=read_netcdf(args.like),
        flat=args.flat,
        dark=args.dark,
        z_up=not args.z_down,
    )
    write_netcdf(out, args.output)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `radiography` command; returns the exit status."""
    args = _parser().parse_args(argv)
    handlers = {"make": _make, "figure": _figure, "measured": _measured}
    try:
        handlers[args.command](args)
    except (RadiographyInputError, FileNotFoundError, tomllib.TOMLDecodeError) as err:
        print(f"radiography {args.command}: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
