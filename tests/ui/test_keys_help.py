"""Help ▸ Keys and Mouse lists every key the window answers to, and the same table as the
user's documentation (docs/studio.md)."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import re
from html import escape
from pathlib import Path

import pytest
from PySide6.QtGui import QAction, QShortcut
from pytestqt.qtbot import QtBot

from studio.model.project import Project
from studio.ui.main_window import MainWindow
from studio.ui.shortcuts import HELP

pytestmark = pytest.mark.gui

DOC = Path(__file__).resolve().parents[2] / "docs" / "studio.md"


def doc_table() -> list[tuple[str, str]]:
    text = DOC.read_text("utf-8").split("## Keys and mouse", 1)[1]
    rows = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and len(cells) == 2 and not set(cells[0]) <= {"-"}:
            rows.append((cells[0], cells[1]))
    return rows[1:]  # without the header


def test_the_help_is_the_documented_table() -> None:
    assert doc_table() == list(HELP)


def test_every_key_the_window_answers_to_is_in_the_help(qtbot: QtBot) -> None:
    window = MainWindow(Project())
    qtbot.addWidget(window)
    listed = " ".join(k for k, _v in HELP)
    tokens = set(re.split(r"[ ,/]+", listed)) | {",", "."}
    keys = {a.shortcut().toString() for a in window.actions() if not a.shortcut().isEmpty()}
    keys |= {s.key().toString() for s in window.findChildren(QShortcut)}
    missing = {k for k in keys if k not in tokens}
    assert missing == set(), f"keys missing from Help ▸ Keys and Mouse: {missing}"
    html = window.keys_help_html()
    for key, what in HELP:
        assert escape(key) in html and escape(what) in html


def help_tokens() -> set[str]:
    listed = " ".join(k for k, _v in HELP)
    return set(re.split(r"[ ,/]+", listed)) | {",", "."}


def test_every_shortcut_of_every_action_and_the_timeline_keys_are_in_the_help(
    qtbot: QtBot,
) -> None:
    window = MainWindow(Project())
    qtbot.addWidget(window)
    keys = {
        k.toString() for a in window.findChildren(QAction) for k in a.shortcuts() if not k.isEmpty()
    }
    keys |= {s.key().toString() for s in window.findChildren(QShortcut)}
    assert {"Ctrl+Y", "M", "I", "O", "Alt+X", "Shift+Left", "Ctrl+A", "+", "-", "="} <= keys
    # the timeline's own keys (TimelineView.keyPressEvent: they need its focus)
    keys |= {"Left", "Right", "Alt+Left", "Alt+Right", "Delete", "Ctrl+C", "Ctrl+V"}
    missing = keys - help_tokens()
    assert missing == set(), f"keys missing from Help ▸ Keys and Mouse: {missing}"
