"""The paper's flyer-plate scene alone (`nox -s flyer`; the main job is `study.py`'s demo).

1. Load and validate the paper's flyer-plate scene at its three impact speeds; planar impedance
   match of the steel flyer on the porous aluminium (P–α Hugoniot) → `impedance_match.png/.md`.
2. Run the flyer-plate scene (high speed, 0–12 µs every 2 µs) with the hydrocode →
   `flyer_plate.nc` and `density_snapshots.png`.
3. Radiograph it (exact Abel projection, Beer–Lambert, in-population noise, seed 0) →
   `radiograph.nc` and `radiograph.png` (density, clean and noisy radiograph, line-outs).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from tqdm import tqdm

import radiography
from hydro import load_scene, run
from hydro.figures.impedance import impedance_table, plot_impedance_match
from hydro.figures.snapshots import density_snapshots
from hydro.output import write_netcdf
from hydro.scenes import flyer_plate


def _atomic_text(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)


def _markdown(rows: list[dict], names: list[str]) -> str:
    header = (
        "| velocity | v (km/s) | interface u (km/s) | P (GPa) | Al density (g/cm³) "
        "| Al Us (km/s) | Al α | steel density (g/cm³) |\n|---|---|---|---|---|---|---|---|\n"
    )
    lines = [
        f"| {name} | {r['speed_cm_s'] / 1e5:g} | {r['interface_velocity_cm_s'] / 1e5:.4f} "
        f"| {r['pressure_dyn_cm2'] / 1e10:.4g} | {r['target_density_g_cm3']:.4f} "
        f"| {r['target_shock_speed_cm_s'] / 1e5:.4f} | {r['target_alpha']:.4f} "
        f"| {r['flyer_density_g_cm3']:.4f} |"
        for name, r in zip(names, rows, strict=True)
    ]
    return header + "\n".join(lines) + "\n"


def impedance_step(out: Path) -> None:
    speeds: dict[str, float] = {}
    rows: list[dict] = []
    for name in tqdm(list(flyer_plate.velocities()), desc="impedance match", unit="velocity"):
        scene = load_scene("flyer_plate", flyer_plate.overrides(name))
        flyer = scene.materials[scene.region("flyer").material]
        target = scene.materials[scene.region("sample").material]
        speeds[name] = abs(scene.region("flyer").velocity_z)
        rows += impedance_table(flyer, target, [speeds[name]])
    plot_impedance_match(flyer, target, speeds, out / "impedance_match.png")
    table = _markdown(rows, list(speeds))
    _atomic_text(
        out / "impedance_match.md",
        "# Steel flyer on porous 2024 aluminium: planar impedance match\n\n"
        f"Scene `flyer_plate` ({scene.description}); aluminium parameters of the scene, "
        "the paper's visualisation row. Porous Hugoniot from the P–α crush model.\n\n" + table,
    )
    print(table)


def simulation_step(out: Path, nr: int, nz: int) -> tuple[Path, str]:
    times = [float(t) for t in flyer_plate.paper_reference()["time_series"]]
    overrides = {"grid.nr": nr, "grid.nz": nz, "time.outputs": times, **flyer_plate.overrides()}
    scene = load_scene("flyer_plate", overrides)
    label = "P–α aluminium, von Mises steel"
    ds = run(scene, progress=True)
    path = write_netcdf(ds, out / "flyer_plate.nc")
    print(
        f"flyer plate ({label}), {nr} × {nz}: {ds.attrs['steps']} steps, "
        f"{ds.attrs['wall_seconds']:.1f} s wall, smallest dt {ds.attrs['smallest_dt']:.3g} s"
    )
    _snapshots(ds, out / "density_snapshots.png", label)
    return path, label


def _snapshots(ds, path: Path, label: str) -> None:
    fig = density_snapshots(ds, f"flyer plate, 5 km/s ({label})")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def radiography_step(out: Path, hydro_file: Path, label: str) -> None:
    ds = radiography.read_netcdf(hydro_file)
    rad = radiography.radiograph(ds, noise="in_population", seed=0)
    radiography.write_netcdf(rad, out / "radiograph.nc")
    fig = radiography.plot_radiograph(rad, ds, time=-1, x=0.125)
    fig.suptitle(f"12 µs, in-population noise, seed 0 ({label})")
    fig.savefig(out / "radiograph.png", dpi=110)
    plt.close(fig)
    print(f"radiographs: {rad.sizes['time']} frames of {rad.sizes['z']} × {rad.sizes['x']}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="out/flyer", help="output folder")
    parser.add_argument("--nr", type=int, default=64, help="radial cells (paper: 64)")
    parser.add_argument("--nz", type=int, default=488, help="axial cells (paper: 488)")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    impedance_step(out)
    hydro_file, label = simulation_step(out, args.nr, args.nz)
    radiography_step(out, hydro_file, label)
    print(f"wrote {', '.join(sorted(p.name for p in out.iterdir()))} in {out}")


if __name__ == "__main__":
    main()
