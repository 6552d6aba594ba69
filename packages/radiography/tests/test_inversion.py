"""The classical baseline: Beer–Lambert inverted, and the Tikhonov inverse of the Abel matrix."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from radiography import abel, attenuation, grid
from radiography.errors import RadiographyInputError
from radiography.inversion import TikhonovAbel, areal_density, choose_weight, rmse

NR, NZ, R = 16, 24, 1.6


def _inverse() -> TikhonovAbel:
    r_edges = np.linspace(0.0, R, NR + 1)
    return TikhonovAbel(r_edges, grid.detector_edges(r_edges))


def _field(amplitude: float, sigma: float, phase: float) -> np.ndarray:
    """A smooth axisymmetric field (nz, nr), g/cm³: a Gaussian in r modulated along z."""
    r = grid.centres(np.linspace(0.0, R, NR + 1))
    z = np.linspace(0.0, 3.0, NZ)
    return amplitude * np.exp(-(r[None, :] ** 2) / sigma**2) * (1.2 + np.cos(z + phase))[:, None]


def test_areal_density_inverts_transmission_exactly():
    rng = np.random.default_rng(1)
    rho_a = rng.uniform(0.0, 20.0, size=(5, 7))  # g/cm²
    xi = 0.0217
    t = attenuation.transmission(rho_a[None], np.array([xi]), material_axis=0)
    gain = 3.0  # C·I0: the flat image
    np.testing.assert_allclose(areal_density(gain * t, xi, flat=gain), rho_a, rtol=1e-12)
    dark = 0.25
    recovered = areal_density(gain * t + dark, xi, flat=gain + dark, dark=dark)
    np.testing.assert_allclose(recovered, rho_a, rtol=1e-12, atol=1e-12)


def test_areal_density_subtracts_a_known_material():
    rng = np.random.default_rng(2)
    rho_a = rng.uniform(0.0, 20.0, size=(2, 4, 6))  # (material, z, x): steel, aluminium
    xi = np.array([0.0322, 0.0217])
    t = attenuation.transmission(rho_a, xi, material_axis=0)
    known = xi[0] * rho_a[0]
    np.testing.assert_allclose(areal_density(t, xi[1], known=known), rho_a[1], rtol=1e-10)


def test_exact_projection_is_inverted_exactly_at_zero_weight():
    inv = _inverse()
    rho = _field(2.0, 0.7, 0.3)
    b = abel.project(rho, inv.matrix)
    np.testing.assert_allclose(inv.invert(b, 0.0), rho, rtol=0.0, atol=1e-10)


def test_error_falls_linearly_as_the_weight_goes_to_zero():
    inv = _inverse()
    rho = _field(2.0, 0.7, 0.3)
    b = abel.project(rho, inv.matrix)
    errors = [rmse(inv.invert(b, lam), rho) for lam in (1e-3, 1e-5, 1e-7)]
    # Tikhonov's bias is first order in λ for small λ: each factor 100 in λ, ~100 in error.
    for big, small in itertools.pairwise(errors):
        assert 30.0 < big / small < 300.0
    assert errors[-1] < 1e-5 * rho.max()


def test_validation_weight_beats_much_smaller_and_larger_weights_on_held_out_cases():
    inv = _inverse()

    def cases(seeds):
        out = []
        for seed in seeds:
            rng = np.random.default_rng(seed)
            rho = _field(rng.uniform(1.5, 2.5), rng.uniform(0.5, 1.0), rng.uniform(0.0, 3.0))
            b = abel.project(rho, inv.matrix)
            out.append((b + rng.normal(0.0, 0.02 * b.max(), b.shape), rho))
        return out

    weights = np.logspace(-6, 1, 15)
    best, errors = choose_weight(inv, cases(range(4)), weights)
    assert errors.shape == (15,) and errors.min() == errors[list(weights).index(best)]
    held_out = cases(range(100, 104))
    areal = np.stack([c[0] for c in held_out])
    truth = np.stack([c[1] for c in held_out])
    chosen = rmse(inv.invert(areal, best), truth)
    assert chosen < rmse(inv.invert(areal, best * 1e-3), truth)
    assert chosen < rmse(inv.invert(areal, best * 1e3), truth)


def test_invert_handles_a_batch_of_frames_like_each_frame():
    inv = _inverse()
    rng = np.random.default_rng(3)
    b = rng.normal(size=(2, 3, NZ, 2 * NR))
    whole = inv.invert(b, 0.01, 0.1)
    np.testing.assert_allclose(whole[1, 2], inv.invert(b[1, 2], 0.01, 0.1), rtol=1e-10,
                               atol=1e-12)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: areal_density(np.array([0.5, 0.0]), 0.02), r"> 0; got 0\.0 at index \(1,\)"),
        (lambda: areal_density(np.array([0.5, -1.0]), 0.02), r"got -1\.0"),
        (lambda: areal_density(np.array([0.5]), 0.0), "xi must be finite and > 0"),
        (lambda: _inverse().invert(np.zeros((NZ, 5)), 0.1), r"\(\.\.\., nz, 32\).*\(24, 5\)"),
        (lambda: _inverse().invert(np.zeros((NZ, 32)), -1.0), "weight must be .* got -1.0"),
        (lambda: TikhonovAbel(np.array([0.0, 1.0, 0.5]), np.linspace(-1, 1, 5)), "r_edges"),
        (lambda: choose_weight(_inverse(), [], [1.0]), "no validation cases"),
        (lambda: choose_weight(_inverse(), [(np.zeros((NZ, 32)), np.zeros((NZ, 3)))], [1.0]),
         r"shape \(nz, 16\)"),
    ],
)
def test_bad_input_is_named(call, match):
    with pytest.raises(RadiographyInputError, match=match):
        call()


def test_background_dark_recovers_the_drawn_background_exactly():
    from radiography import noise
    from radiography.calibration import background_dark

    rng = np.random.default_rng(4)
    s = rng.uniform(0.7, 1.0, size=(30, 12))  # a clean frame (normalised signal)
    drawn = {"background": {"a": 3e-4, "b": -2e-4, "level": 1.2}}
    kappa = 0.3  # scatter as a pure gain: T = (1 + κ) s + B
    frame = (1.0 + kappa) * s + noise.background(s, drawn)
    dark = background_dark(frame, 1.2, 3e-4, -2e-4, kappa)
    np.testing.assert_allclose(dark, noise.background(s, drawn), rtol=1e-12)
    xi = 0.0217
    rho_a = -np.log(s) / xi
    recovered = areal_density(frame, xi, flat=dark + 1.0 + kappa, dark=dark)
    np.testing.assert_allclose(recovered, rho_a, rtol=1e-10)


def test_floor_clips_non_positive_transmission():
    out = areal_density(np.array([-0.5, 1.0]), 0.02, floor=1e-3)
    np.testing.assert_allclose(out, [-np.log(1e-3) / 0.02, 0.0], rtol=1e-12)


def test_choose_weight_on_a_mask_scores_only_its_cells():
    inv = _inverse()
    rho = _field(2.0, 0.7, 0.3)
    b = abel.project(rho, inv.matrix)
    wrong = rho.copy()
    wrong[:, -4:] += 5.0  # a truth that disagrees with the data outside the mask only
    mask = np.zeros(rho.shape, bool)
    mask[:, :8] = True
    best, errors = choose_weight(inv, [(b, wrong)], [0.0, 1.0], mask=mask)
    assert best == 0.0 and errors[0] < 1e-9
    with pytest.raises(RadiographyInputError, match=r"mask must be .* got shape \(3,\)"):
        choose_weight(inv, [(b, rho)], [0.0], mask=np.ones(3, bool))
