"""The classical baseline's evaluation on a tiny synthetic shard (no hydro: fixture fields)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "workflows"))

from pipeline import baseline_stage  # noqa: E402
from pipeline.generate_stage import shard_dir  # noqa: E402

_spec = importlib.util.spec_from_file_location(
    "radiography_fixture", ROOT / "packages/radiography/tests/fixtures/synthetic.py")
synthetic = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(synthetic)

VELOCITIES = ("low", "high")


def _write_shard(path: Path) -> None:
    """Six samples (three validation, three test): the fixture scene with the aluminium scaled."""
    import radiography
    from r2pvae.data.schema import Sample, ShardLayout, write_shard
    from radiography.presets import COMPONENTS, PARAMS

    base = synthetic.flyer_like(nr=8, nz=61)
    names = tuple(f"{c}_{p}" for c in COMPONENTS for p in PARAMS[c])
    layout = ShardLayout(velocities=VELOCITIES, times=(0.0, 6e-6),
                         z=tuple(base["z"].values), r=tuple(base["r"].values),
                         noise_names=names)
    samples = []
    for i in range(6):
        ds = base.copy(deep=True)
        ds["partial_density"][:, 1] *= 1.0 + 0.04 * i
        density, radiograph, noise = {}, {}, {}
        for v, velocity in enumerate(VELOCITIES):
            pd = ds["partial_density"].values
            density[("steel", velocity)] = pd[:, 0].astype(np.float32)
            density[("aluminum", velocity)] = pd[:, 1].astype(np.float32)
            for kind, preset in (("clean", "none"), ("noisy", "in_population"),
                                 ("ood", "ood")):
                rad = radiography.radiograph(ds, noise=preset, seed=10 * i + v)
                field = "clean" if kind == "clean" else "noisy"
                radiograph[(kind, velocity)] = rad[field].values.astype(np.float32)
                if kind != "clean":
                    for name in names:
                        noise[(kind, velocity, name)] = rad[name].values
        samples.append(Sample(i, "validation" if i < 3 else "test", np.ones(9), density,
                              radiograph, noise))
    write_shard(path, layout, samples)


@pytest.fixture(scope="module")
def study_out(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("study")
    shard_dir(out).mkdir(parents=True)
    _write_shard(shard_dir(out) / "shard-0.h5")
    return out


def test_clean_radiographs_with_the_steel_subtracted_are_inverted_to_float32(study_out):
    """Clean frames: −ln T is exact, so the chosen weight reconstructs up to float32 storage
    (relative 6e-8 in T, i.e. ~3e-6 g/cm² in ρ_A) and the weight's own bias."""
    result = baseline_stage.evaluate_baseline(study_out, kinds=("clean",))
    for velocity in VELOCITIES:
        entry = result[f"clean/{velocity}"]
        assert set(entry["errors"]) == {"whole", f"roi_{velocity}"}
        assert entry["errors"]["whole"]["linf"] < 1e-3


def test_noisy_and_ood_write_the_papers_metrics(study_out):
    result = baseline_stage.evaluate_baseline(study_out)
    written = json.loads((study_out / "evaluate/baseline/metrics.json").read_text())
    assert written == json.loads(json.dumps(result))
    for kind in ("noisy", "ood"):
        for velocity in VELOCITIES:
            entry = result[f"{kind}/{velocity}"]
            assert entry["n_validation"] == 3 and entry["n_test"] == 3
            assert entry["weight_cm2"] in baseline_stage.DEFAULT_WEIGHTS
            for errors in entry["errors"].values():
                assert set(errors) == {"rmse", "mae", "linf"}
                assert errors["mae"] <= errors["rmse"] <= errors["linf"]
            for region, pooled in entry["errors"].items():
                # equal cell counts per case: the case mean of the MAE is the pooled MAE; the
                # mean of per-case RMSEs is at most the pooled RMSE (√ is concave), and the
                # mean of per-case maxima at most the pooled maximum
                case = entry["case_mean_errors"][region]
                assert case["mae"] == pytest.approx(pooled["mae"], rel=1e-12)
                assert case["rmse"] <= pooled["rmse"] * (1 + 1e-12)
                assert case["linf"] <= pooled["linf"] * (1 + 1e-12)


def test_bad_steel_mode_is_named(study_out):
    with pytest.raises(ValueError, match="steel: unknown 'oracle'"):
        baseline_stage.evaluate_baseline(study_out, steel="oracle")
