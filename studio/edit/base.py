"""What every edit is: a command with a label, `do()` and `undo()`, each reporting a `Change`;
macros that bundle commands; and the checks commands share so that a failed `do()` changes nothing.
"""

from __future__ import annotations

import math
import re
from abc import ABC, abstractmethod
from collections.abc import Iterable, Sequence, Sized
from dataclasses import dataclass

from studio.core.ids import is_valid_id
from studio.core.time import TIME_ID_PATTERN, TimeExpr
from studio.model.content import SpeechContent
from studio.model.markup import layout
from studio.model.project import Clip, Project

TIME_ID_RE = re.compile(TIME_ID_PATTERN)


@dataclass(frozen=True)
class Change:
    """What an edit touched, so views redraw only that: clip/character/prop ids, track ids,
    whether the cast or timeline structure changed, and whether the head (title, settings) did.
    """

    ids: frozenset[str] = frozenset()
    tracks: frozenset[str] = frozenset()
    structure: bool = False
    head: bool = False

    def __or__(self, other: Change) -> Change:
        return Change(
            self.ids | other.ids,
            self.tracks | other.tracks,
            self.structure or other.structure,
            self.head or other.head,
        )


def merge_changes(changes: Iterable[Change]) -> Change:
    merged = Change()
    for c in changes:
        merged = merged | c
    return merged


def change(ids: Iterable[str] = (), tracks: Iterable[str] = (), structure: bool = False) -> Change:
    return Change(frozenset(ids), frozenset(tracks), structure)


class Command(ABC):
    """One undoable edit. `do()` validates before it mutates, so when it raises the project is
    as it was; `undo()` restores exactly, indices and order included.
    """

    @property
    @abstractmethod
    def label(self) -> str:
        """Human-readable, for the undo stack's menu: "Move clip c1"."""

    @abstractmethod
    def do(self, project: Project) -> Change: ...

    @abstractmethod
    def undo(self, project: Project) -> Change: ...


class Macro(Command):
    """Several commands as one step: done in order, undone in reverse."""

    def __init__(self, label: str, children: Sequence[Command]) -> None:
        self._label = label
        self.children = tuple(children)

    @property
    def label(self) -> str:
        return self._label

    def do(self, project: Project) -> Change:
        done: list[Command] = []
        changes: list[Change] = []
        try:
            for child in self.children:
                changes.append(child.do(project))
                done.append(child)
        except BaseException:
            # All or nothing: a macro that stops half way would leave an edit nobody asked for.
            for child in reversed(done):
                child.undo(project)
            raise
        return merge_changes(changes)

    def undo(self, project: Project) -> Change:
        return merge_changes([child.undo(project) for child in reversed(self.children)])


# -- checks shared by the commands ---------------------------------------------------------


def check_index(items: Sized, index: int, what: str, inserting: bool = False) -> None:
    """KeyError unless `index` is a position in `items` (or, inserting, one past the end)."""
    high = len(items) if inserting else len(items) - 1
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index <= high:
        valid = f"0-{high}" if high >= 0 else f"there is no {what}"
        raise KeyError(f"{what} index {index!r} is out of range ({valid})")


def check_finite(value: object, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{what} must be a finite number, not {value!r}")
    return float(value)


def check_range(value: object, what: str, low: float, high: float, low_open: bool = False) -> None:
    x = check_finite(value, what)
    if x < low or x > high or (low_open and x == low):
        bracket = "(" if low_open else "["
        raise ValueError(f"{what} = {value!r} is out of range {bracket}{low}, {high}]")


def check_new_id(project: Project, ident: str) -> None:
    """Characters, props and clips share one id namespace (EML ids are document-wide)."""
    if not isinstance(ident, str) or not is_valid_id(ident):
        raise ValueError(
            f"{ident!r} is not a valid id (a letter or _, then letters, digits, _ . -)"
        )
    if ident in project.ids():
        raise ValueError(f"id '{ident}' is already in use")


def check_like(old: object, new: object, what: str) -> None:
    """`new` must be of the kind `old` is (an enum member of the same enum, a number for a
    number), because the writer relies on it: an enum's `.value`, a vector's three numbers.
    """
    number = (int, float)
    if old is None or new is None:
        # Optional fields (a speech clip's audio, an action's prop) go between None and a value.
        ok = old is None or isinstance(new, type(None) | str)
    elif isinstance(old, number) and not isinstance(old, bool):
        ok = isinstance(new, number) and not isinstance(new, bool)
    else:
        ok = isinstance(new, type(old))
    if not ok:
        raise ValueError(f"{what} must be a {type(old).__name__}, not {new!r}")


def check_text(value: object, what: str) -> str:
    # Empty texts do not survive a save: the reader falls back to a default for them.
    if not isinstance(value, str) or not value.strip():
        raise ValueError(f"{what} cannot be empty")
    return value


# -- time ids: a saved project must not refer to a time nobody defines ----------------------


def clip_time_names(clip: Clip) -> set[str]:
    """The time ids a clip defines: its `time_id` and the markers in its speech."""
    names = {clip.time_id} if clip.time_id else set()
    if isinstance(clip.content, SpeechContent):
        names.update(m.name for m in layout(clip.content.markup).markers)
    return names


def time_refs(
    project: Project, skip_clips: frozenset[str], skip_tracks: frozenset[str] = frozenset()
) -> set[str]:
    """The time ids that clip starts and key times refer to, outside the skipped clips/tracks."""
    refs = {c.start.ref for _, c in project.clips() if c.id not in skip_clips}
    for track in project.tracks:
        if track.id not in skip_tracks:
            refs.update(k.time.ref for k in track.keys)
    return {r for r in refs if r is not None}


def time_owners(project: Project, skip_clips: frozenset[str] = frozenset()) -> dict[str, Clip]:
    """Each defined time id and the clip that defines it."""
    return {n: c for _, c in project.clips() if c.id not in skip_clips for n in clip_time_names(c)}


def check_time_ref(project: Project, time: object, clip_id: str | None = None) -> None:
    """A time must refer to a defined time id, and not through a chain of references that comes
    back to clip `clip_id` (the schedule could not resolve that cycle).
    """
    if not isinstance(time, TimeExpr):
        raise ValueError(f"a time must be a TimeExpr, not {time!r}")
    check_finite(time.offset_s, "a time's offset")
    owners = time_owners(project)
    ref, seen = time.ref, set()
    while ref is not None and ref not in seen:
        seen.add(ref)
        owner = owners.get(ref)
        if owner is None:
            known = ", ".join(sorted(owners)) or "none defined"
            raise ValueError(f"unknown time id '{ref}' (known: {known})")
        if owner.id == clip_id:
            raise ValueError(f"time '{time}' would depend on clip {clip_id} itself")
        ref = owner.start.ref


def check_unreferenced(
    project: Project,
    names: set[str],
    skip_clips: frozenset[str],
    skip_tracks: frozenset[str] = frozenset(),
) -> None:
    """Removing the definitions of `names` must not leave times elsewhere dangling."""
    dangling = names & time_refs(project, skip_clips, skip_tracks)
    if dangling:
        raise ValueError(f"other times refer to {', '.join(sorted(dangling))}; change them first")


def check_clip_times(project: Project, old: Clip | None, new: Clip) -> None:
    """`new` replaces `old` (or is added): its time id and markers must be new, its start must
    refer to a defined time, and the names `old` defined that `new` drops must be unused.
    """
    if new.time_id is not None and not (
        isinstance(new.time_id, str) and TIME_ID_RE.fullmatch(new.time_id)
    ):
        raise ValueError(f"{new.time_id!r} is not a valid time id (letters, digits, _ .)")
    skip = frozenset({new.id} | ({old.id} if old else set()))
    check_time_ref(project, new.start, new.id)
    clash = clip_time_names(new) & set(time_owners(project, skip))
    if clash:
        raise ValueError(f"time id {', '.join(sorted(clash))} is already defined")
    if old is not None:
        check_unreferenced(project, clip_time_names(old) - clip_time_names(new), skip)
