"""Central-difference sensitivities of the study's observables to the nine aluminium parameters.

Parameters are normalised to the paper's box: u = (θ − lo) / (hi − lo), so the box is [0, 1]⁹
and a derivative ∂O/∂u is the change of the observable O over one box width. A step h is a
fraction of the box width; the derivative of O at u along parameter k is

    ∂O/∂u_k ≈ (O(u + h e_k) − O(u − h e_k)) / (2 h)        (error O(h²) for a smooth map)

The observables of one run (a flyer speed, the output times), computed the way the dataset
generator (`workflows/datagen/simulate.py`) makes them from hydro output:

- ``density``: aluminium partial density f ρ (g/cm³), (time, z, r) — what D2P sees;
- ``clean``: the clean radiograph C I0 exp(−Σ ξ ρ_A) (units of I0), (time, z, x);
- ``noisy_mean``: the mean of the noisy radiograph (units of I0): the `fixed` noise preset's
  blur, detector blur, scatter and background applied to the clean signal, the two zero-mean
  Poisson noises (gamma, photon) switched off (their covariance is in `fisher`).

Hydro runs are cached to disk (one `.npz` per speed and parameter point, keyed by the exact
inputs) so reruns resume; the cache does not know the solver's version — delete it after a
solver change.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from datagen.config import TIME_SERIES, DatasetConfig, SceneConfig
from datagen.simulate import default_runner, scene_for

import radiography
from hydro.scenes import flyer_plate

#: The nine inferred parameters in the paper's order, and their box (lo, hi) in CGS units.
PARAMETERS: tuple[str, ...] = flyer_plate.inferred_parameters()
BOX: dict[str, tuple[float, float]] = {k: flyer_plate.parameter_box()[k] for k in PARAMETERS}
OBSERVABLES: tuple[str, ...] = ("density", "clean", "noisy_mean")
#: The radiography noise preset whose blur, scatter, background and rates are taken as known.
NOISE_PRESET = "fixed"


def centre() -> np.ndarray:
    """The centre of the box in normalised units (0.5 for each of the nine parameters)."""
    return np.full(len(PARAMETERS), 0.5)


def physical(u: Sequence[float]) -> dict[str, float]:
    """Normalised point u (box → [0, 1]) as CGS parameter values by name."""
    return {k: BOX[k][0] + float(x) * (BOX[k][1] - BOX[k][0])
            for k, x in zip(PARAMETERS, u, strict=True)}


def latin_hypercube(n: int, seed: int = 0, margin: float = 0.1) -> np.ndarray:
    """`n` points (n, 9) of a scrambled Latin hypercube in [margin, 1 − margin]⁹ (normalised)."""
    from scipy.stats import qmc

    sample = qmc.LatinHypercube(d=len(PARAMETERS), seed=seed).random(n)
    return margin + (1.0 - 2.0 * margin) * sample


@dataclass(frozen=True)
class Setup:
    """Grid, output times (s) and radiography config shared by every run of a study."""

    nr: int = 16
    nz: int = 122
    times: tuple[float, ...] = TIME_SERIES
    radiography: dict[str, Any] = field(default_factory=dict)

    def dataset_config(self) -> DatasetConfig:
        """A dataset config the generator's `scene_for` accepts (speeds are given per call)."""
        return DatasetConfig(name="information_limit", n_samples=1,
                             scene=SceneConfig(nr=self.nr, nz=self.nz, times=self.times))


class RunCache:
    """Hydro runs of the flyer plate at (speed, normalised point), cached as `.npz` files.

    `directory` holds one file per run; `runner` is what runs a scene (default: the generator's
    `hydro.run` without a progress bar).
    """

    def __init__(self, directory: Path, setup: Setup,
                 runner: Callable[[Any], xr.Dataset] = default_runner) -> None:
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.setup = setup
        self.runner = runner
        self.runs = 0  # hydro runs made (not read from the cache)

    def key(self, velocity: float, u: Sequence[float]) -> str:
        """File stem of the run: SHA-256 of the exact inputs (floats as hex)."""
        record = {"velocity": float(velocity).hex(), "u": [float(x).hex() for x in u],
                  "nr": self.setup.nr, "nz": self.setup.nz,
                  "times": [float(t).hex() for t in self.setup.times]}
        return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()[:24]

    def dataset(self, velocity: float, u: Sequence[float]) -> xr.Dataset:
        """Hydro output at flyer speed `velocity` (cm/s) and point u: `partial_density`
        (time, material, z, r) in g/cm³ with coords time (s), material, z, r (cm)."""
        path = self.directory / f"{self.key(velocity, u)}.npz"
        if path.exists():
            with np.load(path) as f:
                return _as_dataset(f["partial_density"], f["time"], [str(m) for m in f["material"]],
                                   f["z"], f["r"])
        scene = scene_for(self.setup.dataset_config(), physical(u), velocity)
        ds = self.runner(scene)
        rho = ds["partial_density"].transpose("time", "material", "z", "r")
        out = _as_dataset(rho.values, ds["time"].values, [str(m) for m in rho["material"].values],
                          ds["z"].values, ds["r"].values)
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, partial_density=rho.values, time=ds["time"].values,
                 material=np.asarray([str(m) for m in rho["material"].values]),
                 z=ds["z"].values, r=ds["r"].values)
        tmp.replace(path)
        self.runs += 1
        return out


def _as_dataset(rho: np.ndarray, time: np.ndarray, materials: list[str], z: np.ndarray,
                r: np.ndarray) -> xr.Dataset:
    return xr.Dataset({"partial_density": (("time", "material", "z", "r"), np.asarray(rho))},
                      coords={"time": np.asarray(time), "material": materials,
                              "z": np.asarray(z), "r": np.asarray(r)})


def observables(ds: xr.Dataset, radiography_config: dict[str, Any] | None = None
                ) -> dict[str, np.ndarray]:
    """The three observables of one hydro output, each (time, rows, columns): `density`
    (g/cm³, (time, z, r)), `clean` and `noisy_mean` (units of I0, (time, z, x))."""
    cfg = dict(radiography_config or {})
    clean = radiography.radiograph(ds, config=cfg or None, noise="none")
    no_noise = {**cfg, "disable": sorted({*cfg.get("disable", ()), "gamma", "photon"})}
    mean = radiography.radiograph(ds, config=no_noise, noise=NOISE_PRESET)
    return {
        "density": np.asarray(ds["partial_density"].sel(material="aluminum").values, np.float64),
        "clean": np.asarray(clean["clean"].values, np.float64),
        "noisy_mean": np.asarray(mean["noisy"].values, np.float64),
    }


@dataclass
class Jacobian:
    """Derivatives of the observables at one speed and point.

    `values[obs]` (time, rows, cols): the observable at u; `derivative[obs]` (9, time, rows,
    cols): ∂O/∂u_k per box width (units of O); `step` the fraction h of the box width."""

    velocity: float
    u: np.ndarray
    step: float
    times: tuple[float, ...]
    values: dict[str, np.ndarray]
    derivative: dict[str, np.ndarray]


def jacobian(cache: RunCache, velocity: float, u: Sequence[float], step: float,
             progress: Callable[[Iterable], Iterable] | None = None) -> Jacobian:
    """Central differences of every observable at speed `velocity` (cm/s), point u (normalised)
    with step `step` (fraction of the box width): 1 + 2 × 9 hydro runs (cached)."""
    u = np.asarray(u, np.float64)
    cfg = cache.setup.radiography
    values = observables(cache.dataset(velocity, u), cfg)
    derivative = {k: np.empty((len(PARAMETERS), *v.shape)) for k, v in values.items()}
    indices: Iterable[int] = range(len(PARAMETERS))
    if progress is not None:
        indices = progress(indices)
    for k in indices:
        plus, minus = u.copy(), u.copy()
        plus[k] += step
        minus[k] -= step
        name = PARAMETERS[k]
        lo, hi = BOX[name]
        # the step as realised in floating point, in box widths
        delta = (physical(plus)[name] - physical(minus)[name]) / (hi - lo)
        up = observables(cache.dataset(velocity, plus), cfg)
        down = observables(cache.dataset(velocity, minus), cfg)
        for obs in values:
            derivative[obs][k] = (up[obs] - down[obs]) / delta
    return Jacobian(float(velocity), u, float(step), tuple(cache.setup.times), values, derivative)


def time_index(times: Sequence[float], wanted: Sequence[float]) -> list[int]:
    """Indices of the `wanted` output times (s) among `times` (to 1e-12 s)."""
    stored = np.asarray(times)
    out = []
    for t in wanted:
        hit = np.flatnonzero(np.abs(stored - t) < 1e-12)
        if not hit.size:
            raise ValueError(f"time {t} s is not an output time ({stored.tolist()})")
        out.append(int(hit[0]))
    return out


def convergence(jacobians: Sequence[Jacobian], observable: str) -> np.ndarray:
    """Relative change of each parameter's derivative between successive steps.

    Returns (len(jacobians) − 1, 9): ‖D_{i+1} − D_i‖₂ / ‖D_i‖₂ over all times and pixels,
    the steps in the order given."""
    out = np.empty((len(jacobians) - 1, len(PARAMETERS)))
    for i in range(len(jacobians) - 1):
        a = jacobians[i].derivative[observable].reshape(len(PARAMETERS), -1)
        b = jacobians[i + 1].derivative[observable].reshape(len(PARAMETERS), -1)
        norm = np.linalg.norm(a, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            out[i] = np.where(norm > 0, np.linalg.norm(b - a, axis=1) / norm, np.nan)
    return out


#: Nuisance parameters of the noisy radiograph's mean that `in_population` draws per frame.
NUISANCE: tuple[tuple[str, str], ...] = (
    ("source_blur", "sigma_u"), ("source_blur", "sigma_v"), ("source_blur", "angle"),
    ("scatter", "kappa"), ("scatter", "sigma"),
    ("background", "a"), ("background", "b"), ("background", "level"))


def nuisance_jacobian(ds: xr.Dataset, frame: int, step: float = 1e-3,
                      radiography_config: dict[str, Any] | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """∂(noisy mean)/∂η of one frame for each nuisance parameter η of `NUISANCE`, per width of
    its `in_population` range (units of I0), by central differences of step `step` widths
    around the `fixed` preset's values. Returns (derivative (8, rows, cols), widths (8,))."""
    from radiography.presets import PRESETS

    fixed, population = PRESETS[NOISE_PRESET], PRESETS["in_population"]
    cfg = dict(radiography_config or {})
    off = sorted({*cfg.get("disable", ()), "gamma", "photon"})
    one = ds.isel(time=[frame])
    out, widths = [], []
    for component, param in NUISANCE:
        lo, hi = population[component][param]
        width = hi - lo
        value = fixed[component][param][0]
        images = []
        for sign in (1.0, -1.0):
            ranges = {c: {p: float(v[0]) for p, v in ps.items()} for c, ps in fixed.items()}
            ranges[component][param] = value + sign * step * width
            images.append(radiography.radiograph(one, config={**cfg, "disable": off,
                                                              "ranges": ranges},
                                                 noise=NOISE_PRESET)["noisy"].values[0])
        out.append((images[0] - images[1]) / (2 * step))
        widths.append(width)
    return np.asarray(out), np.asarray(widths)
