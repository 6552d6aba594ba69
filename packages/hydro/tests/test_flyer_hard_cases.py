"""Hard cases of the flyer plate stay numerically stable.

The paper's scene is run at reduced resolution to 12 µs over corners of its 9-parameter
aluminium box (`parameter_box`) and at every impact speed, and for three harsher set-ups: a
flyer at 1e6 cm/s (twice the paper's top speed), a flyer onto a bare steel wall, and a wide
void gap closing. Every run is checked every microsecond: densities finite and ≥ 0, pressure
finite, the distension α of the aluminium in [1, α0] wherever it is present, and the time step
never collapsing.

"Collapse" is a time step below a tenth of the first one. The first step is the CFL step of the
initial state (unshocked steel, c = 4.58e5 cm/s, plus the flyer speed); behind the strongest
shock of these runs (1e6 cm/s, about 1.5 Mbar in steel) the sound speed plus flow speed is
under three times that, so a step a tenth of the first is a numerical failure, not physics.
The smallest ratio seen is documented in packages/hydro/docs/flyer_plate.md.

The corner choice is seeded (`corner_set`): all-minimum, all-maximum and 30 other distinct
corners drawn with numpy's default_rng(CORNER_SEED) from the 2^9 = 512, plus the box's centre.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from hydro import load_scene
from hydro.scenes.flyer_plate import inferred_parameters, overrides, parameter_box
from hydro.solver import diagnostics as diag
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.build import build_simulation

CORNER_SEED = 20240604
N_RANDOM_CORNERS = 30
END = 12.0e-6  # s
COLLAPSE = 0.1  # a step below this fraction of the first step is a collapse


def corner_set(n_random: int = N_RANDOM_CORNERS,
               seed: int = CORNER_SEED) -> list[dict[str, float]]:
    """All-minimum, all-maximum, `n_random` distinct other corners (seeded), then the centre."""
    box = parameter_box()
    names = inferred_parameters()
    bits = list(itertools.product((0, 1), repeat=len(names)))
    inner = bits[1:-1]  # without all-min (0…0) and all-max (1…1)
    pick = np.random.default_rng(seed).choice(len(inner), size=n_random, replace=False)
    chosen = [bits[0], bits[-1], *(inner[i] for i in sorted(pick))]
    vectors = [{n: box[n][b] for n, b in zip(names, corner, strict=True)} for corner in chosen]
    vectors.append({n: 0.5 * (box[n][0] + box[n][1]) for n in names})
    return vectors


def run_checked(over: dict, nr: int, nz: int, end: float = END) -> dict[str, float]:
    """Run the flyer plate with `over` on nr × nz to `end`, checking every µs; returns stats."""
    scene = load_scene("flyer_plate", {**over, "grid.nr": nr, "grid.nz": nz,
                                       "time.end": end, "time.outputs": [end]})
    sim = build_simulation(scene)
    al = scene.material_names.index("aluminum")
    alpha0 = scene.materials["aluminum"].initial_alpha
    start_mass = sim.totals()[diag.MASS]
    for t in np.arange(1, round(end * 1e6) + 1) * 1e-6:
        sim.advance_to(min(t, end))
        f = sim.fields()
        assert np.all(np.isfinite(f["density"])) and f["density"].min() >= 0.0
        assert np.all(np.isfinite(f["pressure"]))
        assert np.all(np.isfinite(f["velocity_r"])) and np.all(np.isfinite(f["velocity_z"]))
        present = f["volume_fraction"][al] > 0.0
        alpha = f["distension"][al][present]  # empty for the bare steel wall
        assert np.all(alpha >= 1.0) and np.all(alpha <= alpha0 * (1.0 + 1e-12))
        # mass in the grid = start + what crossed the sides (only void can come in)
        books = sim.totals()[diag.MASS] - sim.stats.boundary[sides.MASS_IN] * sim.measure
        assert books == pytest.approx(start_mass, rel=1e-10)
    assert sim.stats.time == pytest.approx(end, rel=1e-12)
    ratio = sim.stats.dt_min / sim.stats.dt_first
    assert ratio >= COLLAPSE, f"time step collapsed to {ratio:.3g} of the first"
    return {"dt_min": sim.stats.dt_min, "ratio": ratio, "steps": sim.stats.steps}


def test_corner_set_is_seeded_distinct_and_holds_both_extremes():
    box, names = parameter_box(), inferred_parameters()
    vectors = corner_set()
    assert len(vectors) == N_RANDOM_CORNERS + 3
    assert vectors[0] == {n: box[n][0] for n in names}
    assert vectors[1] == {n: box[n][1] for n in names}
    keys = {tuple(v.values()) for v in vectors}
    assert len(keys) == len(vectors)
    assert corner_set() == vectors  # same seed, same set


@pytest.mark.parametrize("velocity", ["low", "high"])
@pytest.mark.parametrize("which", [0, 1, -1], ids=["all_min", "all_max", "centre"])
def test_flyer_plate_corners_stable_at_tiny_grid(velocity, which):
    run_checked(overrides(velocity, corner_set()[which]), nr=8, nz=61)


def test_flyer_at_twice_the_papers_top_speed_is_stable():
    run_checked(overrides(1.0e6), nr=8, nz=61)


def test_flyer_onto_a_bare_steel_wall_is_stable_and_symmetric():
    """Steel on steel: by symmetry the interface moves at half the impact speed."""
    v = 5.0e5
    over = {**overrides(v), "regions.sample.material": "steel"}
    scene = load_scene("flyer_plate", {**over, "grid.nr": 8, "grid.nz": 61,
                                       "time.end": 2.0e-6, "time.outputs": [2.0e-6]})
    run_checked(over, nr=8, nz=61)
    sim = build_simulation(scene)
    sim.advance_to(2.0e-6)
    f = sim.fields()
    # on the axis, the shocked steel between the two plastic fronts moves at −v/2
    column = f["velocity_z"][:, 0]
    z = np.linspace(scene.grid.z[0], scene.grid.z[1], scene.grid.nz + 1)
    zc = 0.5 * (z[1:] + z[:-1])
    interface = 10.0 - 0.5 * v * (2.0e-6 - 0.1 / v)
    near = np.abs(zc - interface) < 0.35
    assert np.mean(column[near]) == pytest.approx(-0.5 * v, rel=0.05)


def test_a_wide_void_gap_closes_stably_and_nothing_crosses_it_early():
    """A 1 cm gap closes at 2 µs at 5e5 cm/s. Void carries no signal, so while the flyer's
    face is still a cell or more away (the remap smears the face over one cell: a steel film
    of up to 7% fraction rides in the void cell just ahead of it) the aluminium keeps its
    state to round-off and stays at rest."""
    v, nz = 5.0e5, 61
    over = {**overrides(v), "regions.flyer.z": [11.0, 12.1]}
    run_checked(over, nr=8, nz=nz)
    dz = 12.2 / nz
    t_open = (1.0 - 2.0 * dz) / v  # the face is two cells (0.4 cm) above the sample
    scene = load_scene("flyer_plate", {**over, "grid.nr": 8, "grid.nz": nz,
                                       "time.end": t_open, "time.outputs": [t_open]})
    sim = build_simulation(scene)
    al = scene.material_names.index("aluminum")
    before = sim.fields()["partial_density"][al].copy()
    sim.advance_to(t_open)
    f = sim.fields()
    np.testing.assert_allclose(f["partial_density"][al], before, rtol=1e-12, atol=0.0)
    sample = f["volume_fraction"][al] > 0.0
    speed = np.hypot(f["velocity_r"], f["velocity_z"])[sample]
    assert speed.max() < 1e-6  # cm/s: round-off; an arriving wave moves it by ~1e4 cm/s


@pytest.mark.slow
@pytest.mark.parametrize("velocity", ["low", "medium", "high"])
def test_flyer_plate_box_corners_and_centre_stable_at_16x122(velocity):
    """All 33 vectors of `corner_set` at `velocity`, 16 × 122 to 12 µs."""
    worst = min((run_checked(overrides(velocity, p), nr=16, nz=122) for p in corner_set()),
                key=lambda s: s["ratio"])
    print(f"{velocity}: smallest dt {worst['dt_min']:.3g} s = {worst['ratio']:.3g} of the first")
