"""Edits of the timeline's markers: add one (M in the window; named M1, M2, ... unless a name is
given), rename, move and remove one. Markers are kept in time order, so "the next marker" is
the next in the list.
"""

from __future__ import annotations

import bisect
import dataclasses

from studio.core.ids import next_id
from studio.edit.base import Change, Command, change, check_finite, check_text
from studio.model.project import Marker, Project

MARKER_ID_PREFIX = "mk"
MARKER_NAME_PREFIX = "M"


def default_marker_name(project: Project) -> str:
    """The first of M1, M2, ... that no marker is called."""
    return next_id(MARKER_NAME_PREFIX, {m.name for m in project.markers})


def _place(project: Project, marker: Marker) -> int:
    """Where `marker` goes to keep the list in time order (after markers at the same time)."""
    return bisect.bisect_right([m.time_s for m in project.markers], marker.time_s)


def _index(project: Project, marker_id: str) -> int:
    for i, m in enumerate(project.markers):
        if m.id == marker_id:
            return i
    raise KeyError(f"there is no marker {marker_id}")


def _check_time(time_s: float) -> float:
    t = check_finite(time_s, "a marker's time")
    if t < 0:
        raise ValueError(f"a marker cannot stand before 0 s ({t:g} s)")
    return t


def _marker_change(marker_id: str) -> Change:
    return change([marker_id])


class AddMarker(Command):
    """A marker at `time_s` seconds; `name` None: the next free M1, M2, ..."""

    def __init__(self, time_s: float, name: str | None = None) -> None:
        self.time_s, self.name = time_s, name
        self.marker: Marker | None = None  # what do() added
        self._at = 0

    @property
    def label(self) -> str:
        name = self.marker.name if self.marker is not None else (self.name or "a marker")
        return f"Add marker {name} at {self.time_s:.2f} s"

    def do(self, project: Project) -> Change:
        t = _check_time(self.time_s)
        name = default_marker_name(project) if self.name is None else self.name
        check_text(name, "a marker's name")
        ident = next_id(MARKER_ID_PREFIX, {m.id for m in project.markers})
        self.marker = Marker(ident, t, name.strip())
        self._at = _place(project, self.marker)
        project.markers.insert(self._at, self.marker)
        return _marker_change(ident)

    def undo(self, project: Project) -> Change:
        assert self.marker is not None, "undo before do"
        del project.markers[self._at]
        return _marker_change(self.marker.id)


class RemoveMarker(Command):
    def __init__(self, marker_id: str) -> None:
        self.marker_id = marker_id
        self._removed: tuple[int, Marker] | None = None

    @property
    def label(self) -> str:
        name = self._removed[1].name if self._removed else self.marker_id
        return f"Remove marker {name}"

    def do(self, project: Project) -> Change:
        at = _index(project, self.marker_id)
        self._removed = (at, project.markers.pop(at))
        return _marker_change(self.marker_id)

    def undo(self, project: Project) -> Change:
        assert self._removed is not None, "undo before do"
        project.markers.insert(*self._removed)
        return _marker_change(self.marker_id)


class _ReplaceMarker(Command):
    """Replaces one marker by an edited copy, keeping the list in time order."""

    def __init__(self, marker_id: str) -> None:
        self.marker_id = marker_id
        self._old: tuple[int, Marker] | None = None
        self._new_at = 0

    def edited(self, marker: Marker) -> Marker:
        raise NotImplementedError

    def do(self, project: Project) -> Change:
        at = _index(project, self.marker_id)
        old = project.markers[at]
        new = self.edited(old)
        self._old = (at, old)
        del project.markers[at]
        self._new_at = _place(project, new)
        project.markers.insert(self._new_at, new)
        return _marker_change(self.marker_id)

    def undo(self, project: Project) -> Change:
        assert self._old is not None, "undo before do"
        del project.markers[self._new_at]
        project.markers.insert(*self._old)
        return _marker_change(self.marker_id)


class RenameMarker(_ReplaceMarker):
    def __init__(self, marker_id: str, name: str) -> None:
        super().__init__(marker_id)
        self.name = name

    @property
    def label(self) -> str:
        was = f"{self._old[1].name} " if self._old else ""
        return f"Rename marker {was}to {self.name.strip()}"

    def edited(self, marker: Marker) -> Marker:
        return dataclasses.replace(marker, name=check_text(self.name, "a marker's name").strip())


class MoveMarker(_ReplaceMarker):
    def __init__(self, marker_id: str, time_s: float) -> None:
        super().__init__(marker_id)
        self.time_s = time_s

    @property
    def label(self) -> str:
        name = self._old[1].name if self._old else self.marker_id
        return f"Move marker {name} to {self.time_s:.2f} s"

    def edited(self, marker: Marker) -> Marker:
        return dataclasses.replace(marker, time_s=_check_time(self.time_s))


def marker_after(project: Project, t_s: float, eps_s: float = 1e-6) -> Marker | None:
    """The first marker later than `t_s` (by more than `eps_s`), or None."""
    return next((m for m in project.markers if m.time_s > t_s + eps_s), None)


def marker_before(project: Project, t_s: float, eps_s: float = 1e-6) -> Marker | None:
    """The last marker earlier than `t_s` (by more than `eps_s`), or None."""
    return next((m for m in reversed(project.markers) if m.time_s < t_s - eps_s), None)
