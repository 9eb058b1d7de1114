"""The environment director panel: the rules table (read-only), the shot, light and music at the
playhead with the rule that chose them, "Direct" (one undoable macro) and pinning a shot.
"""

from __future__ import annotations

import json
from typing import Any

from PySide6.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QPushButton,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from studio.edit import SetContentField
from studio.model.content import CameraShotContent
from studio.model.kinds import TrackKind
from studio.model.project import Clip
from studio.ui.session import Session


def _fill(parent: QTreeWidget | QTreeWidgetItem, key: str, value: Any) -> None:
    if isinstance(value, dict):
        item = QTreeWidgetItem(parent, [key, ""])
        for k, v in value.items():
            _fill(item, str(k), v)
    else:
        text = json.dumps(value) if not isinstance(value, str) else value
        item = QTreeWidgetItem(parent, [key, text])
        item.setToolTip(1, text)


class DirectorPanel(QWidget):
    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.now = QLabel(self)
        self.now.setObjectName("directorNow")
        self.now.setWordWrap(True)
        self.now.setToolTip("The shot, light and music at the playhead, and the rule behind each")
        self.direct_button = QPushButton("&Direct", self)
        self.direct_button.setToolTip("Regenerate the camera, light and music tracks (undoable)")
        self.pin_button = QPushButton("&Pin shot", self)
        self.pin_button.setToolTip("Keep the shot at the playhead when directing again")
        self.rules = QTreeWidget(self)
        self.rules.setObjectName("directorRules")
        self.rules.setHeaderLabels(["Rule", "Value"])
        self.rules.setToolTip("The director's rules (studio/data/director_rules.json), read-only")
        buttons = QHBoxLayout()
        buttons.addWidget(self.direct_button)
        buttons.addWidget(self.pin_button)
        layout = QVBoxLayout(self)
        layout.addLayout(buttons)
        layout.addWidget(self.now)
        layout.addWidget(self.rules, 1)
        self.direct_button.clicked.connect(self.direct)
        self.pin_button.clicked.connect(self.pin_at_playhead)
        session.playhead_changed.connect(lambda _t: self.show_now())
        session.changed.connect(lambda _c: self.show_now())
        session.reset.connect(self.show_rules)
        self.show_rules()

    def show_rules(self) -> None:
        self.rules.clear()
        try:
            from studio.director.rules import default_table

            table = default_table()
        except Exception as e:
            QTreeWidgetItem(self.rules, ["unavailable", str(e)])
            return
        for key, value in table.items():
            if key not in ("format", "version", "description"):
                _fill(self.rules, key, value)
        self.show_now()

    def clip_at(self, kind: TrackKind) -> Clip | None:
        schedule, t = self.session.schedule, self.session.playhead_s
        for clip in self.session.project.track(kind.value).clips:
            r = schedule.clip_ranges.get(clip.id)
            if r is not None and r.start_s <= t < r.end_s:
                return clip
        return None

    def show_now(self) -> None:
        lines = []
        for kind in (TrackKind.CAMERA, TrackKind.LIGHT, TrackKind.MUSIC):
            clip = self.clip_at(kind)
            if clip is None:
                lines.append(f"{kind.value}: none")
                continue
            why = getattr(clip.content, "rule", "")
            pinned = " (pinned)" if getattr(clip.content, "pinned", False) else ""
            lines.append(f"{kind.value}: {clip.name}{pinned}" + (f" — {why}" if why else ""))
        self.now.setText("\n".join(lines))
        shot = self.clip_at(TrackKind.CAMERA)
        self.pin_button.setEnabled(shot is not None and not getattr(shot.content, "pinned", True))

    def direct(self) -> bool:
        from studio.director.director import direct

        try:
            macro = direct(self.session.project, self.session.schedule)
        except Exception as e:
            self.session.refused.emit(f"Cannot direct: {e}")
            return False
        return self.session.push(macro)

    def pin_at_playhead(self) -> bool:
        shot = self.clip_at(TrackKind.CAMERA)
        if shot is None or not isinstance(shot.content, CameraShotContent):
            self.session.refused.emit("There is no shot at the playhead to pin")
            return False
        return self.session.push(SetContentField(shot.id, "pinned", True))
