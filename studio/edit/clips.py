"""Edits of clips: insert, remove, move (in time and between tracks), resize, and set a field of
a clip or of its content.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from studio.core.time import TimeExpr
from studio.edit import naming
from studio.edit.base import (
    Change,
    Command,
    change,
    check_clip_times,
    check_finite,
    check_index,
    check_like,
    check_new_id,
    check_range,
    check_text,
    check_unreferenced,
    clip_time_names,
)
from studio.model.content import (
    CONTENT_KIND,
    AnimationContent,
    ClipContent,
    GestureContent,
    LightContent,
    MusicContent,
    SpeechContent,
)
from studio.model.project import Clip, Project, Relation, Track

MAX_LOOPS = 100000
"""The most loops the EML reader accepts."""

CLIP_FIELDS = ("start", "duration_s", "loops", "time_id", "content", "offset_s")

# The ranges the EML reader accepts, so that an edited project still loads: (low, high, open).
CONTENT_RANGES: dict[tuple[type, str], tuple[float, float, bool]] = {
    (AnimationContent, "speed"): (0.0, 100.0, True),
    (AnimationContent, "weight"): (0.0, 1.0, False),
    (AnimationContent, "priority"): (-1000, 1000, False),
    (LightContent, "intensity"): (0.0, 1.0, False),
    (MusicContent, "tempo_bpm"): (0.0, 400.0, True),
    (MusicContent, "fade_s"): (0.0, float("inf"), False),
}


def check_clip(project: Project, track: Track, old: Clip | None, new: Clip) -> None:
    """ValueError unless `new` (replacing `old`, or added) may stand on `track`."""
    kind = CONTENT_KIND.get(type(new.content))
    if kind is not track.kind:
        what = type(new.content).__name__
        raise ValueError(f"{what} does not go on the {track.kind.value} track {track.id}")
    if isinstance(new.content, SpeechContent):
        # Speech lasts as long as its words; the EML voice-text has no duration.
        if new.duration_s is not None:
            raise ValueError("a speech clip's duration is that of its words; it cannot be set")
    elif new.duration_s is None:
        raise ValueError(f"a {track.kind.value} clip needs a duration")
    else:
        check_range(new.duration_s, "duration_s", 0.0, float("inf"), low_open=True)
    if isinstance(new.loops, bool) or not isinstance(new.loops, int):
        raise ValueError(f"loops must be a whole number, not {new.loops!r}")
    check_range(new.loops, "loops", 1, MAX_LOOPS)
    check_offset(new)
    if isinstance(new.content, AnimationContent):
        check_text(new.content.animation, "a body clip's animation")
    for (cls, name), (low, high, low_open) in CONTENT_RANGES.items():
        if isinstance(new.content, cls):
            check_range(getattr(new.content, name), name, low, high, low_open)
    check_clip_times(project, old, new)


def check_offset(clip: Clip) -> None:
    """ValueError unless the clip's in-point lies inside its first pass (and only what the
    engine plays, a body animation or a gesture, has one)."""
    offset_s = check_finite(clip.offset_s, "offset_s")
    if offset_s == 0.0:
        return
    if not isinstance(clip.content, AnimationContent | GestureContent):
        what = type(clip.content).__name__
        raise ValueError(f"only a body animation or a gesture has an in-point, not {what}")
    if clip.duration_s is None or not 0.0 < offset_s < clip.duration_s:
        raise ValueError(
            f"clip {clip.id}'s in-point ({offset_s:g} s) must lie inside its first pass"
            f" ({clip.duration_s or 0:g} s)"
        )


class InsertClip(Command):
    def __init__(self, track_id: str, clip: Clip, index: int | None = None) -> None:
        self.track_id, self.clip, self.index = track_id, clip, index
        self._at = 0

    @property
    def label(self) -> str:
        if isinstance(self.clip.content, SpeechContent) and "/" in self.track_id:
            who = naming.person(self.track_id.split("/", 1)[0])
            return f"Add {who}'s line {naming.clip_words(self.clip)}"
        return f"Add {naming.clip_words(self.clip)} to {naming.place(self.track_id)}"

    def do(self, project: Project) -> Change:
        track = project.track(self.track_id)
        at = len(track.clips) if self.index is None else self.index
        check_index(track.clips, at, "clip", inserting=True)
        check_new_id(project, self.clip.id)
        check_clip(project, track, None, self.clip)
        track.clips.insert(at, self.clip)
        self._at = at
        return change([self.clip.id], [track.id])

    def undo(self, project: Project) -> Change:
        del project.track(self.track_id).clips[self._at]
        return change([self.clip.id], [self.track_id])


class RemoveClip(Command):
    """Removes a clip and the relations that mention it; undo puts both back where they were."""

    def __init__(self, clip_id: str) -> None:
        self.clip_id = clip_id
        self._track_id = ""
        self._index = 0
        self._clip: Clip | None = None
        self._relations: list[tuple[int, Relation]] = []

    @property
    def label(self) -> str:
        if self._clip is None:  # not done yet: all it knows is the id
            return f"Remove clip {self.clip_id}"
        return f"Remove {naming.clip_words(self._clip)} from {naming.place(self._track_id)}"

    def do(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        clip = track.clips[index]
        check_unreferenced(project, clip_time_names(clip), frozenset({clip.id}))
        self._track_id, self._index, self._clip = track.id, index, clip
        self._relations = [
            (i, r) for i, r in enumerate(project.relations) if self.clip_id in (r.a, r.b)
        ]
        for i, _ in reversed(self._relations):
            del project.relations[i]
        del track.clips[index]
        return change([self.clip_id], [track.id], structure=bool(self._relations))

    def undo(self, project: Project) -> Change:
        assert self._clip is not None, "undo before do"
        project.track(self._track_id).clips.insert(self._index, self._clip)
        for i, r in self._relations:
            project.relations.insert(i, r)
        return change([self.clip_id], [self._track_id], structure=bool(self._relations))


class MoveClip(Command):
    """Shifts a clip's start by `delta_s`, keeping any time reference (`t1-0.1s` -> `t1+0.4s`),
    and optionally moves it to the end of another track of the same kind.
    """

    def __init__(self, clip_id: str, delta_s: float, to_track_id: str | None = None) -> None:
        self.clip_id, self.delta_s, self.to_track_id = clip_id, delta_s, to_track_id
        self._old: tuple[str, int, Clip] | None = None
        self._old_start: TimeExpr | None = None

    @property
    def label(self) -> str:
        if self._old is None:  # not done yet: all it knows is the id
            return f"Move clip {self.clip_id}"
        track_id, _index, clip = self._old
        what = f"{naming.clip_words(clip)} ({naming.place(track_id)})"
        if self.to_track_id and self.to_track_id != track_id:
            return f"Move {what} to {naming.place(self.to_track_id)}"
        return f"Move {what} {naming.seconds(self.delta_s)}"

    def do(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        delta = check_finite(self.delta_s, "delta_s")
        target = project.track(self.to_track_id) if self.to_track_id else track
        if target.kind is not track.kind:
            raise ValueError(f"a {track.kind.value} clip cannot go on the track {target.id}")
        clip = track.clips[index]
        self._old = (track.id, index, clip)
        self._old_start = clip.start
        clip.start = clip.start.shifted(delta)
        if target is not track:
            del track.clips[index]
            target.clips.append(clip)
        return change([self.clip_id], {track.id, target.id})

    def undo(self, project: Project) -> Change:
        assert self._old is not None and self._old_start is not None, "undo before do"
        track_id, index, clip = self._old
        target, _ = project.find_clip(self.clip_id)
        clip.start = self._old_start
        if target.id != track_id:
            target.clips.remove(clip)
            project.track(track_id).clips.insert(index, clip)
        return change([self.clip_id], {track_id, target.id})


class ResizeClip(Command):
    """Sets the length of one pass; with `keep_end` the clip's end stays and its start moves."""

    def __init__(self, clip_id: str, duration_s: float, keep_end: bool = False) -> None:
        self.clip_id, self.duration_s, self.keep_end = clip_id, duration_s, keep_end
        self._old: tuple[TimeExpr, float] | None = None

    @property
    def label(self) -> str:
        end = ", keeping its end" if self.keep_end else ""
        return f"Resize clip {self.clip_id} to {self.duration_s:.2f} s a pass{end}"

    def do(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        clip = track.clips[index]
        if clip.duration_s is None:
            raise ValueError(f"clip {clip.id} lasts as long as its content; it cannot be resized")
        check_range(self.duration_s, "duration_s", 0.0, float("inf"), low_open=True)
        if self.duration_s <= clip.offset_s:
            raise ValueError(f"clip {clip.id}'s pass cannot end before its in-point")
        self._old = (clip.start, clip.duration_s)
        if self.keep_end:
            clip.start = clip.start.shifted((clip.duration_s - self.duration_s) * clip.loops)
        clip.duration_s = float(self.duration_s)
        return change([clip.id], [track.id])

    def undo(self, project: Project) -> Change:
        assert self._old is not None, "undo before do"
        track, index = project.find_clip(self.clip_id)
        track.clips[index].start, track.clips[index].duration_s = self._old
        return change([self.clip_id], [track.id])


class TrimClip(Command):
    """A trim or pace drag's result in one step: shifts the start by `start_delta_s` and sets
    one pass's length, the loop count, the in-point and (for an animation, unless None) the
    speed. Remembers the clip as it was; undo puts it back."""

    def __init__(
        self,
        clip_id: str,
        start_delta_s: float,
        duration_s: float,
        loops: int,
        offset_s: float,
        speed: float | None = None,
    ) -> None:
        self.clip_id, self.start_delta_s = clip_id, start_delta_s
        self.duration_s, self.loops, self.offset_s, self.speed = duration_s, loops, offset_s, speed
        self._old: Clip | None = None

    @property
    def label(self) -> str:
        return f"Trim clip {self.clip_id}"

    def do(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        clip = track.clips[index]
        if clip.duration_s is None:
            raise ValueError(f"clip {clip.id} lasts as long as its content; it cannot be trimmed")
        content = clip.content
        if self.speed is not None:
            if not isinstance(content, AnimationContent):
                raise ValueError(f"clip {clip.id} is not a body animation: it has no pace")
            content = dataclasses.replace(content, speed=self.speed)
        new = dataclasses.replace(
            clip,
            start=clip.start.shifted(check_finite(self.start_delta_s, "start_delta_s")),
            duration_s=self.duration_s,
            loops=self.loops,
            offset_s=self.offset_s,
            content=content,
        )
        check_clip(project, track, clip, new)
        self._old = dataclasses.replace(clip)
        for name in ("start", "duration_s", "loops", "offset_s", "content"):
            setattr(clip, name, getattr(new, name))
        return change([clip.id], [track.id])

    def undo(self, project: Project) -> Change:
        assert self._old is not None, "undo before do"
        track, index = project.find_clip(self.clip_id)
        clip = track.clips[index]
        for name in ("start", "duration_s", "loops", "offset_s", "content"):
            setattr(clip, name, getattr(self._old, name))
        return change([self.clip_id], [track.id])


class SetClipField(Command):
    """Sets one of the Clip fields `start`, `duration_s`, `loops`, `time_id` or `content`."""

    def __init__(self, clip_id: str, field: str, value: Any) -> None:
        self.clip_id, self.field, self.value = clip_id, field, value
        self._old: object = None

    @property
    def label(self) -> str:
        word = {"duration_s": "length", "time_id": "time id"}.get(self.field, self.field)
        value = self.value if isinstance(self.value, str | int | float) else None
        to = f" to {value:g}" if isinstance(value, float) else f" to {value}" if value else ""
        return f"Set {word} of clip {self.clip_id}{to}"

    def do(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        if self.field not in CLIP_FIELDS:
            raise ValueError(f"{self.field!r} is not a clip field ({', '.join(CLIP_FIELDS)})")
        clip = track.clips[index]
        new = dataclasses.replace(clip, **{self.field: self.value})
        check_clip(project, track, clip, new)
        self._old = getattr(clip, self.field)
        setattr(clip, self.field, self.value)
        return change([clip.id], [track.id])

    def undo(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        setattr(track.clips[index], self.field, self._old)
        return change([self.clip_id], [track.id])


class SetContentField(Command):
    """Replaces a clip's (immutable) content with one whose `field` is `value`."""

    def __init__(self, clip_id: str, field: str, value: Any) -> None:
        self.clip_id, self.field, self.value = clip_id, field, value
        self._old: ClipContent | None = None

    @property
    def label(self) -> str:
        value = self.value
        shown = f" to {value:g}" if isinstance(value, float) else ""
        if isinstance(value, str | int) and not isinstance(value, bool):
            shown = f" to {naming.quoted(str(value))}" if isinstance(value, str) else f" to {value}"
        elif hasattr(value, "value"):  # an enum member: its EML word
            shown = f" to {value.value}"
        return f"Set {self.field.replace('_', ' ')} of clip {self.clip_id}{shown}"

    def do(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        clip = track.clips[index]
        names = [f.name for f in dataclasses.fields(clip.content)]
        if self.field not in names:
            what = type(clip.content).__name__
            raise ValueError(f"{self.field!r} is not a field of {what} ({', '.join(names)})")
        check_like(getattr(clip.content, self.field), self.value, self.field)
        content = dataclasses.replace(clip.content, **{self.field: self.value})
        check_clip(project, track, clip, dataclasses.replace(clip, content=content))
        self._old = clip.content
        clip.content = content
        return change([clip.id], [track.id])

    def undo(self, project: Project) -> Change:
        track, index = project.find_clip(self.clip_id)
        assert self._old is not None, "undo before do"
        track.clips[index].content = self._old
        return change([self.clip_id], [track.id])
