"""Edits of the keys on viseme and expression tracks: set (add or replace), remove, move."""

from __future__ import annotations

import dataclasses

from studio.core.time import times_equal
from studio.edit import naming
from studio.edit.base import (
    Change,
    Command,
    change,
    check_finite,
    check_index,
    check_range,
    check_time_ref,
)
from studio.model.kinds import Emotion, Expression, Interpolation, TrackKind
from studio.model.project import EmotionKey, ExpressionKey, Key, Project, Track, VisemeKey

KEY_TYPE: dict[TrackKind, type | tuple[type, ...]] = {
    TrackKind.VISEME: VisemeKey,
    TrackKind.EXPRESSION: (ExpressionKey, EmotionKey),
}
"""The keys each key-holding track kind takes."""


def _key_track(project: Project, track_id: str) -> Track:
    track = project.track(track_id)
    if not track.kind.holds_keys:
        raise ValueError(f"the {track.kind.value} track {track.id} holds clips, not keys")
    return track


def check_key(project: Project, track: Track, key: object) -> Key:
    """ValueError unless `key` fits `track` and would read back from a saved file."""
    if not isinstance(key, KEY_TYPE[track.kind]):
        raise ValueError(f"a {track.kind.value} track does not take a {type(key).__name__}")
    assert isinstance(key, VisemeKey | ExpressionKey | EmotionKey)
    check_time_ref(project, key.time)
    if isinstance(key, EmotionKey):
        check_range(key.intensity, "intensity", 0.0, 1.0)
        if not isinstance(key.emotion, Emotion):
            raise ValueError(f"unknown emotion {key.emotion!r}")
    else:
        check_range(key.weight, "weight", 0.0, 1.0)
    if not isinstance(key.interpolation, Interpolation):
        raise ValueError(f"unknown interpolation {key.interpolation!r}")
    if isinstance(key, VisemeKey):
        visemes = project.settings.viseme_set.visemes
        if key.viseme not in visemes:
            vset = project.settings.viseme_set.value
            raise ValueError(f"'{key.viseme}' is not a viseme of the {vset} set")
    elif isinstance(key, ExpressionKey) and not isinstance(key.expression, Expression):
        raise ValueError(f"unknown expression {key.expression!r}")
    return key


def _same_slot(a: Key, b: Key) -> bool:
    """Two keys for the same target at the same time: setting one replaces the other."""
    if a.time.ref != b.time.ref or not times_equal(a.time.offset_s, b.time.offset_s):
        return False
    if isinstance(a, VisemeKey) and isinstance(b, VisemeKey):
        return a.viseme == b.viseme
    if isinstance(a, ExpressionKey) and isinstance(b, ExpressionKey):
        return a.expression is b.expression
    if isinstance(a, EmotionKey) and isinstance(b, EmotionKey):
        return a.emotion is b.emotion
    return False


class SetKey(Command):
    """Puts `key` on the track, replacing the key for the same target at the same time."""

    def __init__(self, track_id: str, key: Key) -> None:
        self.track_id, self.key = track_id, key
        self._index = 0
        self._replaced: Key | None = None

    @property
    def label(self) -> str:
        return (
            f"Set {naming.key_words(self.key)} at {self.key.time} on {naming.place(self.track_id)}"
        )

    def do(self, project: Project) -> Change:
        track = _key_track(project, self.track_id)
        key = check_key(project, track, self.key)
        found = next((i for i, k in enumerate(track.keys) if _same_slot(k, key)), None)
        if found is None:
            self._index, self._replaced = len(track.keys), None
            track.keys.append(key)
        else:
            self._index, self._replaced = found, track.keys[found]
            track.keys[found] = key
        return change(tracks=[track.id])

    def undo(self, project: Project) -> Change:
        track = project.track(self.track_id)
        if self._replaced is None:
            del track.keys[self._index]
        else:
            track.keys[self._index] = self._replaced
        return change(tracks=[track.id])


class RemoveKey(Command):
    def __init__(self, track_id: str, index: int) -> None:
        self.track_id, self.index = track_id, index
        self._key: Key | None = None

    @property
    def label(self) -> str:
        if self._key is None:  # not done yet: all it knows is the index
            return f"Remove key {self.index} of {naming.place(self.track_id)}"
        return f"Remove {naming.key_words(self._key)} from {naming.place(self.track_id)}"

    def do(self, project: Project) -> Change:
        track = _key_track(project, self.track_id)
        check_index(track.keys, self.index, "key")
        self._key = track.keys.pop(self.index)
        return change(tracks=[track.id])

    def undo(self, project: Project) -> Change:
        assert self._key is not None, "undo before do"
        project.track(self.track_id).keys.insert(self.index, self._key)
        return change(tracks=[self.track_id])


class MoveKey(Command):
    """Shifts a key's time by `delta_s`, keeping any time reference."""

    def __init__(self, track_id: str, index: int, delta_s: float) -> None:
        self.track_id, self.index, self.delta_s = track_id, index, delta_s
        self._key: Key | None = None

    @property
    def label(self) -> str:
        shift = naming.seconds(self.delta_s)
        return f"Move key {self.index} of {naming.place(self.track_id)} {shift}"

    def do(self, project: Project) -> Change:
        track = _key_track(project, self.track_id)
        check_index(track.keys, self.index, "key")
        key = track.keys[self.index]
        delta = check_finite(self.delta_s, "delta_s")
        moved = dataclasses.replace(key, time=key.time.shifted(delta))
        check_time_ref(project, moved.time)
        self._key = key
        track.keys[self.index] = moved
        return change(tracks=[track.id])

    def undo(self, project: Project) -> Change:
        assert self._key is not None, "undo before do"
        project.track(self.track_id).keys[self.index] = self._key
        return change(tracks=[self.track_id])
