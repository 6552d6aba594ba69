"""The corrupted transmission radiograph of one frame (paper appendix A, group's sum).

In units of the normalised direct signal s = d / (C I0):

    T = φ_db * G_blur * s + κ G_s * s + B + η_g + η_p
    B = (1 + a X + b Y) · L · mean(s)
    η = φ * (Pois(γ s) − γ s) / γ        (gamma: φ_g, γ_g; photon: φ_p, γ_p)

The blurred signal replaces s (blurs are operators, identity when off); scatter, background and
the two noises add. Every term is driven by the clean s, so switching one component off removes
exactly its term. X, Y are pixel offsets from the detector centre (column, row; Y grows with z).
Convolutions are FFT products on a mirror-padded field, so no edge darkening appears.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.fft as sfft

from radiography import kernels
from radiography.presets import PARAMS, STREAM_ID, Ranges

Drawn = dict[str, dict[str, float]]


def streams(seed: int, frame: int, components: list[str]) -> dict[str, np.random.Generator]:
    """One independent generator per component and frame: SeedSequence(seed, (component, frame))."""
    return {
        c: np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(STREAM_ID[c], frame)))
        for c in components
    }


def draw(ranges: Ranges, rngs: dict[str, np.random.Generator]) -> Drawn:
    """Each enabled component's parameters, uniform in its range, in `PARAMS` order."""
    drawn: Drawn = {}
    for component, params in ranges.items():
        rng = rngs[component]
        drawn[component] = {
            p: float(rng.uniform(*params[p])) for p in PARAMS[component] if p in params
        }
    return drawn


def _blur_key(drawn: Drawn) -> tuple:
    """The drawn blur and scatter parameters, hashable (the response depends on nothing else)."""
    return tuple((c, tuple(sorted(drawn[c].items())))
                 for c in ("source_blur", "detector_blur", "scatter") if c in drawn)


@lru_cache(maxsize=8)
def _response(key: tuple) -> tuple[int, tuple[int, int], np.ndarray]:
    """(pad, padded shape, read-only transfer function) for the blur parameters `key` and the
    image shape stored last in it; cached, since every frame of a sample shares them."""
    drawn = {c: dict(items) for c, items in key[:-1]}
    image_shape = key[-1]
    source = scatter = None
    reach_blur = reach_scatter = 0  # half-widths in pixels; the two blurs compose
    if "source_blur" in drawn:
        p = drawn["source_blur"]
        source = kernels.gaussian(p["sigma_u"], p["sigma_v"], p["angle"])
        reach_blur += kernels.half_width(source)
    if "detector_blur" in drawn:
        reach_blur += kernels.detector_half_width(drawn["detector_blur"]["tail_scale"])
    if "scatter" in drawn:
        scatter = kernels.gaussian(drawn["scatter"]["sigma"], drawn["scatter"]["sigma"])
        reach_scatter = kernels.half_width(scatter)
    pad = max(reach_blur, reach_scatter)
    shape = kernels.padded_shape(image_shape, pad)
    response: np.ndarray | float = 1.0
    if source is not None:
        response = kernels.transfer(source, shape)
    if "detector_blur" in drawn:
        p = drawn["detector_blur"]
        response = response * kernels.detector_transfer(p["tail_weight"], p["tail_scale"], shape)
    if scatter is not None:
        response = response + drawn["scatter"]["kappa"] * kernels.transfer(scatter, shape)
    response = np.asarray(response)
    response.setflags(write=False)
    return pad, shape, response


def blurred_signal(s: np.ndarray, drawn: Drawn) -> np.ndarray:
    """φ_db * G_blur * s + κ G_s * s (each part only if its component is enabled)."""
    if not {"source_blur", "detector_blur", "scatter"} & drawn.keys():
        return s.copy()
    pad, shape, response = _response((*_blur_key(drawn), tuple(s.shape)))
    spectrum = sfft.rfft2(kernels.pad_symmetric(s, pad, shape), workers=1) * response
    return kernels.crop(sfft.irfft2(spectrum, s=shape, workers=1), pad, s.shape)


def background(s: np.ndarray, drawn: Drawn) -> np.ndarray:
    """Tilted background (1 + a X + b Y) L mean(s), X/Y pixel offsets from the detector centre."""
    p = drawn["background"]
    rows, cols = s.shape
    y = np.arange(rows, dtype=np.float64)[:, None] - 0.5 * (rows - 1)
    x = np.arange(cols, dtype=np.float64)[None, :] - 0.5 * (cols - 1)
    return (1.0 + p["a"] * x + p["b"] * y) * (p["level"] * float(np.mean(s)))


def poisson_noise(
    s: np.ndarray, rate: float, corr_sigma: float, rng: np.random.Generator
) -> np.ndarray:
    """φ * (Pois(γ s) − γ s) / γ for one component, drawn on its own mirror-padded domain.

    Each component pads by its own kernel's reach, so its draws do not depend on whether the
    other noise component is on.
    """
    phi = kernels.correlation(corr_sigma)
    pad = kernels.half_width(phi)
    shape = kernels.padded_shape(s.shape, pad) if pad else s.shape
    lam = rate * np.maximum(kernels.pad_symmetric(s, pad, shape), 0.0)
    counts = (rng.poisson(lam) - lam) / rate
    if pad == 0:
        return counts
    spectrum = sfft.rfft2(counts, workers=1) * kernels.correlation_transfer(corr_sigma, shape)
    return kernels.crop(sfft.irfft2(spectrum, s=shape, workers=1), pad, s.shape)


def corrupt(s: np.ndarray, drawn: Drawn, rngs: dict[str, np.random.Generator]) -> np.ndarray:
    """The noisy transmission radiograph T (normalised units) of one frame's clean signal s."""
    t = blurred_signal(s, drawn)
    if "background" in drawn:
        t += background(s, drawn)
    for component in ("gamma", "photon"):
        if component in drawn:
            p = drawn[component]
            t += poisson_noise(s, p["rate"], p["corr_sigma"], rngs[component])
    return t
