"""A second checkout's code for a benchmark to time beside this one (`--baseline SRC`)."""

from __future__ import annotations

import os
import subprocess


def describe(src: str) -> str:
    """`src` and the commit of the checkout it lies in (git), for the table's label."""
    try:
        commit = subprocess.run(["git", "-C", src, "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return f"`{src}`"
    return f"`{src}` (commit {commit})"


def environment(src: str | None, **extra: str) -> dict:
    """This process's environment with `extra`, and `src` first on `PYTHONPATH` if given."""
    env = {**os.environ, **extra}
    if src is not None:
        env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    return env
