"""A second checkout's code for a benchmark to time beside this one (`--baseline SRC`)."""

from __future__ import annotations

import subprocess


def describe(src: str) -> str:
    """`src` and the commit of the checkout it lies in (git), for the table's label."""
    try:
        commit = subprocess.run(["git", "-C", src, "rev-parse", "--short", "HEAD"],
                                capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return f"`{src}`"
    return f"`{src}` (commit {commit})"
