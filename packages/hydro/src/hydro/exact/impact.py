"""Planar impact with strength and porosity: the impedance match of two wave trains.

A flyer at `speed` v hits a target at rest, both at their reference states. Each side answers
the interface particle velocity with the wave train of a piston (`hydro.exact.shock_train`):

* a porous material without strength: precursor + compaction shock (`porous_piston`),
* a strength material: elastic precursor + plastic shock, σ = P + 2Y/3 behind it
  (`elastic_plastic_piston`),
* otherwise one hydrodynamic shock (`hydro.materials.hugoniot_state`).

The interface velocity u solves σ_target(u) = σ_flyer(v − u) for the longitudinal stress σ
(continuous across the interface; σ = P in a material without strength), found by Brent's
method on [0, v]: each side's σ(u) is continuous and increasing (the regime changes are
continuous, see the piston modules), so the root is unique. With Y = 0 and a target response of
one shock this is `hydro.materials.impedance_match`; that function uses the single-shock porous
Hugoniot, which is not the target's state when the porous target splits into two waves.

Geometry of `sample`: the target fills z < z0, the flyer z > z0 and moves toward −z at v (the
flyer-plate scene); the interface is at z0 − u t. Units CGS.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from hydro.exact.elastic_plastic import elastic_plastic_piston
from hydro.exact.piston import porous_piston
from hydro.exact.shock_train import Front, PlaneState, ShockTrain, TrainProfile
from hydro.materials import Material, hugoniot_state


@dataclass(frozen=True)
class PlanarImpact:
    """Result of `planar_impact`: interface velocity `up` (cm/s, toward −z in the scene
    geometry), interface stress `sigma` (dyne/cm²); `target` is the target's train (ground
    frame = lab), `flyer` the flyer's in the flyer's rest frame (piston velocity v − up)."""

    speed: float
    up: float
    sigma: float
    target: ShockTrain
    flyer: ShockTrain

    def sample(self, z: ArrayLike, t: float, z0: float = 0.0) -> TrainProfile:
        """Solution at positions z (cm) and time t > 0 (s), impact plane at z0; u signed along z."""
        z = np.asarray(z, dtype=float)
        tgt = self.target.sample(z, t, z0, direction=-1)
        fly = self.flyer.sample(z, t, z0, direction=1, frame_velocity=-self.speed)
        in_target = z < z0 - self.up * t
        fields = {k: np.where(in_target, getattr(tgt, k), getattr(fly, k))
                  for k in ("rho", "u", "p", "sigma", "e", "alpha")}
        return TrainProfile(**fields)


def _hydrodynamic(material: Material, up: float) -> ShockTrain:
    st = hugoniot_state(material, up)
    ahead = PlaneState(material.reference_density, 0.0, 0.0, 0.0, 0.0, material.initial_alpha)
    return ShockTrain(ahead, (Front(st.us, PlaneState(st.rho, up, st.p, st.p, st.e, st.alpha),
                                    "shock"),))


def piston_train(material: Material, up: float) -> ShockTrain:
    """The wave train of a piston at `up` > 0 (cm/s) into `material`, by its physics."""
    if material.strength is not None:
        return elastic_plastic_piston(material, up).train
    if material.porosity is not None:
        return porous_piston(material, up).train
    return _hydrodynamic(material, up)


def _sigma(material: Material, up: float) -> float:
    return 0.0 if up <= 0.0 else piston_train(material, up).final.sigma


def planar_impact(flyer: Material, target: Material, speed: float) -> PlanarImpact:
    """Planar impact of `flyer` at `speed` > 0 (cm/s) on `target` at rest (module doc)."""
    v = float(speed)
    if not (np.isfinite(v) and v > 0.0):
        raise ValueError(f"speed = {speed!r}: impact speed must be > 0 and finite")

    def mismatch(u: float) -> float:
        return _sigma(target, u) - _sigma(flyer, v - u)

    up = brentq(mismatch, 0.0, v, xtol=1e-300)
    t_train, f_train = piston_train(target, up), piston_train(flyer, v - up)
    return PlanarImpact(v, up, 0.5 * (t_train.final.sigma + f_train.final.sigma), t_train, f_train)
