"""The study pipeline end to end at a tiny scale, its skip and redo rules, and the paper plan.

The tiny run: 24 samples at 8 × 61 (two speeds, 12 µs), two experiments (D2P on high + low,
R2P on noisy radiographs) of one epoch each, 20 posterior samples. Checked: every stage's
outputs and manifests exist and the report has its tables; a rerun skips all four stages;
`--from evaluate` redoes evaluate and report only (train's checkpoint is untouched).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

WORKFLOWS = Path(__file__).resolve().parent.parent / "workflows"
sys.path.insert(0, str(WORKFLOWS))

from pipeline import config as study_config  # noqa: E402
from pipeline import findings, runner  # noqa: E402

TINY = [
    "-s", "dataset.set.n_samples=24", "-s", "dataset.set.shard_size=12",
    "-s", "dataset.set.scene.times=[1.2e-5]", "-s", "dataset.set.scene.velocities=[low, high]",
    "-s", "dataset.set.split={train: 0.5, validation: 0.25, test: 0.25}",
    "-s", "train.experiments=[d2p_high_low, r2p_noisy]", "-s", "train.set.trainer.max_epochs=1",
    "-s", "train.set.trainer.enable_progress_bar=false", "-s", "evaluate.n_posterior=20",
    "-s", "estimators.experiments=[]",  # the estimators' own run: test_estimator_stage.py
]


def _study(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(WORKFLOWS / "study.py"), *args],
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def tiny_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "tiny"
    first = _study("run", "demo", "--out", str(out), *TINY)
    assert first.returncode == 0, first.stderr[-3000:]
    return out, first


def test_every_stage_writes_its_outputs_and_manifest(tiny_study):
    out, first = tiny_study
    for stage in study_config.STAGES:
        m = json.loads((out / stage / "manifest.json").read_text())
        assert m["stage"] == stage and m["wall_s"] >= 0
        assert all((out / p).exists() for p in m["outputs"]), stage
        assert f"{stage}: " in first.stdout  # one summary line per stage
    assert (out / "generate" / "data" / "manifest.json").is_file()
    for name in ("d2p_high_low", "r2p_noisy"):
        metrics = json.loads((out / "evaluate" / name / "metrics.json").read_text())
        assert metrics["n_cases"] == 6 and set(metrics["pearson_r"]) >= {"rho0", "n"}
        assert (out / "evaluate" / name / "calibration.png").is_file()
    report = (out / "report" / "report.md").read_text()
    assert "## Experimental design" in report and "## Radiograph inference" in report
    assert "(0.473)" in report  # the paper's noisy-radiograph r for cs


def test_rerun_skips_every_stage(tiny_study):
    out, _ = tiny_study
    again = _study("run", "demo", "--out", str(out), *TINY)
    assert again.returncode == 0, again.stderr[-2000:]
    for stage in study_config.STAGES:
        assert f"{stage}: up to date, skipped" in again.stdout


def test_from_evaluate_redoes_only_evaluate_and_report(tiny_study):
    out, _ = tiny_study
    before = {s: json.loads((out / s / "manifest.json").read_text())["finished"]
              for s in ("generate", "train")}
    ckpt = next((out / "train").rglob("best-*.ckpt"))
    mtime = ckpt.stat().st_mtime_ns
    redo = _study("run", "demo", "--out", str(out), *TINY, "--from", "evaluate")
    assert redo.returncode == 0, redo.stderr[-2000:]
    assert "generate: up to date, skipped" in redo.stdout
    assert "train: up to date, skipped" in redo.stdout
    assert "evaluate: 2 models" in redo.stdout and "report: report:" in redo.stdout
    assert ckpt.stat().st_mtime_ns == mtime
    for s, finished in before.items():
        assert json.loads((out / s / "manifest.json").read_text())["finished"] == finished


def test_report_is_recomputed_from_saved_outputs(tiny_study):
    out, _ = tiny_study
    path = out / "report" / "report.md"
    text = path.read_text()
    path.unlink()
    result = _study("report", str(out))
    assert result.returncode == 0, result.stderr
    assert path.read_text() == text


def test_paper_plan_resolves_and_builds_every_stage(tmp_path):
    config = study_config.load("paper")
    dataset = __import__("pipeline.generate_stage", fromlist=["x"]).dataset_document(config)
    assert dataset["n_samples"] == 10000 and (dataset["scene"]["nr"], dataset["scene"]["nz"]) \
        == (64, 488)
    assert dataset["scene"]["velocities"] == ["low", "medium", "high"]
    plan = runner.plan(config, tmp_path)
    runs = [c for c in plan["generate"] if c[2] == "run"]
    assert [c[c.index("--shard") + 1] for c in runs] == [str(i) for i in range(8)]
    assert all(c[c.index("--of") + 1] == "8" for c in runs)
    assert [c[2] for c in plan["generate"][-2:]] == ["merge", "check"]
    assert len(plan["train"]) == 8
    for command in plan["train"]:
        assert command[3:6] == ["fit", "--config", command[5]]
        flags, rest = {}, command[6:]
        while rest:  # "--key value" pairs, or "--key=value" in one argument
            key, _, value = rest[0].partition("=")
            flags[key], rest = (value, rest[1:]) if value else (rest[1], rest[2:])
        assert flags["--trainer.devices"] == "8" and flags["--trainer.strategy"] == "ddp"
        assert flags["--data.paths"] == str(tmp_path / "generate" / "data" / "shards")
        assert "--trainer.max_epochs" not in flags  # the shipped 2,000 epochs
        assert flags["--trainer.callbacks+"] == "r2pvae.callbacks.ThroughputLog"


def test_paper_run_stops_with_the_slurm_script(tmp_path):
    result = _study("run", "paper", "--out", str(tmp_path / "p"))
    assert result.returncode == 3
    script = (tmp_path / "p" / "generate" / "slurm_array.sh").read_text()
    assert "#SBATCH --array=0-7 --cpus-per-task=32" in script
    assert "--shard $SLURM_ARRAY_TASK_ID --of 8" in script


@pytest.mark.parametrize("args, key", [
    (["-s", "train.experiments=[d2p_hihg]"], "train.experiments"),
    (["-s", "evaluate.n_posterior=1"], "evaluate.n_posterior"),
    (["-s", "evaluate.bogus=1"], "evaluate.bogus"),
    (["-s", "dataset.set.scene.nr=-4"], "scene.nr"),
])
def test_bad_config_is_one_line_naming_the_key_before_anything_is_written(tmp_path, args, key):
    out = tmp_path / "bad"
    result = _study("run", "demo", "--out", str(out), *args)
    assert result.returncode == 2
    assert key in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert not out.exists()


def _metrics(r: dict[str, float], n_cases: int = 500) -> dict:
    names = ["rho0", "rho_p", "cs", "s", "gamma0", "ps", "pe", "ce", "n"]
    return {"pearson_r": {n: r.get(n, 0.5) for n in names}, "n_cases": n_cases}


def test_findings_follow_the_numbers():
    metrics = {"d2p_high": _metrics({"ps": 0.1, "pe": 0.5, "n": 0.2}),
               "d2p_high_low": _metrics({"ps": 0.95, "pe": 0.97, "n": 0.91, "rho0": 0.9,
                                         "rho_p": 0.85}),
               "d2p_low": _metrics({"ce": 0.8}),
               "r2p_clean": _metrics({"cs": 0.8, "s": 0.9, "n": 0.9}),
               "r2p_noisy": _metrics({"cs": 0.5, "s": 0.5, "n": 0.95})}
    got = {f.claim.split(" (")[0]: f.holds for f in findings.check(metrics)}
    assert list(got.values()) == [True, True, False, False, True]
    assert findings.check({})[0].holds is None


def test_study_overrides_read_numbers_as_written():
    """`-s evaluate.seed=...` and the dataset's overrides take `5.1e5` as a number (not the
    YAML 1.1 string), as generate.py does."""
    from datagen.config import parse_overrides

    config = study_config.load("demo", parse_overrides(
        ["dataset.set.sampling.box.ce=[1.6e5, 4.9e5]", "evaluate.n_posterior=1e2"]))
    assert config.dataset.set["sampling.box.ce"] == [1.6e5, 4.9e5]
    assert config.evaluate.n_posterior == 100
