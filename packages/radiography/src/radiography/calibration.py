"""Flat and dark of a synthetic noisy radiograph from its drawn noise parameters.

The noisy frame (`radiography.noise`, units of C·I0) is

    T = φ_db * G_blur * s + κ G_s * s + (1 + a X + b Y) L mean(s) + η.

An experiment removes the additive background with a dark image and the gain with a flat; here
both come from the frame's drawn background (L, a, b) and scatter (κ): the blurs keep the mean,
the noise has mean zero and the tilted plane's mean is 1 (X, Y centred), so

    mean(T) = (1 + κ + L) mean(s)   ⇒   m̂ = mean(T) / (1 + κ + L),
    dark = (1 + a X + b Y) L m̂,     flat − dark = 1 + κ,

and t = (T − dark)/(flat − dark) is s up to the blurs, the scatter's spread (its κ is taken as
a gain: G_s * s ≈ s for a smooth s) and the noise, which the regularised inverse must handle.
"""

from __future__ import annotations

import numpy as np

from radiography.errors import RadiographyInputError


def background_dark(
    noisy: np.ndarray, level: float, a: float, b: float, kappa: float = 0.0
) -> np.ndarray:
    """The dark image (nz, columns) of one noisy frame (nz, columns): (1 + aX + bY) L m̂.

    level L, tilts a, b (1/px) and scatter κ as drawn (`background_level`, `background_a`,
    `background_b`, `scatter_kappa`; NaN for a component that is off counts as 0).
    """
    t = np.asarray(noisy, np.float64)
    if t.ndim != 2:
        raise RadiographyInputError(f"noisy frame must be 2-D (z, x), got shape {t.shape}")
    level, a, b, kappa = (0.0 if np.isnan(v) else float(v) for v in (level, a, b, kappa))
    rows, cols = t.shape
    y = np.arange(rows, dtype=np.float64)[:, None] - 0.5 * (rows - 1)
    x = np.arange(cols, dtype=np.float64)[None, :] - 0.5 * (cols - 1)
    mean_s = float(np.mean(t)) / (1.0 + kappa + level)
    return (1.0 + a * x + b * y) * (level * mean_s)
