"""What code and machine made a result: commit, source fingerprint, library versions, CPU.

Every run's summary and sweep record carries :func:`provenance`. The fingerprint hashes the
library's own source files (``pacro/**/*.py``) only, so a change to docs, tests or benchmarks
leaves it alone and any change to what runs changes it.
"""

from __future__ import annotations

import functools
import hashlib
import platform
import subprocess
from importlib import metadata
from pathlib import Path

LIBRARY = Path(__file__).resolve().parent
VERSIONED = ("pin", "crocoddyl", "mujoco", "numpy")
"""Distributions whose versions a record names."""


def fingerprint(root: Path = LIBRARY) -> str:
    """SHA-256 (first 16 hex digits) of every ``*.py`` below ``root``, paths included."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(LIBRARY.parent), *args], capture_output=True,
                             text=True, timeout=5, check=True)  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


@functools.cache
def provenance() -> dict:
    """The code version and machine of this process (computed once per process).

    Keys: ``package_version``; ``git_commit`` and ``git_dirty`` (``None`` outside a git
    checkout of pacro); ``fingerprint``; ``versions`` of :data:`VERSIONED`; ``cpu``.
    """
    inside = (LIBRARY.parent / ".git").exists()
    commit = _git("rev-parse", "HEAD") if inside else None
    status = _git("status", "--porcelain", "--untracked-files=no") if commit else None
    return {
        "package_version": _version("pacro"),
        "git_commit": commit,
        "git_dirty": None if status is None else bool(status),
        "fingerprint": fingerprint(),
        "versions": {name: _version(name) for name in VERSIONED},
        "cpu": _cpu(),
    }
