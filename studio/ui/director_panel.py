"""The environment director panel: the points of interest with their priority and strongest
emotion at the playhead, keying what a character feels, the rules table (read-only), the shot,
light and music at the playhead with the rule that chose them, "Direct" (one undoable macro)
and pinning a shot.
"""

from __future__ import annotations

import json
from typing import Any

from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from studio.core.time import TimeExpr
from studio.edit import SetContentField, SetKey
from studio.model.content import CameraShotContent
from studio.model.kinds import Emotion, TrackKind
from studio.model.project import Clip, EmotionKey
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
        self.points = QTreeWidget(self)
        self.points.setObjectName("directorPoints")
        self.points.setHeaderLabels(["Point of interest", "Priority", "Strongest emotion"])
        self.points.setToolTip("What competes for the camera at the playhead (highest first)")
        self.feel_who = QComboBox(self)
        self.feel_who.setToolTip("Whose emotion to key")
        self.feel_what = QComboBox(self)
        self.feel_what.addItems([e.value for e in Emotion])
        self.feel_what.setToolTip("What the character feels (shown on the face or not)")
        self.feel_how = QDoubleSpinBox(self)
        self.feel_how.setRange(0.0, 1.0)
        self.feel_how.setSingleStep(0.1)
        self.feel_how.setValue(0.8)
        self.feel_how.setToolTip("How strongly, 0 to 1")
        self.feel_button = QPushButton("&Key emotion", self)
        self.feel_button.setToolTip("Key this emotion at the playhead (undoable)")
        buttons = QHBoxLayout()
        buttons.addWidget(self.direct_button)
        buttons.addWidget(self.pin_button)
        feel = QHBoxLayout()
        for w in (self.feel_who, self.feel_what, self.feel_how, self.feel_button):
            feel.addWidget(w)
        layout = QVBoxLayout(self)
        layout.addLayout(buttons)
        layout.addWidget(self.now)
        layout.addWidget(self.points, 1)
        layout.addLayout(feel)
        layout.addWidget(self.rules, 1)
        self.feel_button.clicked.connect(self.key_emotion)
        self.direct_button.clicked.connect(self.direct)
        self.pin_button.clicked.connect(self.pin_at_playhead)
        session.playhead_changed.connect(lambda _t: self.show_now())
        session.changed.connect(lambda _c: self.show_now())
        session.reset.connect(self.show_rules)
        session.reset.connect(self._fill_cast)
        session.changed.connect(lambda _c: self._fill_cast())
        self._fill_cast()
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

    def _fill_cast(self) -> None:
        ids = [c.id for c in self.session.project.characters]
        if [self.feel_who.itemText(i) for i in range(self.feel_who.count())] != ids:
            self.feel_who.clear()
            self.feel_who.addItems(ids)
        self.feel_button.setEnabled(bool(ids))

    def key_emotion(self) -> bool:
        """Key the chosen emotion for the chosen character at the playhead: one undo step."""
        who = self.feel_who.currentText()
        if not who:
            return False
        t = self.session.schedule.to_document_time(self.session.playhead_s)
        key = EmotionKey(
            TimeExpr.at(round(t, 6)),
            Emotion(self.feel_what.currentText()),
            round(self.feel_how.value(), 3),
        )
        return self.session.push(SetKey(f"{who}/expression", key))

    def show_points(self) -> None:
        """The points of interest at the playhead, highest priority first."""
        import numpy as np

        from studio.director.emotion import EMOTIONS, EmotionTimeline, project_emotion_keys
        from studio.director.poi import sample_points
        from studio.director.rules import rules_for

        self.points.clear()
        project, schedule = self.session.project, self.session.schedule
        if not project.characters:
            return
        try:
            keys = project_emotion_keys(project, schedule)
            timeline = EmotionTimeline(project, schedule, keys)
            t = np.array([self.session.playhead_s])
            sampled = sample_points(project, schedule, timeline, rules_for(project), t)
        except Exception as e:  # a panel shows what it can; the reason is in the tooltip
            self.points.setToolTip(f"Cannot list the points of interest: {e}")
            return
        order = np.argsort(-sampled.priority[:, 0], kind="stable")
        for i in order:
            poi = sampled.pois[int(i)]
            feel = sampled.intensity[int(i), :, 0]
            top = int(np.argmax(feel))
            what = f"{EMOTIONS[top].value} {feel[top]:.2f}" if feel[top] > 0 else "neutral"
            QTreeWidgetItem(
                self.points,
                [f"{poi.kind.value} {poi.id}", f"{sampled.priority[int(i), 0]:.2f}", what],
            )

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
        self.show_points()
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
