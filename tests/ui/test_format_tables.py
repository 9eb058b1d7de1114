"""File ▸ Export and File ▸ Import read the exporters' and importers' tables: a box per export
format with the table's title and suffix, and an Import filter with every motion suffix."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from PySide6.QtCore import QSettings
from pytestqt.qtbot import QtBot

from studio.model.project import Character, Project
from studio.pipeline.exports import BML_TARGETS, EXPORTERS
from studio.pipeline.motion_import import MOTION_SUFFIXES
from studio.ui.export_dialog import ExportDialog
from studio.ui.window_dialogs import MOTION_FILTER

pytestmark = pytest.mark.gui


def test_the_export_dialog_offers_every_exporter(qtbot: QtBot, tmp_path: Path) -> None:
    project = Project(characters=[Character("john", "John")])
    dialog = ExportDialog(project, tmp_path / "scene.eml", QSettings())
    qtbot.addWidget(dialog)
    assert list(dialog.boxes) == [e.name for e in EXPORTERS]
    assert [b.text() for b in dialog.boxes.values()] == [e.title for e in EXPORTERS]
    assert [dialog.bml_target.itemText(i) for i in range(dialog.bml_target.count())] == list(
        BML_TARGETS
    )
    for box in dialog.boxes.values():
        box.setChecked(True)
    assert [p.name for p in dialog.request().targets()] == [f"scene{e.suffix}" for e in EXPORTERS]


def test_the_import_filter_has_every_motion_suffix() -> None:
    assert "*.wrz" in MOTION_FILTER and "*.wrl.gz" in MOTION_FILTER
    assert all(f"*{suffix}" in MOTION_FILTER.split("(")[1] for suffix in MOTION_SUFFIXES)
