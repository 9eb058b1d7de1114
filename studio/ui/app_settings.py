"""The studio's names and stored settings: the application's name, where preferences and
recent files are kept, where an autosave goes, and the bundled example project."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from PySide6.QtCore import QSettings, QStandardPaths

import studio

APP_NAME = "Studio"
ORGANISATION = "vh-studio"
AUTOSAVE_SUFFIX = ".autosave"
RECENT_MAX = 8


def example_path() -> Path | None:
    """The bundled example project (`projects_example/hello_world.eml`), if it is there."""
    candidate = Path(studio.__file__).resolve().parents[1] / "projects_example" / "hello_world.eml"
    return candidate if candidate.is_file() else None


def autosave_path(path: Path | None) -> Path:
    """`NAME.eml.autosave` beside the project; for an unsaved one, in the recovery folder."""
    if path is not None:
        return path.with_name(path.name + AUTOSAVE_SUFFIX)
    folder = Path(QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation))
    return folder / "recovery" / ("untitled.eml" + AUTOSAVE_SUFFIX)


def settings() -> QSettings:
    """The studio's stored preferences, layout and recent files."""
    return QSettings(ORGANISATION, APP_NAME)


def recent_files(stored: QSettings) -> list[str]:
    """The recently opened projects, newest first, as stored paths."""
    value: Any = stored.value("recent", [])
    if isinstance(value, str):  # QSettings gives a one-item list back as a plain string
        return [value]
    return [str(v) for v in value or []]


def remember_recent(stored: QSettings, path: Path) -> None:
    """Put `path` first in the recent files, once, keeping at most RECENT_MAX."""
    name = str(path.resolve())
    recent = [name] + [p for p in recent_files(stored) if p != name]
    stored.setValue("recent", recent[:RECENT_MAX])


LAYOUT_KEYS = ("window/geometry", "window/state")
"""Where the window's size and position and its docks' arrangement are kept between runs."""


def forget_layout(stored: QSettings) -> None:
    """Drop the kept window layout: the next start (as View ▸ Reset Layout now) arranges the
    docks for the screen."""
    for key in LAYOUT_KEYS:
        stored.remove(key)
    stored.sync()
