"""Exporting a saved project into the formats of `EXPORTERS` (VRML97 world, X3D, BML, a MOHO
lip-sync switch file, a web page that plays the scene), all from one load, written all or nothing, with the warnings a user
should read.

`studio export` prints what this returns; the studio window runs it off the GUI thread and
shows it. Nothing is written when the caller cancels before the end.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from studio.core.atomic import atomic_write_bytes
from studio.core.errors import UsageError
from studio.engine.registration import find_conflicts
from studio.formats import eml
from studio.formats.eml.reader import LoadResult
from studio.formats.write.bml import BML_TARGETS
from studio.model.schedule import Schedule
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.speech.project_speech import ProjectSpeech

if TYPE_CHECKING:
    from studio.formats.world.records import World

__all__ = [
    "BML_TARGETS",
    "EXPORTERS",
    "ExportCancelled",
    "ExportReport",
    "ExportRequest",
    "ExportSources",
    "Exporter",
    "export_project",
    "exporter",
]


@dataclass(frozen=True)
class ExportRequest:
    """Where each format goes (None: not wanted); at least one must be wanted. There is one
    path field per row of `EXPORTERS`, named as the row."""

    vrml: Path | None = None
    x3d: Path | None = None
    bml: Path | None = None
    bml_target: str = BML_TARGETS[0]
    dat: Path | None = None
    rhubarb: Path | None = None
    html: Path | None = None
    character: str | None = None
    """Whose speech the .dat switch file and the Rhubarb file hold (None: the first speaker)."""
    fps: float = 30.0

    def path(self, name: str) -> Path | None:
        """Where the format `name` (a row of EXPORTERS) goes, None where it is not wanted."""
        value = getattr(self, exporter(name).name)
        return value if isinstance(value, Path) else None

    def with_paths(self, paths: Mapping[str, Path | None]) -> ExportRequest:
        """This request with the paths of the formats named in `paths` replaced."""
        changes: dict[str, Any] = {exporter(n).name: p for n, p in paths.items()}
        return dataclasses.replace(self, **changes)

    def targets(self) -> list[Path]:
        """The files wanted, in the order of EXPORTERS."""
        return [p for e in EXPORTERS if (p := self.path(e.name)) is not None]


@dataclass
class ExportReport:
    written: list[tuple[Path, int]] = field(default_factory=list)
    """Each file written and its size in bytes, in the order of the request."""
    warnings: list[str] = field(default_factory=list)
    """`FILE: warning` lines, as `studio export` prints them."""


class ExportCancelled(Exception):
    """The caller cancelled the export; nothing was written."""


@dataclass
class ExportSources:
    """What every writer writes from, loaded once: the project, its speech and schedule, and
    the sampled world, built by the first writer that asks for it."""

    source: Path
    request: ExportRequest
    result: LoadResult
    speech: ProjectSpeech
    schedule: Schedule
    warn: Callable[[str], None]
    _world: World | None = None
    world_folder: Path | None = None
    """The folder the world's sound urls are relative to, once it is sampled."""
    beside: list[tuple[Path, bytes]] = field(default_factory=list)
    """Files a writer ships beside its own (the VRML97 world's PROTO file, the web page's
    scripts and audio), written with the rest, all or nothing."""

    def world(self, out: Path) -> World:
        """The world sampled at the request's frame rate; its sound urls are relative to `out`
        (the first world file asked for: the VRML97 one when both are wanted)."""
        if self._world is None:
            from studio.formats.world import build_world

            ev = evaluator_for(self.result, self.schedule)
            self._world = build_world(ev, self.source, out, self.request.fps)
            self.world_folder = out.parent
            for message in self._world.warnings:
                self.warn(message)
        return self._world


def _vrml(sources: ExportSources, out: Path) -> bytes:
    from studio.formats.write.vrml97 import vrml_bytes
    from studio.formats.write.vrml97.protos import PROTO_FILE, PROTO_LIBRARY

    sources.beside.append((out.parent / PROTO_FILE, PROTO_LIBRARY.encode("utf-8")))
    return vrml_bytes(sources.world(out))


def _x3d(sources: ExportSources, out: Path) -> bytes:
    from studio.formats.write.x3d import x3d_bytes

    return x3d_bytes(sources.world(out))


def _bml(sources: ExportSources, out: Path) -> bytes:
    from studio.formats.write.bml import bml_document

    doc = bml_document(sources.result.project, sources.schedule, sources.request.bml_target)
    for message in doc.warnings:
        sources.warn(message)
    return doc.data


def _dat(sources: ExportSources, out: Path) -> bytes:
    from studio.formats.write.moho import moho_switch_bytes

    s = sources
    return moho_switch_bytes(s.result.project, s.speech, s.schedule, s.request.character)


def _rhubarb(sources: ExportSources, out: Path) -> bytes:
    from studio.formats.lipsync.place import rhubarb_export

    s = sources
    as_json = out.suffix.lower() == ".json"
    return rhubarb_export(s.result.project, s.speech, s.schedule, s.request.character, as_json)


def _html(sources: ExportSources, out: Path) -> bytes:
    from studio.formats.write.html import web_page

    world = sources.world(out)
    assert sources.world_folder is not None
    page = web_page(world, sources.world_folder, out)
    sources.beside += page.beside
    return page.html


@dataclass(frozen=True)
class Exporter:
    """One export format: `studio export --NAME OUT`, a box of File ▸ Export, a line of
    docs/exports.md."""

    name: str
    """The ExportRequest field, the CLI flag (`--vrml`) and the dialog's key."""
    suffix: str
    label: str
    tip: str
    write: Callable[[ExportSources, Path], bytes]

    @property
    def title(self) -> str:
        """How menus and help name it: `VRML97 world (.wrl)`."""
        return f"{self.label} ({self.suffix})"


EXPORTERS: tuple[Exporter, ...] = (
    Exporter("vrml", ".wrl", "VRML97 world", "The animated world, for any VRML97 viewer", _vrml),
    Exporter("x3d", ".x3d", "X3D world", "The same world as X3D XML (H-Anim 2.0 names)", _x3d),
    Exporter("bml", ".bml", "BML", "The behaviours as BML 1.0, for another realiser", _bml),
    Exporter(
        "dat", ".dat", "MOHO lip-sync", "One speaker's mouth shapes per frame (Papagayo)", _dat
    ),
    Exporter(
        "rhubarb",
        ".tsv",
        "Rhubarb lip-sync",
        "One speaker's mouth shapes as Rhubarb's TSV (JSON when the name ends in .json)",
        _rhubarb,
    ),
    Exporter(
        "html", ".html", "Web page", "A page that plays the scene in a browser, offline", _html
    ),
    # A new format is one more row here and its path field on ExportRequest.
)
"""Every export format, in the order the files are written, listed and offered."""


def exporter(name: str) -> Exporter:
    """The row of EXPORTERS named `name` (ValueError for an unknown one)."""
    for e in EXPORTERS:
        if e.name == name:
            return e
    raise ValueError(
        f"unknown export format '{name}' (one of {', '.join(e.name for e in EXPORTERS)})"
    )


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


def _check_request(request: ExportRequest) -> None:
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


def export_project(
    source: Path | str,
    request: ExportRequest,
    cancelled: Callable[[], bool] = lambda: False,
) -> ExportReport:
    """Export the project in `source` as `request` asks (raises InputError/UsageError on bad
    input, ExportCancelled when `cancelled()` turns true before anything is written)."""
    _check_request(request)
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
    sources = ExportSources(Path(source), request, result, speech, schedule, warn)
    outputs: list[tuple[Path, bytes]] = []
    for e in EXPORTERS:
        out = request.path(e.name)
        if out is not None:
            outputs.append((out, e.write(sources, out)))
            check()
    for path, data in outputs:
        _write(path, data)
        report.written.append((path, len(data)))
    for path, data in dict(sources.beside).items():
        path.parent.mkdir(exist_ok=True)  # a page's NAME.files/ folder
        _write(path, data)
        report.written.append((path, len(data)))
    return report
