"""Exporting a saved project: the VRML97 world, X3D, BML and a MOHO lip-sync switch file, all
from one load, written all or nothing, with the warnings a user should read.

`studio export` prints what this returns; the studio window runs it off the GUI thread and
shows it. Nothing is written when the caller cancels before the end.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from studio.core.atomic import atomic_write_bytes
from studio.core.errors import UsageError
from studio.engine.registration import find_conflicts
from studio.formats import eml
from studio.formats.spoken import evaluator_for, load_spoken

BML_TARGETS = ("generic", "smartbody", "greta")


@dataclass(frozen=True)
class ExportRequest:
    """Where each format goes (None: not wanted); at least one must be wanted."""

    vrml: Path | None = None
    x3d: Path | None = None
    bml: Path | None = None
    bml_target: str = "generic"
    dat: Path | None = None
    character: str | None = None
    """Whose speech the .dat switch file holds (None: the first character)."""
    fps: float = 30.0

    def targets(self) -> list[Path]:
        return [p for p in (self.vrml, self.x3d, self.bml, self.dat) if p is not None]


@dataclass
class ExportReport:
    written: list[tuple[Path, int]] = field(default_factory=list)
    """Each file written and its size in bytes, in the order of the request."""
    warnings: list[str] = field(default_factory=list)
    """`FILE: warning` lines, as `studio export` prints them."""


class ExportCancelled(Exception):
    """The caller cancelled the export; nothing was written."""


def _check_folder(path: Path) -> None:
    if not path.parent.is_dir():
        raise UsageError(f"cannot write {path}: the folder {path.parent} does not exist")


def _write(path: Path, data: bytes) -> None:
    """Each file all or nothing: an unwritable path is bad input, nothing half-written stays."""
    _check_folder(path)
    try:
        atomic_write_bytes(path, data, keep_backup=False)
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror or e}") from None


def export_project(
    source: Path | str,
    request: ExportRequest,
    cancelled: Callable[[], bool] = lambda: False,
) -> ExportReport:
    """Export the project in `source` as `request` asks (raises InputError/UsageError on bad
    input, ExportCancelled when `cancelled()` turns true before anything is written)."""
    if request.fps <= 0:
        raise UsageError(f"the frame rate must be positive, not {request.fps}")
    if not request.targets():
        raise UsageError("choose at least one format to export")
    if request.bml is not None and request.bml_target not in BML_TARGETS:
        raise UsageError(
            f"unknown BML target {request.bml_target!r} (one of {', '.join(BML_TARGETS)})"
        )
    for target in request.targets():
        _check_folder(target)  # before the work, and so before any file is written
    name = str(source)
    report = ExportReport()

    def warn(message: str) -> None:
        report.warnings.append(f"{name}: warning: {message}")

    def check() -> None:
        if cancelled():
            raise ExportCancelled(f"export of {name} cancelled; nothing was written")

    result, speech, schedule = load_spoken(source)
    report.warnings += [w.format() for w in eml.warnings_of(result)]
    for message in speech.warnings:
        warn(message)
    cast = {c.id for c in result.project.characters}
    if request.dat is not None and request.character is not None and request.character not in cast:
        raise UsageError(f"{name}: there is no character '{request.character}'")
    for c in find_conflicts(result.project, result.library, schedule):
        warn(
            f"clips {c.a} and {c.b} both drive {', '.join(c.joints)} of {c.character};"
            " exported as the engine merges them (the higher registration value, then the later"
            " clip, wins)"
        )
    check()
    outputs: list[tuple[Path, bytes]] = []
    if request.vrml is not None or request.x3d is not None:
        from studio.formats.vrml_export import build_world
        from studio.formats.vrml_writer import write_vrml

        where = request.vrml or request.x3d
        assert where is not None
        world = build_world(evaluator_for(result, schedule), Path(source), where, request.fps)
        for message in world.warnings:
            warn(message)
        check()
        if request.vrml is not None:
            outputs.append((request.vrml, write_vrml(world)))
        if request.x3d is not None:
            from studio.formats.x3d_export import write_x3d

            check()
            outputs.append((request.x3d, write_x3d(world)))
    if request.bml is not None:
        from studio.formats.bml_export import bml_document

        doc = bml_document(result.project, schedule, target=request.bml_target)
        for message in doc.warnings:
            warn(message)
        outputs.append((request.bml, doc.data))
    if request.dat is not None:
        from studio.formats.moho_export import moho_switch

        data = moho_switch(result.project, speech, schedule, request.character)
        outputs.append((request.dat, data))
    check()
    for path, data in outputs:
        _write(path, data)
        report.written.append((path, len(data)))
    return report
