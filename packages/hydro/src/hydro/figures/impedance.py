"""Planar impedance match drawn in the pressure–particle-velocity plane.

The target's Hugoniot from rest, P_T(u), meets the flyer's Hugoniot reflected about its impact
speed v, P_F(v − u), at the interface state (u*, P*). A porous target is drawn with its solid
Hugoniot beside it, to show how much softer the crush makes it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hydro.materials import Material, hugoniot_curve, impedance_match

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def impedance_table(flyer: Material, target: Material, speeds: Sequence[float]) -> list[dict]:
    """One row per impact speed (cm/s): interface velocity, pressure and both shocked states."""
    rows = []
    for speed in speeds:
        match = impedance_match(flyer, target, speed)
        rows.append(
            {
                "speed_cm_s": float(speed),
                "interface_velocity_cm_s": match.up,
                "pressure_dyn_cm2": match.p,
                "target_density_g_cm3": match.target.rho,
                "target_shock_speed_cm_s": match.target.us,
                "target_alpha": match.target.alpha,
                "flyer_density_g_cm3": match.flyer.rho,
                "flyer_shock_speed_cm_s": match.flyer.us,
            }
        )
    return rows


def _solid(material: Material) -> Material:
    return Material(name=f"{material.name} (solid)", eos=material.eos, strength=material.strength)


#: Material keys as written in prose (the key `aluminum` stays; the text says aluminium).
PROSE_NAMES = {"aluminum": "aluminium"}


def prose_name(name: str) -> str:
    """A material key as the figures and text spell it (`aluminum` → `aluminium`)."""
    return PROSE_NAMES.get(name, name)


def impedance_figure(
    flyer: Material, target: Material, speeds: Mapping[str, float], n: int = 80
) -> Figure:
    """One panel per named impact speed (cm/s): both Hugoniots and the match point.

    The target's Hugoniot starts at (0, 0) and the flyer's, reflected about v, ends at
    (v, 0); the match point's values are in each panel's title and the legend sits under the
    panels, so no text covers a curve or leaves the frame.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(speeds), figsize=(4.6 * len(speeds), 4.4), squeeze=False)
    for ax, (label, speed) in zip(axes[0], speeds.items(), strict=True):
        _impedance_panel(ax, flyer, target, label, speed, n)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0.0, 0.08, 1.0, 1.0))
    return fig


def _impedance_panel(ax, flyer: Material, target: Material, label: str, speed: float,
                     n: int) -> None:
    up = np.linspace(speed / n, speed * (1.0 - 1.0 / n), n)
    match = impedance_match(flyer, target, speed)
    target_p = np.concatenate([[0.0], hugoniot_curve(target, up)["p"]])  # from rest
    flyer_p = np.concatenate([hugoniot_curve(flyer, speed - up)["p"], [0.0]])  # P = 0 at u = v
    name, flyer_name = prose_name(target.name), prose_name(flyer.name)
    ax.plot(np.concatenate([[0.0], up]) / 1e5, target_p / 1e10, label=f"{name} Hugoniot")
    if target.porosity is not None:
        solid = np.concatenate([[0.0], hugoniot_curve(_solid(target), up)["p"]])
        ax.plot(np.concatenate([[0.0], up]) / 1e5, solid / 1e10, "--", color="C0", alpha=0.6,
                label=f"{name}, solid")
    ax.plot(np.concatenate([up, [speed]]) / 1e5, flyer_p / 1e10, color="C3",
            label=f"{flyer_name}, reflected at v")
    ax.plot(match.up / 1e5, match.p / 1e10, "ko", label="interface state")
    ax.set_xlim(0.0, speed / 1e5)
    ax.set_ylim(0.0, 1.6 * match.p / 1e10)
    ax.set_title(f"{label}: v = {speed / 1e5:g} km/s\n"
                 f"u = {match.up / 1e5:.4g} km/s, P = {match.p / 1e10:.4g} GPa", fontsize=10)
    ax.set_xlabel("particle velocity u (km/s)")
    ax.set_ylabel("pressure P (GPa)")
    ax.grid(alpha=0.3)


def plot_impedance_match(
    flyer: Material, target: Material, speeds: Mapping[str, float], path: str | Path, n: int = 80
) -> Path:
    """PNG of `impedance_figure`, written atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = impedance_figure(flyer, target, speeds, n)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)
    return path
