"""File ▸ Export: which formats (VRML97 world, X3D, BML for another character engine, a MOHO
lip-sync switch file), where, at what frame rate; the choices are kept between runs.

A path the files cannot be written to (empty, `/`, a folder, a file in a folder that does not
exist) is said in the dialog and Export stays off; nothing is written. None of these formats
takes a time range (each writes the whole project), so the in/out range (I, O) is not offered
here: it bounds playback only.
"""

from __future__ import annotations

import os
from pathlib import Path

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)

from studio.model.project import Project
from studio.pipeline.exports import BML_TARGETS, EXPORTERS, ExportRequest

FORMATS = {e.name: (e.title, e.suffix, e.tip) for e in EXPORTERS}
"""Each export format's title, suffix and tip, by name, from the exporters' table."""


def path_problem(base: Path | None, suffixes: list[str]) -> str:
    """Why files `base` + each of `suffixes` cannot be written ("" when they can be)."""
    if base is None:
        return "Type where the files go: a folder and a name, such as ~/scene"
    if not base.name or base.name in (".", "..") or base.is_dir():
        return f"{base} is a folder: add a name for the files, such as {base / 'scene'}"
    folder = base.parent
    if not folder.is_dir():
        return f"The folder {folder} does not exist"
    if not os.access(folder, os.W_OK):
        return f"The folder {folder} cannot be written to"
    for suffix in suffixes:
        target = base.with_name(base.name + suffix)
        if target.is_dir():
            return f"{target} is a folder; choose another name"
    return ""


class ExportDialog(QDialog):
    """Asks where and in which formats to export; `request()` is the answer."""

    def __init__(
        self,
        project: Project,
        base: Path,
        stored: QSettings,
        only: str | None = None,
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(parent)
        self.setWindowTitle("Export")
        self.setObjectName("exportDialog")
        self.stored = stored
        self.base = QLineEdit(str(base.with_suffix("")), self)
        self.base.setToolTip("The files' path without extension; each format adds its own")
        browse = QPushButton("&Browse…", self)
        browse.setToolTip("Choose the folder and name")
        browse.clicked.connect(self._browse)
        where = QHBoxLayout()
        where.addWidget(self.base, 1)
        where.addWidget(browse)
        kept: object = stored.value("export/formats", ["vrml", "x3d"])
        chosen = {str(k) for k in kept} if isinstance(kept, list) else {str(kept)}
        if only is not None:
            chosen = {only}
        self.boxes: dict[str, QCheckBox] = {}
        for key, (text, _suffix, tip) in FORMATS.items():
            box = QCheckBox(text, self)
            box.setObjectName(f"export_{key}")
            box.setToolTip(tip)
            box.setChecked(key in chosen)
            box.toggled.connect(self._update)
            self.boxes[key] = box
        self.bml_target = QComboBox(self)
        self.bml_target.addItems(list(BML_TARGETS))
        self.bml_target.setCurrentText(str(stored.value("export/bml_target", "generic")))
        self.bml_target.setToolTip("Which realiser the BML is for; what it cannot play is listed")
        self.speaker = QComboBox(self)
        for c in project.characters:
            self.speaker.addItem(c.name or c.id, c.id)
        self.speaker.setToolTip("Whose speech the lip-sync file holds")
        self.fps = QSpinBox(self)
        self.fps.setRange(1, 240)
        self.fps.setValue(round(project.settings.frame_rate or 30))
        self.fps.setSuffix(" fps")
        self.fps.setToolTip("Samples per second of the exported animation")
        self.what = QLabel(self)
        self.what.setObjectName("exportFiles")
        self.what.setWordWrap(True)
        form = QFormLayout()
        form.addRow("Files", where)
        options: dict[str, QWidget] = {"bml": self.bml_target, "dat": self.speaker}
        for key, box in self.boxes.items():
            if key in options:
                form.addRow(box, options[key])
            else:
                form.addRow(box)
        form.addRow("Frame rate", self.fps)
        self.buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel, self
        )
        ok = self.buttons.button(QDialogButtonBox.StandardButton.Ok)
        ok.setText("&Export")
        ok.setToolTip("Write the files (in the background; Cancel in the status bar stops it)")
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.base.textChanged.connect(self._update)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(self.what)
        layout.addWidget(self.buttons)
        self._update()

    def chosen(self) -> list[str]:
        return [k for k, box in self.boxes.items() if box.isChecked()]

    def _update(self) -> None:
        self.bml_target.setEnabled(self.boxes["bml"].isChecked())
        has_speaker = self.speaker.count() > 0
        self.boxes["dat"].setEnabled(has_speaker)
        if not has_speaker:
            self.boxes["dat"].setChecked(False)
        self.speaker.setEnabled(self.boxes["dat"].isChecked())
        request = self.request()
        ok = self.buttons.button(QDialogButtonBox.StandardButton.Ok)
        problem = self.problem()
        ok.setEnabled(bool(request.targets()) and not problem)
        self.what.setProperty("problem", bool(problem))
        self.what.setText(
            problem or "\n".join(str(p) for p in request.targets()) or "Choose a format"
        )

    def _browse(self) -> None:
        name, _ = QFileDialog.getSaveFileName(self, "Export to", self.base.text())
        if name:
            self.base.setText(str(Path(name).with_suffix("")))

    def _base_path(self) -> Path | None:
        text = self.base.text().strip()
        return Path(text).expanduser() if text else None

    def problem(self) -> str:
        """Why the files cannot go where the path says ("" when they can)."""
        return path_problem(self._base_path(), [FORMATS[k][1] for k in self.chosen()])

    def request(self) -> ExportRequest:
        base = self._base_path()
        wanted = [] if base is None or self.problem() else self.chosen()
        paths = {k: base.with_name(base.name + FORMATS[k][1]) for k in wanted if base}
        return ExportRequest(
            bml_target=self.bml_target.currentText(),
            character=self.speaker.currentData() if "dat" in paths else None,
            fps=float(self.fps.value()),
        ).with_paths(paths)

    def accept(self) -> None:
        problem = self.problem()
        if problem:  # Enter in the path field comes here even with Export off
            self.what.setText(problem)
            return
        self.stored.setValue("export/formats", self.chosen())
        self.stored.setValue("export/bml_target", self.bml_target.currentText())
        super().accept()
