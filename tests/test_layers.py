"""The package layers of ``shared/reference/design.md``: a package uses only the ones below it."""

from __future__ import annotations

import ast
from pathlib import Path

import pacro

ROOT = Path(pacro.__file__).parent
LAYERS = {
    **dict.fromkeys(("exceptions", "_numbers", "_io", "_gl", "_provenance", "_dataclass_io",
                     "_vocabulary", "_registry", "__init__"), 0),
    "models": 1, "wire": 1, "validate": 2, "estimation": 2, "runs": 2, "tasks": 2,
    "rig": 3, "viz": 3, "logs": 3, "control": 4,
    "experiments": 5, "envs": 5, "realtime": 5, "twin": 6, "cli": 7,
}  # fmt: skip
APART = {frozenset(("validate", "runs")), frozenset(("validate", "tasks")),
         frozenset(("validate", "estimation"))}  # same layer, and must not use each other


def _imports(path: Path, text: str | None = None) -> set[str]:
    """The pacro packages a module imports (relative or absolute)."""
    parts = path.relative_to(ROOT).parts
    found = set()
    for node in ast.walk(ast.parse(path.read_text() if text is None else text)):
        if not isinstance(node, ast.ImportFrom):
            continue
        if node.level:
            base = list(parts[:-1])[: len(parts) - node.level]
            full = base + [m for m in (node.module or "").split(".") if m]
            if not full:  # "from .. import x": names of the root package
                full = [alias.name for alias in node.names]
                found.update(full)
                continue
            found.add(full[0])
        elif node.module and node.module.split(".")[0] == "pacro":
            found.add(node.module.split(".")[1] if "." in node.module else "__init__")
    return {f.removesuffix(".py") for f in found}


def test_every_package_uses_only_the_ones_below_it():
    wrong = []
    for path in ROOT.rglob("*.py"):
        package = path.relative_to(ROOT).parts[0].removesuffix(".py")
        layer = LAYERS[package]
        for used in _imports(path) - {package}:
            if used not in LAYERS:
                continue
            if LAYERS[used] > layer or (LAYERS[used] == layer and layer not in (0, 2)) or \
                    frozenset((package, used)) in APART:  # fmt: skip
                wrong.append(f"{path.relative_to(ROOT)} uses {used}")
    assert not wrong, wrong


def test_the_check_sees_an_upward_import():
    probe = ROOT / "control" / "probe.py"  # parsed from text, never written
    assert _imports(probe, "from ..experiments import x\n") == {"experiments"}
    assert _imports(probe, "from .mpc import y\n") == {"control"}
    assert _imports(probe, "from pacro.logs import z\n") == {"logs"}
