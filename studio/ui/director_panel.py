"""The environment director panel: the shot, light and music at the playhead and the rule behind
them, "Direct" (one undoable macro) and pinning a shot; the points of interest at the playhead,
their priorities and the characters' emotions over time (studio/ui/director_plot.py), keying or
removing what a character feels; and the editable rules table (studio/ui/director_rules.py).

What the director sees is sampled again after each change; a playhead move only moves the
plots' line and lists the points at the new time.
"""

from __future__ import annotations

import itertools

import numpy as np
from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QTabWidget,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from studio.core.time import TIME_TOLERANCE_S, TimeExpr
from studio.edit import RemoveKey, SetContentField, SetKey
from studio.model.content import CameraShotContent, LightContent, MusicContent
from studio.model.kinds import Emotion, LightRole, TrackKind
from studio.model.project import Clip, EmotionKey
from studio.ui.director_plot import DirectorPlot, DirectorSamples, sample_director
from studio.ui.director_rules import RulesEditor
from studio.ui.session import Session


class DirectorPanel(QWidget):
    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.samples: DirectorSamples | None = None
        self.problem = ""
        self.direct_button = QPushButton("&Direct", self)
        self.direct_button.setToolTip(
            "Regenerate the camera, light and music tracks from the rules (one undo step)"
        )
        self.pin_button = QPushButton("&Pin shot", self)
        self.pin_button.setToolTip("Keep the shot at the playhead when directing again")
        self.now = QLabel(self)
        self.now.setObjectName("directorNow")
        self.now.setWordWrap(True)
        self.now.setToolTip("The shot, light and music at the playhead, and the rule behind them")
        self.points = QTreeWidget(self)
        self.points.setObjectName("directorPoints")
        self.points.setHeaderLabels(["Point of interest", "Priority", "Strongest emotion"])
        self.points.setToolTip("What competes for the camera at the playhead (highest first)")
        self.points.setRootIsDecorated(False)
        self.plot = DirectorPlot(self)
        self.rules_editor = RulesEditor(session, self)
        self.rules = self.rules_editor.tree
        self.tabs = QTabWidget(self)
        self.tabs.setObjectName("directorTabs")
        self.tabs.setToolTip("Ctrl+Tab moves between the tabs")
        self.tabs.addTab(self.points, "Poi&nts")
        self.tabs.addTab(self.plot, "&Over time")
        self.tabs.addTab(self.rules_editor, "R&ules")
        self.tabs.setTabToolTip(0, "The points of interest at the playhead")
        self.tabs.setTabToolTip(1, "Priorities and emotions over the whole project")
        self.tabs.setTabToolTip(2, "The director's rules: edit them for this project")
        self._make_feel_row()
        buttons = QHBoxLayout()
        buttons.addWidget(self.direct_button)
        buttons.addWidget(self.pin_button)
        feel = QHBoxLayout()
        for w in (
            self.feel_who,
            self.feel_what,
            self.feel_how,
            self.feel_button,
            self.unfeel_button,
        ):
            feel.addWidget(w)
        layout = QVBoxLayout(self)
        layout.addLayout(buttons)
        layout.addWidget(self.now)
        layout.addWidget(self.tabs, 1)
        layout.addLayout(feel)
        # The tab bar before the page it shows, then the emotion row (creation order differs).
        chain = [self.direct_button, self.pin_button, self.tabs, self.points, self.rules]
        chain += [*self.rules_editor.buttons, self.feel_who, self.feel_what, self.feel_how]
        chain += [self.feel_button, self.unfeel_button]
        for first, second in itertools.pairwise(chain):
            QWidget.setTabOrder(first, second)
        self.direct_button.clicked.connect(self.direct)
        self.pin_button.clicked.connect(self.pin_at_playhead)
        self.plot.playheadMoved.connect(session.set_playhead)
        session.playhead_changed.connect(self._on_playhead)
        session.changed.connect(lambda _c: self.recompute())
        session.reset.connect(self.recompute)
        self.recompute()

    def _make_feel_row(self) -> None:
        self.feel_who = QComboBox(self)
        self.feel_who.setToolTip("Whose emotion to key or remove")
        self.feel_what = QComboBox(self)
        self.feel_what.addItems([e.value for e in Emotion])
        self.feel_what.setToolTip("What the character feels (shown on the face or not)")
        self.feel_how = QDoubleSpinBox(self)
        self.feel_how.setRange(0.0, 1.0)
        self.feel_how.setSingleStep(0.1)
        self.feel_how.setValue(0.8)
        self.feel_how.setToolTip("How strongly, 0 to 1")
        self.feel_button = QPushButton("Key e&motion", self)
        self.feel_button.setToolTip("Key this emotion at the playhead (undoable)")
        self.unfeel_button = QPushButton("Re&move key", self)
        self.unfeel_button.setToolTip(
            "Remove the character's key of this emotion at the playhead (undoable)"
        )
        self.feel_button.clicked.connect(self.key_emotion)
        self.unfeel_button.clicked.connect(self.remove_emotion_key)
        self.feel_who.currentIndexChanged.connect(lambda _i: self._enable_keys())
        self.feel_what.currentIndexChanged.connect(lambda _i: self._enable_keys())

    # -- what the director sees ------------------------------------------------------------
    def recompute(self) -> None:
        """Sample the points of interest and emotions again (after a change)."""
        self._fill_cast()
        try:
            self.samples, self.problem = (
                sample_director(self.session.project, self.session.schedule),
                "",
            )
        except Exception as e:  # a panel shows what it can; the reason is in the tooltips
            self.samples, self.problem = None, str(e)
        self.plot.show_samples(self.samples)
        self.plot.setToolTip(
            f"Cannot sample the director's view: {self.problem}" if self.problem else ""
        )
        self.plot.set_playhead(self.session.playhead_s)
        self.show_now()

    def _on_playhead(self, t_s: float) -> None:
        self.plot.set_playhead(t_s)
        self.show_now()

    def _fill_cast(self) -> None:
        ids = [c.id for c in self.session.project.characters]
        if [self.feel_who.itemText(i) for i in range(self.feel_who.count())] != ids:
            self.feel_who.clear()
            self.feel_who.addItems(ids)
        self.feel_button.setEnabled(bool(ids))

    def show_points(self) -> None:
        """The points of interest at the playhead, highest priority first."""
        from studio.director.emotion import EMOTIONS
        from studio.director.poi import sample_points

        self.points.clear()
        project, schedule, samples = self.session.project, self.session.schedule, self.samples
        self.points.setToolTip(
            f"Cannot list the points of interest: {self.problem}"
            if self.problem
            else "What competes for the camera at the playhead (highest first)"
        )
        if samples is None or not project.characters:
            return
        t = np.array([self.session.playhead_s])
        sampled = sample_points(project, schedule, samples.timeline, samples.rules, t)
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

    def clips_at(self, kind: TrackKind) -> list[Clip]:
        """The track's clips playing at the playhead."""
        schedule, t = self.session.schedule, self.session.playhead_s
        playing = []
        for clip in self.session.project.track(kind.value).clips:
            r = schedule.clip_ranges.get(clip.id)
            if r is not None and r.start_s <= t < r.end_s:
                playing.append(clip)
        return playing

    def clip_at(self, kind: TrackKind) -> Clip | None:
        playing = self.clips_at(kind)
        return playing[0] if playing else None

    def now_text(self) -> str:
        """The camera, light and music at the playhead, and why (the rule each clip keeps)."""
        shot, music = self.clip_at(TrackKind.CAMERA), self.clip_at(TrackKind.MUSIC)
        lines = ["camera: none", "light: none", "music: none"]
        if shot is not None and isinstance(shot.content, CameraShotContent):
            c = shot.content
            pinned = " (pinned)" if c.pinned else ""
            lines[0] = f"camera: {c.name}{pinned}" + (f" — {c.rule}" if c.rule else "")
        lights = {
            clip.content.role: clip.content
            for clip in self.clips_at(TrackKind.LIGHT)
            if isinstance(clip.content, LightContent)
        }
        if lights:
            parts = [
                f"{role.value} {' '.join(f'{x:.2f}' for x in light.color)} × {light.intensity:.2f}"
                for role in LightRole
                if (light := lights.get(role)) is not None
            ]
            lines[1] = "light: " + ", ".join(parts)
        if music is not None and isinstance(music.content, MusicContent):
            m = music.content
            lines[2] = f"music: {m.piece} — {m.valence.value} mood, {m.tempo_bpm:g} bpm"
        return "\n".join(lines)

    def show_now(self) -> None:
        self.now.setText(self.now_text())
        self.show_points()
        shot = self.clip_at(TrackKind.CAMERA)
        self.pin_button.setEnabled(shot is not None and not getattr(shot.content, "pinned", True))
        self._enable_keys()

    # -- edits -------------------------------------------------------------------------------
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

    def emotion_key_at_playhead(self) -> int | None:
        """The index on the chosen character's expression track of its key of the chosen
        emotion at the playhead (within half a frame), or None."""
        who, project = self.feel_who.currentText(), self.session.project
        track_id = f"{who}/expression"
        if not who or track_id not in {t.id for t in project.tracks}:
            return None
        emotion = Emotion(self.feel_what.currentText())
        near = max(TIME_TOLERANCE_S, 0.5 / max(project.settings.frame_rate, 1.0))
        best: tuple[float, int] | None = None
        for i, key in enumerate(project.track(track_id).keys):
            time = self.session.schedule.key_times.get((track_id, i))
            if isinstance(key, EmotionKey) and key.emotion is emotion and time is not None:
                off = abs(time - self.session.playhead_s)
                if off <= near and (best is None or off < best[0]):
                    best = (off, i)
        return best[1] if best is not None else None

    def remove_emotion_key(self) -> bool:
        """Remove the chosen character's key of the chosen emotion at the playhead."""
        index = self.emotion_key_at_playhead()
        if index is None:
            who, what = self.feel_who.currentText(), self.feel_what.currentText()
            self.session.refused.emit(f"{who or 'Nobody'} has no {what} key at the playhead")
            return False
        return self.session.push(RemoveKey(f"{self.feel_who.currentText()}/expression", index))

    def _enable_keys(self) -> None:
        self.unfeel_button.setEnabled(self.emotion_key_at_playhead() is not None)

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
