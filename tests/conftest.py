"""Test set-up shared by the whole suite: Qt runs offscreen; paths to the examples and references."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# Speech and music caches go to a folder of the test run, never the user's ~/.cache.
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="vh-studio-test-cache-")

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "projects_example"
REFERENCE = REPO.parent / "shared" / "reference"


@pytest.fixture
def hello_world_path() -> Path:
    return EXAMPLES / "hello_world.eml"
