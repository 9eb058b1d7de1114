"""Starting the Qt studio (placeholder until the main window lands)."""

from __future__ import annotations

from pathlib import Path


def run_studio(path: Path | None) -> int:
    raise NotImplementedError
