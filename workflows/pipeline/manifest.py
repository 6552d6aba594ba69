"""Stage manifests: `OUT/<stage>/manifest.json` records what a finished stage was made from.

A manifest holds the stage's digest (`StudyConfig.digest`), its inputs, its outputs, its wall
time and the commit and machine it ran on; it is written last, under a temporary name renamed
into place, so a stage killed part-way has no manifest and runs again.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import time
from pathlib import Path
from typing import Any


def write_json(path: Path, data: Any) -> None:
    """Write JSON atomically (temporary file, then rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True))
    tmp.replace(path)


def read(out: Path, stage: str) -> dict[str, Any] | None:
    """The stage's manifest, or None if it never finished."""
    path = out / stage / "manifest.json"
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError:
        return None


def is_current(out: Path, stage: str, digest: str) -> bool:
    """Whether the stage finished with this digest and its outputs are still there."""
    found = read(out, stage)
    if found is None or found.get("digest") != digest:
        return False
    return all((out / p).exists() for p in found.get("outputs", []))


def commit() -> str:
    """The git commit of the workflows (with '+dirty' for uncommitted changes), or ''."""
    here = Path(__file__).parent
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=10, cwd=here).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, cwd=here).stdout
    except (OSError, subprocess.SubprocessError):
        return ""
    return head + ("+dirty" if dirty.strip() and head else "")


def machine() -> str:
    """CPU count and model, e.g. '2 cores, x86_64'."""
    return f"{os.cpu_count()} cores, {platform.machine()}, {platform.system()}"


def write(out: Path, stage: str, digest: str, *, outputs: list[str], wall_s: float,
          extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """Record a finished stage; `outputs` are paths relative to `out`."""
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    data = {"stage": stage, "digest": digest, "outputs": outputs, "wall_s": round(wall_s, 2),
            "finished": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
            "commit": commit(), "machine": machine(), "load_1min": round(load, 2),
            **(extra or {})}
    write_json(out / stage / "manifest.json", data)
    return data
