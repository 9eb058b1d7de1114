"""Test set-up shared by the whole suite: Qt runs offscreen; paths to the examples and references."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# Speech and music caches go to a folder of the test run, never the user's ~/.cache.
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="vh-studio-test-cache-")
# Settings too, for the studios that tests start in subprocesses (in-process ones: below).
os.environ["XDG_CONFIG_HOME"] = tempfile.mkdtemp(prefix="vh-studio-test-config-")

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "projects_example"
REFERENCE = REPO.parent / "shared" / "reference"


@pytest.fixture(autouse=True)
def temporary_settings(tmp_path: Path) -> Iterator[None]:
    """The studio's preferences, layout and recent files (QSettings, native and INI formats)
    go to the test's folder, never the user's ~/.config; afterwards to an empty one, so that no
    later test sees what this one stored."""
    from PySide6.QtCore import QSettings

    forms = (QSettings.Format.NativeFormat, QSettings.Format.IniFormat)
    for form in forms:
        QSettings.setPath(form, QSettings.Scope.UserScope, str(tmp_path / "settings"))
    yield
    for form in forms:
        QSettings.setPath(form, QSettings.Scope.UserScope, str(tmp_path / "settings-after"))


@pytest.fixture
def hello_world_path() -> Path:
    return EXAMPLES / "hello_world.eml"


def _examples_state() -> dict[str, bytes]:
    """Every file under projects_example/ with its bytes' digest (the tests must leave them)."""
    import hashlib

    return {
        str(p.relative_to(EXAMPLES)): hashlib.sha256(p.read_bytes()).digest()
        for p in sorted(EXAMPLES.rglob("*"))
        if p.is_file()
    }


_EXAMPLES_AT_START = _examples_state()


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    """Fail the run if a test wrote into projects_example/ (an example spoken, autosaved or
    re-saved in place): tests work on copies."""
    now = _examples_state()
    changed = sorted(
        name
        for name in set(now) | set(_EXAMPLES_AT_START)
        if now.get(name) != _EXAMPLES_AT_START.get(name)
    )
    if changed:
        print(f"\nthe tests changed projects_example/: {', '.join(changed)}")
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
