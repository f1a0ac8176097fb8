"""The package's layers: a module imports from its own layer or the ones below it, never above,
and the package imports nothing from inputs/, bench/ or tests/ (they use it, not the reverse)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "analysis" / "src" / "luding_analysis"
# bottom to top; errors is below everything, cli above everything
LAYERS = ("errors", "io", "physics", "presentation", "studies", "jobs", "cli")


def layer_of(module: str) -> str | None:
    """'luding_analysis.io.logs' -> 'io'; the package root itself -> None."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[0] == "luding_analysis" else None


def imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text())
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                raise AssertionError(f"{path}: relative import (the package uses absolute imports)")
            names.append(node.module or "")
            names += [f"{node.module}.{a.name}" for a in node.names if node.module == "luding_analysis"]
        elif isinstance(node, ast.Import):
            names += [a.name for a in node.names]
    return names


MODULES = sorted(PACKAGE.rglob("*.py"))


def own_layer(path: Path) -> str:
    rel = path.relative_to(PACKAGE).parts
    return rel[0] if len(rel) > 1 else rel[0].removesuffix(".py")


def test_every_module_lies_in_a_layer():
    strays = [p.name for p in MODULES if own_layer(p) not in LAYERS and p.name != "__init__.py"]
    assert not strays, f"modules outside the layers {LAYERS}: {strays}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_point_down(path: Path):
    mine = own_layer(path)
    if mine not in LAYERS:
        return   # the package's __init__
    for name in imports(path):
        assert not name.split(".")[0] in ("inputs", "bench", "tests", "reproduce"), f"{path.name} imports {name}"
        theirs = layer_of(name)
        if theirs in LAYERS:
            assert LAYERS.index(theirs) <= LAYERS.index(mine), (
                f"{path.relative_to(PACKAGE)} ({mine}) imports {name} ({theirs}), a layer above it")


def test_the_check_catches_an_upward_import(tmp_path: Path):
    """A physics module importing from jobs must fail the rule above."""
    bad = tmp_path / "bad.py"
    bad.write_text("from luding_analysis.jobs.runner import main\n")
    assert LAYERS.index(layer_of(imports(bad)[0])) > LAYERS.index("physics")
