"""Viseme and expression sliders for one character, under a heading per group, each with its
value beside it: moving one changes the "current face" the preview shows; Key writes the moved
values at the playhead as one undoable step (SetKey commands in a Macro). When the playhead
moves, the sliders follow the tracks' values.
"""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QComboBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from studio.core.time import TimeExpr
from studio.edit import Command, Macro, SetKey
from studio.engine.face_keys import face_weights
from studio.model.kinds import Expression, TrackKind
from studio.model.project import ExpressionKey, Key, VisemeKey
from studio.ui.session import Session


@dataclass(frozen=True)
class SliderFace:
    """The sliders' face as the preview shows it: whose (the dock's character) and the weights."""

    character_id: str | None
    viseme: dict[str, float]
    expression: dict[str, float]

    def groups(self) -> dict[str, dict[str, float]]:
        return {"viseme": self.viseme, "expression": self.expression}


STEPS = 100
HEADINGS = {"viseme": "Visemes", "expression": "Expressions"}


class FaceSliders(QWidget):
    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.sliders: dict[tuple[str, str], QSlider] = {}  # ("viseme" | "expression", name)
        self.values: dict[tuple[str, str], QLabel] = {}  # the number beside each slider
        self.headings: dict[str, QLabel] = {}  # by group
        self.moved: set[tuple[str, str]] = set()
        self.character = QComboBox(self)
        self.character.setObjectName("faceCharacter")
        self.character.setToolTip("The character whose face the sliders show and key")
        self.key_button = QPushButton("&Key", self)
        self.key_button.setObjectName("faceKey")
        self.key_button.setToolTip("Write the moved sliders' values as keys at the playhead")
        self.key_button.clicked.connect(self.key)
        self.grid = QGridLayout()
        self.grid.setVerticalSpacing(2)
        self.grid.setColumnStretch(1, 1)
        top = QHBoxLayout()
        top.addWidget(self.character, 1)
        top.addWidget(self.key_button)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addLayout(self.grid)
        layout.addStretch(1)
        self.character.currentIndexChanged.connect(lambda _i: self.follow())
        session.reset.connect(self.rebuild)
        session.changed.connect(self._on_changed)
        session.playhead_changed.connect(lambda _t: self.follow())
        self.rebuild()

    @property
    def character_id(self) -> str | None:
        data = self.character.currentData()
        return str(data) if data else None

    def rebuild(self) -> None:
        """One slider per viseme of the project's set and per expression."""
        project = self.session.project
        self.character.blockSignals(True)
        self.character.clear()
        for c in project.characters:
            self.character.addItem(c.name, c.id)
        self.character.blockSignals(False)
        while (item := self.grid.takeAt(0)) is not None:
            if (widget := item.widget()) is not None:
                widget.hide()  # at once: deleteLater waits for the event loop
                widget.deleteLater()
        self.sliders, self.values, self.headings = {}, {}, {}
        groups = {
            "viseme": list(project.settings.viseme_set.visemes),
            "expression": [e.value for e in Expression],
        }
        for group, names in groups.items():
            heading = QLabel(f"<b>{HEADINGS[group]}</b>", self)
            heading.setObjectName(f"heading:{group}")
            self.headings[group] = heading
            self.grid.addWidget(heading, self.grid.rowCount(), 0, 1, 3)
            for name in names:
                self._add_row(group, name)
        enabled = bool(project.characters)
        self.key_button.setEnabled(enabled)
        self.follow()

    def _add_row(self, group: str, name: str) -> None:
        key, row = (group, name), self.grid.rowCount()
        slider = QSlider(Qt.Orientation.Horizontal, self)
        slider.setObjectName(f"{group}:{name}")
        slider.setRange(0, STEPS)
        slider.setToolTip(f"The {group} {name}'s weight (0 to 1)")
        slider.valueChanged.connect(lambda _v, k=key: self._on_slider(k))
        value = QLabel(self)
        value.setObjectName(f"{group}:{name}:value")
        value.setMinimumWidth(self.fontMetrics().horizontalAdvance("0.00") + 4)
        value.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.sliders[key], self.values[key] = slider, value
        self.grid.addWidget(QLabel(name, self), row, 0)
        self.grid.addWidget(slider, row, 1)
        self.grid.addWidget(value, row, 2)
        self._show_value(key)

    def _show_value(self, key: tuple[str, str]) -> None:
        self.values[key].setText(f"{self.sliders[key].value() / STEPS:.2f}")

    def _on_changed(self, _change: object) -> None:
        if self.character.count() != len(self.session.project.characters):
            self.rebuild()
        else:
            self.follow()

    def _on_slider(self, key: tuple[str, str]) -> None:
        self.moved.add(key)
        self._show_value(key)
        self.session.face_changed.emit(self.shown_face())

    def shown_face(self) -> SliderFace:
        """What the sliders show, and whose face it is (what `face_changed` carries)."""
        face = self.current_face()
        return SliderFace(self.character_id, face["viseme"], face["expression"])

    def current_face(self) -> dict[str, dict[str, float]]:
        out: dict[str, dict[str, float]] = {"viseme": {}, "expression": {}}
        for (group, name), slider in self.sliders.items():
            out[group][name] = slider.value() / STEPS
        return out

    def set_value(self, group: str, name: str, weight: float) -> None:
        """As if the user moved the slider to `weight`."""
        self.sliders[(group, name)].setValue(round(weight * STEPS))

    def follow(self) -> None:
        """Show the tracks' values at the playhead (without counting as moves)."""
        cid = self.character_id
        weights: dict[str, dict[str, float]] = {"viseme": {}, "expression": {}}
        if cid is not None:
            weights = face_weights(
                self.session.project, self.session.schedule, cid, self.session.playhead_s
            )
        for (group, name), slider in self.sliders.items():
            slider.blockSignals(True)
            slider.setValue(round(weights[group].get(name, 0.0) * STEPS))
            slider.blockSignals(False)
            self._show_value((group, name))
        self.moved.clear()
        self.session.face_changed.emit(self.shown_face())

    def key_commands(self) -> list[Command]:
        cid = self.character_id
        if cid is None:
            return []
        schedule = self.session.schedule
        time = TimeExpr.at(round(schedule.to_document_time(self.session.playhead_s), 6))
        commands: list[Command] = []
        for group, name in sorted(self.moved or self.sliders.keys()):
            weight = self.sliders[(group, name)].value() / STEPS
            if not self.moved and weight == 0:
                continue
            key: Key
            if group == "viseme":
                key, track = VisemeKey(time, name, weight), f"{cid}/{TrackKind.VISEME.value}"
            else:
                key = ExpressionKey(time, Expression(name), weight)
                track = f"{cid}/{TrackKind.EXPRESSION.value}"
            commands.append(SetKey(track, key))
        return commands

    def key(self) -> bool:
        """Key the moved sliders (or, if none moved, every non-zero one): one undo step."""
        commands = self.key_commands()
        if not commands:
            self.session.refused.emit("Move a slider first: there is nothing to key")
            return False
        t = self.session.playhead_s
        return self.session.push(Macro(f"Key face at {t:.2f} s", commands))
