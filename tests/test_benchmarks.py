"""The benchmarks stay runnable: each module imports, and the quick ones print their JSON.
(They measure; they do not assert speeds. `python -m benchmarks` runs them all.)"""

from __future__ import annotations

import importlib
import json
import subprocess
import sys

import pytest

from benchmarks.__main__ import MODULES  # the one list `python -m benchmarks` runs


@pytest.mark.parametrize("name", MODULES)
def test_every_benchmark_module_imports(name: str) -> None:
    module = importlib.import_module(f"benchmarks.{name}")
    assert callable(module.main)


@pytest.mark.parametrize("name", ["composer", "engine", "story"])
def test_quick_benchmarks_print_their_figures(name: str) -> None:
    run = subprocess.run(
        [sys.executable, "-m", f"benchmarks.{name}"], capture_output=True, text=True, timeout=300
    )
    assert run.returncode == 0, run.stderr
    figures = json.loads(run.stdout)
    assert any("baseline" in key for key in figures)
