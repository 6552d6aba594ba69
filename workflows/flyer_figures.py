"""Figures of the paper's flyer-plate experiment, like its figure 1(b).

Runs the built-in `flyer_plate` scene at the paper's resolution (64 × 488, 12 µs; aluminium
of the paper's "density / radiograph visualisation" row) for the high (5e5 cm/s) and the low
(5e4 cm/s) impact speed with outputs at 0, 2, …, 12 µs, and draws into
packages/hydro/docs/figures/:

* ``flyer_density_high.png``, ``flyer_density_low.png``: density of steel and aluminium
  (partial densities, one colour scale each) at the seven times, the r–z plane mirrored about
  the axis;
* ``flyer_lineout.png``: aluminium and steel density along r = 0.125 cm against z at each time
  for both speeds, with the aluminium's precursor and compaction states of the planar impact
  match (`hydro.exact.planar_impact`) drawn as dashed levels.

It also prints a markdown table of the front positions read from the line-out (the numbers
quoted in packages/hydro/docs/flyer_plate.md) against those of the planar impact. Runs are
cached as netCDF under out/flyer/ (git-ignored); ``--fresh`` reruns them.

    python workflows/flyer_figures.py [--fresh] [--nr 64 --nz 488]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "packages" / "hydro" / "docs" / "figures"
CACHE = ROOT / "out" / "flyer"
TIMES_US = tuple(range(0, 13, 2))  # µs
LINE_R = 0.125  # cm, the line-out radius
SAMPLE_TOP = 10.0  # cm, top of the aluminium sample (flyer_plate.toml)
FLYER_BOTTOM = 10.1  # cm, lower face of the flyer at t = 0
FLYER_THICKNESS = 2.0  # cm
WALL_R = 1.375  # cm, a line-out next to the case wall (inner face at 1.5 cm)


def simulate(velocity: str, nr: int, nz: int, fresh: bool = False) -> xr.Dataset:
    """The flyer plate at `velocity` (name) on nr × nz with outputs at TIMES_US (cached)."""
    path = CACHE / f"flyer_{velocity}_{nr}x{nz}_series.nc"
    if path.exists() and not fresh:
        return xr.load_dataset(path)
    from hydro import load_scene, run
    from hydro.scenes.flyer_plate import overrides

    over = {**overrides(velocity), "grid.nr": nr, "grid.nz": nz,
            "time.outputs": [t * 1e-6 for t in TIMES_US]}
    ds = run(load_scene("flyer_plate", over))
    CACHE.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path)
    return ds


def lineout(ds: xr.Dataset, material: str) -> xr.DataArray:
    """Partial density (g/cm³) of `material` along r = LINE_R, (time, z)."""
    return ds["partial_density"].sel(material=material).interp(r=LINE_R)


def impact(velocity: str):
    """The planar impact match of the scene's steel on its aluminium at `velocity`."""
    from hydro import load_scene
    from hydro.exact import planar_impact
    from hydro.scenes.flyer_plate import overrides, speed

    scene = load_scene("flyer_plate", overrides(velocity))
    return planar_impact(scene.materials["steel"], scene.materials["aluminum"], speed(velocity))


def draw_density(ds: xr.Dataset, velocity: str, path: Path) -> None:
    """Seven panels of steel and aluminium density, mirrored about the axis."""
    import matplotlib.pyplot as plt

    r, z = ds["r"].values, ds["z"].values
    rr = np.concatenate([-r[::-1], r])
    fig, axes = plt.subplots(1, len(TIMES_US), figsize=(12, 5.4), sharey=True)
    fig.subplots_adjust(left=0.05, right=0.99, top=0.88, bottom=0.27, wspace=0.08)
    for ax, t in zip(axes, TIMES_US, strict=True):
        snap = ds.sel(time=t * 1e-6, method="nearest")
        al = snap["partial_density"].sel(material="aluminum").values
        st = snap["partial_density"].sel(material="steel").values
        al_img = np.ma.masked_less(np.concatenate([al[:, ::-1], al], axis=1), 0.05)
        st_img = np.ma.masked_less(np.concatenate([st[:, ::-1], st], axis=1), 0.5)
        im_al = ax.pcolormesh(rr, z, al_img, cmap="viridis", vmin=2.0, vmax=4.0,
                              shading="nearest", rasterized=True)
        im_st = ax.pcolormesh(rr, z, st_img, cmap="Reds", vmin=6.0, vmax=10.0,
                              shading="nearest", rasterized=True)
        ax.set_title(f"{t} µs", fontsize=9)
        ax.set_xlabel("r (cm)", fontsize=8)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
    axes[0].set_ylabel("z (cm)")
    for image, x0, label in ((im_al, 0.08, "aluminium ρ (g/cm³)"),
                             (im_st, 0.55, "steel ρ (g/cm³)")):
        fig.colorbar(image, cax=fig.add_axes((x0, 0.08, 0.38, 0.03)), orientation="horizontal",
                     label=label)
    fig.suptitle(f"flyer plate, {velocity} speed ({_speed(velocity):.0e} cm/s): density")
    fig.savefig(path, dpi=70)
    plt.close(fig)


def draw_lineouts(runs: dict[str, xr.Dataset], path: Path) -> None:
    """Aluminium and steel density along r = LINE_R, both speeds, every output time."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 3.3 * len(runs)))
    colours = plt.cm.plasma(np.linspace(0.0, 0.85, len(TIMES_US)))
    for ax, (velocity, ds) in zip(np.atleast_1d(axes), runs.items(), strict=True):
        al, st = lineout(ds, "aluminum"), lineout(ds, "steel")
        for t, colour in zip(TIMES_US, colours, strict=True):
            ax.plot(ds["z"], al.sel(time=t * 1e-6, method="nearest"), color=colour,
                    label=f"{t} µs")
            ax.plot(ds["z"], st.sel(time=t * 1e-6, method="nearest"), color=colour, ls=":")
        match = impact(velocity)
        for front in match.target.fronts:
            ax.axhline(front.behind.rho, color="k", ls="--", lw=0.7)
        ax.set_title(f"{velocity} speed, r = {LINE_R} cm: aluminium (solid), steel (dotted); "
                     "dashed: planar-impact states behind the aluminium's fronts", fontsize=9)
        if velocity == "low":
            ax.set_xlim(6.0, 12.3)
        ax.set_xlabel("z (cm)")
        ax.set_ylabel("ρ (g/cm³)")
        ax.legend(fontsize=7, ncol=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=70)
    plt.close(fig)


def _speed(velocity: str) -> float:
    from hydro.scenes.flyer_plate import speed

    return speed(velocity)


def _lowest_above(z: np.ndarray, values: np.ndarray, level: float, z_max: float) -> float:
    """Lowest z < z_max where `values` exceed `level` (NaN if none)."""
    hit = np.nonzero((values > level) & (z < z_max))[0]
    return float(z[hit[0]]) if hit.size else float("nan")


def _highest_above(z: np.ndarray, values: np.ndarray, level: float, z_min: float) -> float:
    hit = np.nonzero((values > level) & (z > z_min))[0]
    return float(z[hit[-1]]) if hit.size else float("nan")


def fronts(ds: xr.Dataset, velocity: str) -> list[dict[str, float]]:
    """Front positions (cm) on the line-out at each time > 0, with the planar-impact ones.

    Aluminium fronts: lowest z where its density passes half-way from the state ahead to the
    state behind the front (precursor, then compaction). Steel: the flyer's elastic precursor,
    the highest z where the flyer's steel passes half-way from 7.81 to its elastic state.
    Steel fronts are read only until they reach the flyer's rear (2 cm at U in the flyer's
    frame); after that the rear's release wave runs back through the flyer. The aluminium's
    last front is also read at r = WALL_R, next to the case wall. The impact time is the gap
    (0.1 cm) over the speed; the exact front at time t is at
    z = 10 − U (t − t_impact) in the aluminium and 10 − up (t − t_i) + (U − v)(t − t_i) in the
    flyer (U relative to the unshocked flyer).
    """
    v = _speed(velocity)
    match = impact(velocity)
    t_hit = (FLYER_BOTTOM - SAMPLE_TOP) / v
    z = ds["z"].values
    al, st = lineout(ds, "aluminum"), lineout(ds, "steel")
    rho_al0 = match.target.ahead.rho
    rows = []
    for t in TIMES_US[1:]:
        ts = t * 1e-6
        if ts <= t_hit * (1.0 + 1e-9):
            continue
        dt = ts - t_hit
        interface = SAMPLE_TOP - match.up * dt
        a = al.sel(time=ts, method="nearest").values
        s = st.sel(time=ts, method="nearest").values
        row = {"t_us": float(t), "interface_exact": interface}
        ahead = rho_al0
        for i, front in enumerate(match.target.fronts):
            level = 0.5 * (ahead + front.behind.rho)
            row[f"al_{i}_sim"] = _lowest_above(z, a, level, interface - 0.1)
            row[f"al_{i}_exact"] = SAMPLE_TOP - front.speed * dt
            ahead = front.behind.rho
        steel0 = match.flyer.ahead.rho
        for i, front in enumerate(match.flyer.fronts):
            level = 0.5 * (steel0 + front.behind.rho)
            reached_rear = dt > FLYER_THICKNESS / front.speed
            row[f"st_{i}_sim"] = np.nan if reached_rear else \
                _highest_above(z, s, level, interface + 0.1)
            row[f"st_{i}_exact"] = np.nan if reached_rear else \
                interface + (front.speed - (v - match.up)) * dt
            steel0 = front.behind.rho
        last = match.target.fronts[-1]
        level = 0.5 * (match.target.fronts[-2].behind.rho if len(match.target.fronts) > 1
                       else rho_al0) + 0.5 * last.behind.rho
        wall = ds["partial_density"].sel(material="aluminum").interp(r=WALL_R)
        row["al_wall_sim"] = _lowest_above(z, wall.sel(time=ts, method="nearest").values,
                                           level, interface - 0.1)
        row["al_max_sim"] = float(np.nanmax(a))
        row["al_max_z"] = float(z[np.nanargmax(a)])
        row["al_behind_exact"] = match.target.final.rho
        rows.append(row)
    return rows


def print_fronts(velocity: str, rows: list[dict[str, float]]) -> None:
    """A markdown table of `fronts` rows."""
    match = impact(velocity)
    names_al = [f.kind for f in match.target.fronts]
    names_st = [f.kind for f in match.flyer.fronts]
    print(f"\n### {velocity} speed: up = {match.up:.4g} cm/s, σ = {match.sigma:.4g} dyne/cm²; "
          f"aluminium fronts {', '.join(f'{f.kind} {f.speed:.4g}' for f in match.target.fronts)} "
          f"cm/s; flyer fronts (flyer frame) "
          f"{', '.join(f'{f.kind} {f.speed:.4g}' for f in match.flyer.fronts)} cm/s\n")
    head = ["t (µs)"] + [f"Al {n} z sim / exact" for n in names_al] \
        + [f"steel {n} z sim / exact" for n in names_st] \
        + [f"Al {names_al[-1]} z at r = {WALL_R}", "Al ρ max sim (at z) / exact behind"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for row in rows:
        cells = [f"{row['t_us']:.0f}"]
        cells += [f"{row[f'al_{i}_sim']:.2f} / {row[f'al_{i}_exact']:.2f}"
                  for i in range(len(names_al))]
        cells += [f"{row[f'st_{i}_sim']:.2f} / {row[f'st_{i}_exact']:.2f}"
                  for i in range(len(names_st))]
        cells.append(f"{row['al_wall_sim']:.2f}")
        cells.append(f"{row['al_max_sim']:.3f} ({row['al_max_z']:.2f}) / "
                     f"{row['al_behind_exact']:.3f}")
        print("| " + " | ".join(cells) + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nr", type=int, default=64)
    parser.add_argument("--nz", type=int, default=488)
    parser.add_argument("--fresh", action="store_true", help="rerun instead of the cache")
    args = parser.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    FIGURES.mkdir(parents=True, exist_ok=True)
    runs = {v: simulate(v, args.nr, args.nz, args.fresh) for v in ("high", "low")}
    for velocity, ds in runs.items():
        draw_density(ds, velocity, FIGURES / f"flyer_density_{velocity}.png")
        print(f"{velocity}: {ds.attrs['steps']} steps, smallest dt "
              f"{ds.attrs['smallest_dt']:.3g} s, wall {ds.attrs['wall_seconds']:.1f} s")
        print_fronts(velocity, fronts(ds, velocity))
    draw_lineouts(runs, FIGURES / "flyer_lineout.png")


if __name__ == "__main__":
    main()
