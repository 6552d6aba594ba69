"""Dataset generation keeps the promises of workflows/README.md "Storage, resume and failures".

A tiny real run (4 samples, shards of 2, one speed, 8 × 61 cells): a crash between recording a
shard and deleting its per-sample files is mended by the rerun; a config error of any kind is
refused before the out directory is touched; one part runs at a time; `check` names leftovers
and stray files; `repair` lets a rerun remake a bad shard; `-s` numbers read as written.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

WORKFLOWS = Path(__file__).resolve().parent.parent / "workflows"
sys.path.insert(0, str(WORKFLOWS))

from datagen import store  # noqa: E402
from datagen.check import check  # noqa: E402
from datagen.config import ConfigError, load_config, parse_overrides  # noqa: E402
from datagen.generate import generate  # noqa: E402

SETTINGS = {"name": "promises", "n_samples": 4, "seed": 3, "shard_size": 2,
            "scene": {"nr": 8, "nz": 61, "velocities": ["high"], "times": [12.0e-6]}}
CLI = [sys.executable, str(WORKFLOWS / "generate.py")]


def write_config(path: Path, **changes) -> Path:
    path.write_text(yaml.safe_dump(SETTINGS | changes), encoding="utf-8")
    return path


def cli(*args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=timeout)


def assert_one_line_error(result: subprocess.CompletedProcess, *needles: str) -> None:
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]


@pytest.fixture(scope="module")
def config_file(tmp_path_factory) -> Path:
    return write_config(tmp_path_factory.mktemp("cfg") / "promises.yaml")


@pytest.fixture(scope="module")
def finished(config_file, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("finished") / "d"
    generate(load_config(config_file), out, workers=1, progress=False)
    assert check(out) == []
    return out


def test_a_crash_before_the_per_sample_files_are_deleted_is_mended_by_the_rerun(
        config_file, tmp_path, monkeypatch):
    out = tmp_path / "d"
    config = load_config(config_file)

    def crash(out_dir, sample_ids):
        raise KeyboardInterrupt("killed after the shard was recorded")

    monkeypatch.setattr(store, "drop_samples", crash)
    with pytest.raises(KeyboardInterrupt):
        generate(config, out, workers=1, progress=False)
    monkeypatch.undo()
    assert list((out / "samples").glob("*.npz"))  # the crash left them
    part = store.read_json(store.part_file(out, 0, 1))
    assert set(part["shards"]) == {"0"}
    report = generate(config, out, workers=1, progress=False)
    assert report.made == 2  # shard 1 only: shard 0 is recorded
    assert not list((out / "samples").iterdir())
    assert check(out) == []


def test_check_reports_leftover_samples_and_stray_shard_files(finished, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(finished, copy)
    (copy / "samples" / "sample-0000001.npz").write_bytes(b"left behind")
    (copy / "shards" / "shard-00007.h5.partial").write_bytes(b"stray")
    (copy / "shards" / "notes.txt").write_text("stray")
    problems = check(copy)
    assert any("samples/sample-0000001.npz" in p and "left" in p for p in problems), problems
    assert any("shards/shard-00007.h5.partial" in p for p in problems), problems
    assert any("shards/notes.txt" in p for p in problems), problems
    result = cli("check", str(copy))
    assert result.returncode == 1 and "sample-0000001.npz" in result.stdout


def test_check_prints_a_summary(finished):
    result = cli("check", str(finished))
    assert result.returncode == 0, result.stdout + result.stderr
    manifest = json.loads((finished / "manifest.json").read_text())
    size = sum(r["bytes"] for r in manifest["shards"])
    assert (f"ok: 2 shards, 4 samples stored, 0 failed, {size} bytes"
            in result.stdout), result.stdout


def test_repair_then_rerun_remakes_a_corrupt_shard(finished, config_file, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(finished, copy)
    original = (finished / "shards" / "shard-00001.h5").read_bytes()
    target = copy / "shards" / "shard-00001.h5"
    data = bytearray(original)
    data[len(data) // 2] ^= 0xFF
    target.write_bytes(bytes(data))
    assert check(copy) != []
    repaired = cli("repair", str(copy))
    assert repaired.returncode == 0, repaired.stdout + repaired.stderr
    assert "shard-00001.h5" in repaired.stdout
    rerun = cli("run", str(config_file), "--out", str(copy), "--workers", "1", "--no-progress")
    assert rerun.returncode == 0, rerun.stdout + rerun.stderr
    assert "2 samples made" in rerun.stdout
    assert check(copy) == []
    assert (copy / "shards" / "shard-00000.h5").read_bytes() == (
        finished / "shards" / "shard-00000.h5").read_bytes()


@pytest.mark.parametrize(("setting", "named"), [
    ("scene.overrides={materials.aluminum.eos.rho0: 3.0}",
     "scene.overrides.materials.aluminum.eos.rho0"),
    ("scene.overrides={regions.flyer.colour: red}", "scene.overrides.regions.flyer.colour"),
    ("radiography={spectrum: 9MeV}", "radiography"),
    ("radiography={disable: [glare]}", "radiography"),
    ("radiography={ranges: {gamma: {rate: [-5, 1]}}}", "radiography"),
    ("scene.name=flyer_plat", "scene.name"),
])
def test_config_errors_are_refused_before_any_sample_or_file(setting, named, config_file,
                                                              tmp_path):
    out = tmp_path / "d"
    result = cli("run", str(config_file), "--out", str(out), "-s", setting, "--no-progress",
                 "--workers", "1", timeout=120)
    assert_one_line_error(result, named)
    assert not out.exists()


def test_a_refused_run_leaves_the_corrected_command_free_to_run(config_file, tmp_path):
    out = tmp_path / "d"
    bad = cli("run", str(config_file), "--out", str(out), "-s", "scene.name=flyer_plat",
              "--workers", "1", "--no-progress")
    assert bad.returncode == 2
    good = cli("run", str(config_file), "--out", str(out), "--workers", "1", "--no-progress")
    assert good.returncode == 0, good.stdout + good.stderr
    assert check(out) == []


def test_a_second_run_of_the_same_part_is_refused_with_one_line(config_file, tmp_path):
    out = tmp_path / "d"
    config = load_config(config_file)
    store.make_dirs(out)
    with store.part_lock(out, 0, 1):
        result = cli("run", str(config_file), "--out", str(out), "--workers", "1",
                     "--no-progress")
        assert_one_line_error(result, "part 0 of 1", "already running")
        assert not list((out / "samples").iterdir())
    report = generate(config, out, workers=1, progress=False)  # the lock went with its holder
    assert report.made == 4


def test_two_runs_started_together_leave_one_sound_dataset(config_file, tmp_path):
    out = tmp_path / "d"
    command = [*CLI, "run", str(config_file), "--out", str(out), "--workers", "1",
               "--no-progress"]
    procs = [subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]
    results = [(p.wait(timeout=600), *p.communicate()) for p in procs]
    statuses = sorted(rc for rc, _, _ in results)
    refused = [err for rc, _, err in results if rc == 2]
    assert statuses in ([0, 0], [0, 2]), results
    assert all("already running" in err and len(err.strip().splitlines()) == 1
               for err in refused), refused
    assert check(out) == []


@pytest.mark.parametrize(("value", "expected"), [
    ("5.1e5", 5.1e5), ("5.1e+5", 5.1e5), ("1e-6", 1e-6), ("12", 12), ("-3.5E2", -350.0),
])
def test_numbers_in_overrides_read_as_written(value, expected):
    overrides = parse_overrides([f"sampling.box.ce={value}"])
    assert overrides["sampling.box.ce"] == expected
    assert type(overrides["sampling.box.ce"]) is type(expected)


def test_a_box_override_in_e_notation_is_accepted():
    config = load_config("demo", parse_overrides(["sampling.box.ce=[5.1e5, 5.2e5]"]))
    assert config.box["ce"] == (5.1e5, 5.2e5)


def test_config_files_read_numbers_as_written(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("name: c\nn_samples: 2\nsampling:\n  box:\n    ce: [5.1e5, 5.2e5]\n",
                    encoding="utf-8")
    assert load_config(path).box["ce"] == (5.1e5, 5.2e5)


def test_a_yaml_syntax_error_names_the_file_on_one_line(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: c\nn_samples: [2\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"broken\.yaml"):
        load_config(path)
    result = cli("run", str(path), "--out", str(tmp_path / "d"), timeout=120)
    assert_one_line_error(result, "broken.yaml")
    assert not (tmp_path / "d").exists()


