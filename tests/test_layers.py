"""The layering rule of HOUSE_STYLE.md: each package imports only the packages before it, and
nothing below the line imports Qt, pyqtgraph or moderngl."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

STUDIO = Path(__file__).resolve().parents[1] / "studio"

LAYERS = [
    "core",
    "model",
    "edit",
    "engine",
    "speech|face|gesture",
    "director",
    "formats",
    "pipeline",
    "composer",
    # ---- the line ----
    "preview",
    "timeline",
    "ui",
    "cli",
]
BELOW_THE_LINE = LAYERS[: LAYERS.index("composer") + 1]
GUI_MODULES = ("PySide6", "pyqtgraph", "moderngl", "OpenGL", "shiboken6")
# Packages that share a layer may import each other; `data` holds files and may be used by all.
SHARED = {"data", "__init__", "__main__"}


def _layer_of(package: str) -> int:
    for i, names in enumerate(LAYERS):
        if package in names.split("|"):
            return i
    raise AssertionError(f"studio/{package} is in no layer of HOUSE_STYLE.md; add it to LAYERS")


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append((node.lineno, node.module))
    return found


def _modules() -> list[Path]:
    return sorted(p for p in STUDIO.rglob("*.py"))


def _package(path: Path) -> str:
    rel = path.relative_to(STUDIO).parts
    return rel[0].removesuffix(".py") if len(rel) > 1 or rel[0] == "cli.py" else "__init__"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(STUDIO)))
def test_imports_respect_the_layers(path: Path) -> None:
    package = _package(path)
    if package in SHARED:
        return
    layer = _layer_of(package)
    for line, module in _imports(path):
        top = module.split(".")[0]
        if package in BELOW_THE_LINE:
            assert top not in GUI_MODULES, (
                f"{path}:{line}: {package} is below the line, imports {module}"
            )
        if top == "studio" and module.count(".") >= 1:
            other = module.split(".")[1]
            if other in SHARED:
                continue
            assert _layer_of(other) <= layer, (
                f"{path}:{line}: studio.{package} may not import studio.{other} (a higher layer)"
            )


def test_the_model_loads_without_any_gui_library() -> None:
    code = (
        "import sys, studio.model.project, studio.formats.eml, studio.edit, studio.model.summary\n"
        f"bad = [m for m in sys.modules if m.split('.')[0] in {GUI_MODULES!r}]\n"
        "print(bad); sys.exit(1 if bad else 0)"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
