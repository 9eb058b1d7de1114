"""A project: characters, props, and a timeline of tracks holding clips and keys. Plain data.

Tracks are implied by the cast: every character has one track per body channel and one per
modality (speech, viseme, expression, gesture); the scene has camera, light and music tracks.
Their ids are derived (`john/lower_body`, `john/speech`, `camera`), so they are stable.
Changes go through studio.edit's commands; nothing here does I/O.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from studio.core.ids import next_id
from studio.core.time import TimeExpr
from studio.model.allen import AllenRelation
from studio.model.content import ID_PREFIX, ClipContent
from studio.model.kinds import (
    CHARACTER_MODALITIES,
    SCENE_KINDS,
    BodyChannel,
    Emotion,
    Expression,
    Interpolation,
    PropClass,
    TrackKind,
    VisemeSet,
)


@dataclass
class Character:
    """An H-Anim virtual human. `scale` multiplies the reference figure's proportions; the
    figure stands at `position` (metres, on the floor) facing `heading_deg` about +Y from +Z."""

    id: str
    name: str
    loa: int = 2
    scale: float = 1.0
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    heading_deg: float = 0.0
    voice: str = "en"
    """The eSpeak NG voice (a name or a language code) the character speaks with."""
    rate_wpm: int = 175
    pitch: int = 50


@dataclass
class Prop:
    """An object of the prop catalogue placed in the scene: its origin (the floor under its
    centre) at `position` (metres), its front (+Z of its own frame) turned `heading_deg` about
    +Y from +Z, as a character's is."""

    id: str
    kind: str
    prop_class: PropClass = PropClass.SMALL
    name: str = ""
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    heading_deg: float = 0.0


@dataclass
class Clip:
    """Something that plays from `start` for `duration_s` seconds, `loops` times.

    `duration_s` is one pass; `None` means "as long as its content" (speech, for one).
    `time_id`, if set, names the clip's start so other times can refer to it (EML `timeId`).
    `offset_s` is the clip's in-point (EML `clipBegin`): how far into its first pass it starts,
    in seconds of the clip's own time (0 <= offset_s < duration_s), so a trimmed start cuts the
    content instead of pacing it up; the clip lasts `duration_s * loops - offset_s` seconds.
    """

    id: str
    start: TimeExpr
    content: ClipContent
    duration_s: float | None = None
    loops: int = 1
    time_id: str | None = None
    offset_s: float = 0.0

    @property
    def name(self) -> str:
        return self.content.name


@dataclass(frozen=True)
class VisemeKey:
    time: TimeExpr
    viseme: str
    weight: float = 1.0
    interpolation: Interpolation = Interpolation.LINEAR


@dataclass(frozen=True)
class ExpressionKey:
    time: TimeExpr
    expression: Expression
    weight: float = 1.0
    interpolation: Interpolation = Interpolation.LINEAR


@dataclass(frozen=True)
class EmotionKey:
    """What a character feels from `time` on (OCC emotion, intensity 0-1), whether or not the
    face shows it; the director's camera, lights and music follow it."""

    time: TimeExpr
    emotion: Emotion
    intensity: float = 1.0
    interpolation: Interpolation = Interpolation.LINEAR


Key = VisemeKey | ExpressionKey | EmotionKey


@dataclass
class Track:
    kind: TrackKind
    character_id: str | None = None
    channel: BodyChannel | None = None
    clips: list[Clip] = field(default_factory=list)
    keys: list[Key] = field(default_factory=list)

    @property
    def id(self) -> str:
        return track_id(self.kind, self.character_id, self.channel)

    @property
    def is_empty(self) -> bool:
        return not self.clips and not self.keys


def track_id(kind: TrackKind, character_id: str | None, channel: BodyChannel | None) -> str:
    if kind.is_scene:
        return kind.value
    part = channel.value if kind is TrackKind.BODY and channel is not None else kind.value
    return f"{character_id}/{part}"


def character_tracks(character_id: str) -> list[Track]:
    """A new character's empty tracks, in lane order."""
    body = [Track(TrackKind.BODY, character_id, ch) for ch in BodyChannel]
    return body + [Track(kind, character_id) for kind in CHARACTER_MODALITIES]


@dataclass(frozen=True)
class MotionRef:
    """An animation the project imported: its library `name`, stored in the motion file `src`
    (a path relative to the project file, usually in `NAME.assets/`)."""

    name: str
    src: str


@dataclass(frozen=True)
class Relation:
    """A constraint: clip `a` stands in `relation` to clip `b` ("a during b")."""

    a: str
    b: str
    relation: AllenRelation


@dataclass
class Settings:
    frame_rate: float = 30.0
    viseme_set: VisemeSet = VisemeSet.MINIMAL


@dataclass(frozen=True)
class Marker:
    """A named point on the timeline (M in the window): `time_s` project seconds. Its `id` is
    its own (`mk1`, ...), apart from the clips' ids."""

    id: str
    time_s: float
    name: str


@dataclass
class Project:
    title: str = "Untitled"
    settings: Settings = field(default_factory=Settings)
    characters: list[Character] = field(default_factory=list)
    props: list[Prop] = field(default_factory=list)
    tracks: list[Track] = field(default_factory=lambda: [Track(k) for k in SCENE_KINDS])
    relations: list[Relation] = field(default_factory=list)
    motions: list[MotionRef] = field(default_factory=list)
    registration: dict[str, dict[str, int]] = field(default_factory=dict)
    """Per library animation, joint -> 0/1/2 values that override the library's table."""
    meta: dict[str, str] = field(default_factory=dict)
    markers: list[Marker] = field(default_factory=list)
    """Named points on the timeline, in time order."""

    # -- lookups -------------------------------------------------------------------------
    def character(self, character_id: str) -> Character:
        for c in self.characters:
            if c.id == character_id:
                return c
        raise KeyError(character_id)

    def prop(self, prop_id: str) -> Prop:
        for p in self.props:
            if p.id == prop_id:
                return p
        raise KeyError(prop_id)

    def marker(self, marker_id: str) -> Marker:
        for m in self.markers:
            if m.id == marker_id:
                return m
        raise KeyError(marker_id)

    def track(self, track_id_: str) -> Track:
        for t in self.tracks:
            if t.id == track_id_:
                return t
        raise KeyError(track_id_)

    def tracks_of(self, character_id: str | None) -> list[Track]:
        return [t for t in self.tracks if t.character_id == character_id]

    def find_clip(self, clip_id: str) -> tuple[Track, int]:
        for t in self.tracks:
            for i, c in enumerate(t.clips):
                if c.id == clip_id:
                    return t, i
        raise KeyError(clip_id)

    def clip(self, clip_id: str) -> Clip:
        track, index = self.find_clip(clip_id)
        return track.clips[index]

    def clips(self) -> Iterator[tuple[Track, Clip]]:
        for t in self.tracks:
            for c in t.clips:
                yield t, c

    def ids(self) -> set[str]:
        """Every id in use: characters, props and clips share one namespace."""
        taken = {c.id for c in self.characters} | {p.id for p in self.props}
        taken.update(c.id for _, c in self.clips())
        return taken

    def new_clip_id(self, kind: TrackKind) -> str:
        return next_id(ID_PREFIX.get(kind, "c"), self.ids())

    # -- structure (used by edit commands) -----------------------------------------------
    def insert_character(self, index: int, character: Character, tracks: list[Track]) -> None:
        """Put `character` at cast position `index`, its tracks in the matching lanes."""
        self.characters.insert(index, character)
        following = {c.id for c in self.characters[index + 1 :]}
        at = next(
            (
                i
                for i, t in enumerate(self.tracks)
                if t.character_id in following or t.kind.is_scene
            ),
            len(self.tracks),
        )
        self.tracks[at:at] = tracks

    def remove_character(self, character_id: str) -> tuple[int, Character, list[Track]]:
        index = next((i for i, c in enumerate(self.characters) if c.id == character_id), None)
        if index is None:
            raise KeyError(character_id)
        character = self.characters.pop(index)
        removed = [t for t in self.tracks if t.character_id == character_id]
        self.tracks = [t for t in self.tracks if t.character_id != character_id]
        return index, character, removed
