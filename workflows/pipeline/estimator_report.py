"""The report's section on the estimators: a summary against the paper's
R2P-VAE and the information limit, one table per estimator (`estimator_table`), a figure."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from . import estimator_table, estimators, manifest
from .config import StudyConfig

YES_NO = {None: "—", True: "yes", False: "no"}


def _labels() -> dict[str, str]:
    from .report_stage import LABELS

    return LABELS


def _load(out: Path, names: tuple[str, ...]) -> dict[str, dict[str, Any]]:
    from .report_stage import load_metrics

    return load_metrics(out, names)


def _intro(config: StudyConfig, bound_path: Path | None, bound, m: dict[str, Any],
           i50: int, i90: int) -> list[str]:
    est = config.estimators
    names = ", ".join(f"`{e}` ({estimators.ESTIMATOR_CONFIGS[e]})" for e in est.experiments)
    pooled = "; `_ensemble` pools the seeds' samples in equal parts" if len(est.seeds) > 1 else ""
    text = [
        f"Estimators: {names}; seeds {list(est.seeds)}{pooled}. Training flags beyond the "
        f"shipped configs: `{json.dumps(config.train.set)}` then `{json.dumps(est.set)}`; "
        f"{est.noise_draws} fresh noise draws of every training sample beside the stored one "
        "(`workflows/pipeline/noise_bank.py`; validation and test keep their stored draw). "
        "`r2p_noisy` is the paper's σ-VAE as the study's paper table trains it (stored noise "
        "only, `train.set`).", "",
        f"Coverage: the 95 % binomial band for {m['n_cases']} test cases is "
        f"{m['band_lower'][i50]:.3f}–{m['band_upper'][i50]:.3f} at 0.5 and "
        f"{m['band_lower'][i90]:.3f}–{m['band_upper'][i90]:.3f} at 0.9; `*` marks a coverage "
        "outside it. Widths in box widths (the paper's box; the uniform prior's sd is "
        f"{np.sqrt(estimator_table.PRIOR_VAR):.3f}).", ""]
    if bound is None:
        return [*text, "No bound file for this scale: the bound columns are —.", ""]
    return [*text,
            f"Bound: `{est.bound}`: {bound.where}. CRB = sqrt(diag F⁻¹), van Trees = "
            "sqrt(diag (F + 4π² I)⁻¹) (cos² prior), \"r allowed\" = sqrt(1 − 12 [(F + 12 I)⁻¹]_kk)"
            ": the posterior mean's r in the linear-Gaussian approximation with the uniform "
            "prior's variance 1/12 (`pipeline/estimator_table.py`).", ""]


def _summary_row(name: str, table: list[dict[str, Any]], m: dict[str, Any],
                 runs: dict[str, dict], i50: int, i90: int) -> str:
    v = estimator_table.verdict(table)
    r = {row["parameter"]: row["r"] for row in table}
    goal = estimator_table.GOAL_PARAMETERS
    members = [runs.get(x, {}) for x in m.get("runs", [name])]
    wall = sum(x.get("wall_s", 0.0) for x in members)
    epochs = "/".join(str(x.get("epochs", "—")) for x in members)
    return (f"| {name} | {' / '.join(f'{r[p]:.3f}' for p in goal)} | "
            f"{m['coverage_overall'][i50]:.3f} / {m['coverage_overall'][i90]:.3f} | "
            f"{YES_NO[v['coverage_in_band']]} | "
            f"{' / '.join(YES_NO[v['beats_paper'][p]] for p in goal)} | "
            f"{' / '.join(YES_NO[v['bound_allows'][p]] for p in goal)} | {epochs} | "
            f"{wall / 60:.1f} min |")


def lines(config: StudyConfig, out: Path, paper: dict[str, Any], names: list[str],
          target: Path) -> list[str]:
    """The estimator section's Markdown lines (none when the study has no estimators)."""
    est = config.estimators
    shown = ["r2p_noisy"] if "r2p_noisy" in config.train.experiments else []
    shown += [name for name, _ in estimators.evaluations(config)]
    found = _load(out, tuple(shown))
    if not est.experiments or not found:
        return []
    bound_path = est.bound_path()
    bound = estimator_table.read_bound(bound_path) if bound_path and bound_path.is_file() \
        else None
    box = bound.box if bound is not None else estimator_table.default_box(names)
    paper_r = paper["r2p_table"]["corr"]["noisy_radiograph"]
    paper_mape = paper["r2p_table"]["mape"]["noisy_radiograph"]
    tables = {name: estimator_table.rows(m, names, box, bound, paper_r, paper_mape)
              for name, m in found.items()}
    first = next(iter(found.values()))
    i50, i90 = (int(np.argmin(np.abs(np.asarray(first["levels"]) - v))) for v in (0.5, 0.9))
    train = manifest.read(out, "train") or {}
    runs = {**train.get("experiments", {}), **train.get("estimators", {})}
    text = ["## Estimators on noisy radiographs (high + low), against the information limit",
            "", *_intro(config, bound_path, bound, first, i50, i90)]
    if note := config.report.get("bound_note"):
        text += [f"Bound caveat: {note}", ""]
    goal = " / ".join(f"{paper_r[names.index(p)]:.3f}" for p in estimator_table.GOAL_PARAMETERS)
    text += [f"| estimator | r cs / s / n (paper {goal}) | coverage 0.5 / 0.9 (pooled) | "
             "all 18 coverages in band | beats the paper's r on cs / s / n | "
             "bound allows the paper's r on cs / s / n | epochs | train wall |",
             "|---|---|---|---|---|---|---|---|"]
    text += [_summary_row(n, t, found[n], runs, i50, i90) for n, t in tables.items()]
    fig = estimator_table.figure(tables, _labels(), target / "figures" / "estimators.png")
    text += ["", f"![estimators](figures/{fig.name})", ""]
    for name, table in tables.items():
        m = found[name]
        extra = f", σ* = {m['sigma_star']:.3f}" if "sigma_star" in m else ""
        text += [f"### {name}", "", f"{m.get('estimator', 'sigma_vae')}, runs "
                 f"{m.get('runs', [name])}{extra}; {m['n_samples']} posterior samples per case.",
                 "", *estimator_table.markdown(table, _labels()), ""]
    return text
