"""Test set-up shared by the whole suite: Qt runs offscreen; paths to the examples and references."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "projects_example"
REFERENCE = REPO.parent / "shared" / "reference"


@pytest.fixture
def hello_world_path() -> Path:
    return EXAMPLES / "hello_world.eml"
