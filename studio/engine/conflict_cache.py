"""The registration conflicts kept up to date across edits: `ConflictIndex.update` finds the
body clips whose range or animation changed since the last update and works out again only the
conflicts they are in, so releasing a drag on a 10,000-clip timeline does not sweep every
character's clips. Its conflicts equal `find_conflicts`' (registration.py), in the same order;
a change to the clips' order, the library or the registration table is worked out in full.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from studio.core.time import TIME_TOLERANCE_S, TimeRange
from studio.engine.library import MotionLibrary
from studio.engine.registration import Conflict, body_clips, find_conflicts, registration_row
from studio.model.content import AnimationContent
from studio.model.project import Project
from studio.model.schedule import Schedule


@dataclass
class _Cast:
    """One character's body clips (in find_conflicts' order) and what decides their conflicts."""

    character: str
    ids: list[str]
    spans: list[TimeRange | None]
    animations: list[str]
    held: list[frozenset[str] | None]  # None: no range, or an animation the library lacks
    start: np.ndarray = field(default_factory=lambda: np.empty(0))
    end: np.ndarray = field(default_factory=lambda: np.empty(0))
    timed: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=bool))

    def place(self, n: int) -> None:
        span = self.spans[n]
        self.timed[n] = span is not None and self.held[n] is not None
        if span is not None:
            self.start[n], self.end[n] = span.start_s, span.end_s


class ConflictIndex:
    """Each clip's conflicts (`of`), kept up to date by `update`."""

    def __init__(self) -> None:
        self.of: dict[str, list[Conflict]] = {}
        self._casts: dict[str, _Cast] = {}
        self._position: dict[str, tuple[str, int]] = {}
        self._library: MotionLibrary | None = None
        self._registration: dict[str, dict[str, int]] = {}
        self._held: dict[str, frozenset[str] | None] = {}
        self._tracks: dict[str, list[str]] = {}  # track id -> its body clips, as last read

    def update(self, project: Project, library: MotionLibrary, schedule: Schedule) -> set[str]:
        """Bring `of` up to date; the clips whose conflicts may have changed (every clip that
        has or had one, after a full pass)."""
        if library is not self._library or project.registration != self._registration:
            self._library, self._registration = library, _copied(project.registration)
            self._held, self._casts = {}, {}
        casts = {c.id: self._read(project, c.id, schedule) for c in project.characters}
        if casts.keys() != self._casts.keys() or any(
            casts[k].ids != self._casts[k].ids for k in casts
        ):
            return self._rebuild(project, casts, find_conflicts(project, library, schedule))
        changed: set[str] = set()
        for key, new in casts.items():
            old = self._casts[key]
            moved = [
                n
                for n, (a, b, x, y) in enumerate(
                    zip(new.spans, old.spans, new.animations, old.animations, strict=True)
                )
                if (a is not b and a != b) or x != y
            ]
            for n in moved:
                old.spans[n], old.animations[n], old.held[n] = (
                    new.spans[n],
                    new.animations[n],
                    new.held[n],
                )
                old.place(n)
            changed |= self._redo(old, moved)
        self._tracks = {t.id: self._track_clips(project, t.id) for t in project.tracks}
        return changed

    def update_some(
        self,
        project: Project,
        library: MotionLibrary,
        schedule: Schedule,
        retimed: set[str],
        edited: set[str],
        tracks: set[str],
    ) -> set[str]:
        """`update`, told what changed: the clips whose ranges changed (`retimed`), the clips
        an edit reported (`edited`: their animation may differ) and the tracks it reported
        (clips added, removed or moved there). Costs those clips, not the project; a change
        of the tracks' clips, the library or the registration table is worked out in full."""
        if (
            not self._casts
            or library is not self._library
            or project.registration != self._registration
            or any(self._track_clips(project, t) != self._tracks.get(t, []) for t in tracks)
        ):
            return self.update(project, library, schedule)
        moved: dict[str, list[int]] = {}
        for cid in retimed | edited:
            where = self._position.get(cid)
            if where is None:
                continue
            cast, n = self._casts[where[0]], where[1]
            span = schedule.clip_ranges.get(cid)
            animation = cast.animations[n]
            if cid in edited:
                content = project.clip(cid).content
                if isinstance(content, AnimationContent):
                    animation = content.animation
            if span == cast.spans[n] and animation == cast.animations[n]:
                continue
            cast.spans[n], cast.animations[n] = span, animation
            cast.held[n] = self._held_by(animation)
            cast.place(n)
            moved.setdefault(cast.character, []).append(n)
        changed: set[str] = set()
        for character, positions in moved.items():
            changed |= self._redo(self._casts[character], positions)
        return changed

    def conflicts(self) -> list[Conflict]:
        """Every conflict, in find_conflicts' order (characters, then clip pairs in order)."""
        found: list[Conflict] = []
        for cast in self._casts.values():
            pairs = [c for cid in cast.ids for c in self.of.get(cid, ()) if c.a == cid]
            found.extend(sorted(pairs, key=self._order))
        return found

    # -- the work ----------------------------------------------------------------------
    @staticmethod
    def _track_clips(project: Project, track_id: str) -> list[str]:
        track = next((t for t in project.tracks if t.id == track_id), None)
        if track is None or track.character_id is None:
            return []
        return [c.id for c in track.clips if isinstance(c.content, AnimationContent)]

    def _held_by(self, animation: str) -> frozenset[str] | None:
        if animation not in self._held:
            motion = self._library.get(animation) if self._library is not None else None
            row = None
            if motion is not None:
                row = registration_row(motion, self._registration.get(motion.name))
            self._held[animation] = (
                None if row is None else frozenset(j for j, v in row.items() if v == 2)
            )
        return self._held[animation]

    def _read(self, project: Project, character: str, schedule: Schedule) -> _Cast:
        clips = body_clips(project, character)
        ranges = schedule.clip_ranges
        names = [c.content.animation for c in clips if isinstance(c.content, AnimationContent)]
        return _Cast(
            character,
            [c.id for c in clips],
            [ranges.get(c.id) for c in clips],
            names,
            [self._held_by(name) for name in names],
        )

    def _rebuild(
        self, project: Project, casts: dict[str, _Cast], found: list[Conflict]
    ) -> set[str]:
        """Starts again from find_conflicts' sweep (the clips' order or the cast changed)."""
        before = set(self.of)
        self.of, self._casts, self._position = {}, casts, {}
        self._tracks = {t.id: self._track_clips(project, t.id) for t in project.tracks}
        for cast in casts.values():
            count = len(cast.ids)
            cast.start, cast.end = np.zeros(count), np.zeros(count)
            cast.timed = np.zeros(count, dtype=bool)
            for n, cid in enumerate(cast.ids):
                self._position[cid] = (cast.character, n)
                cast.place(n)
        for c in found:  # in pair order: each clip's list comes out sorted
            self.of.setdefault(c.a, []).append(c)
            self.of.setdefault(c.b, []).append(c)
        return before | set(self.of)

    def _redo(self, cast: _Cast, moved: list[int]) -> set[str]:
        """Works out again the conflicts of the clips at positions `moved`."""
        if not moved:
            return set()
        ids, touched = cast.ids, {cast.ids[n] for n in moved}
        changed = set(touched)
        for cid in touched:  # forget what they were in
            for c in self.of.pop(cid, ()):
                other = c.b if c.a == cid else c.a
                if other not in touched:
                    self.of[other] = [x for x in self.of[other] if cid not in (x.a, x.b)]
                    if not self.of[other]:
                        del self.of[other]
                    changed.add(other)
        pairs: set[tuple[int, int]] = set()
        for n in moved:
            if not cast.timed[n]:
                continue
            # TimeRange.overlaps, as find_conflicts' sweep tests it: more than an instant.
            hits = np.flatnonzero(
                cast.timed
                & (cast.start < cast.end[n] - TIME_TOLERANCE_S)
                & (cast.start[n] < cast.end - TIME_TOLERANCE_S)
            )
            pairs.update((min(n, int(m)), max(n, int(m))) for m in hits if m != n)
        added: set[str] = set()
        for first, second in pairs:
            held_a, held_b = cast.held[first], cast.held[second]
            assert held_a is not None and held_b is not None
            shared = held_a & held_b
            if shared:
                c = Conflict(cast.character, ids[first], ids[second], tuple(sorted(shared)))
                for cid in (c.a, c.b):
                    self.of.setdefault(cid, []).append(c)
                    added.add(cid)
        for cid in added:
            self.of[cid].sort(key=self._order)
        return changed | added

    def _order(self, c: Conflict) -> tuple[int, int]:
        return (self._position[c.a][1], self._position[c.b][1])


def _copied(registration: dict[str, dict[str, int]]) -> dict[str, dict[str, int]]:
    return {name: dict(row) for name, row in registration.items()}
