"""Helpers to record benchmark results (JSON + Markdown) atomically."""

from __future__ import annotations

import json
import platform
import sys
from pathlib import Path

from pacro._io import write_atomic

RESULTS = Path(__file__).resolve().parent / "results"


def record(name: str, rows: list[dict], markdown: str, command: str) -> None:
    """Write results/NAME.json and results/NAME.md."""
    meta = {
        "command": command,
        "python": sys.version.split()[0],
        "machine": platform.machine(),
        "processor": platform.processor(),
    }
    write_atomic(
        RESULTS / f"{name}.json", json.dumps({"meta": meta, "rows": rows}, indent=2, default=float)
    )
    write_atomic(RESULTS / f"{name}.md", f"<!-- produced by `{command}` -->\n\n{markdown}\n")
