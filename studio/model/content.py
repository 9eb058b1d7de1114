"""What a clip plays, by track kind: a library animation, a line of speech, a gesture, a shot,
a light cue or a piece of music. Each is immutable; an edit replaces it whole.
"""

from __future__ import annotations

from dataclasses import dataclass

from studio.model.kinds import (
    CameraAngle,
    GestureCoords,
    Handedness,
    LightRole,
    ShotDistance,
    TrackKind,
    Valence,
)
from studio.model.markup import Markup, layout


@dataclass(frozen=True)
class AnimationContent:
    """A body clip: one library animation, played `speed` times its natural pace."""

    animation: str
    speed: float = 1.0
    weight: float = 1.0
    priority: int = 0
    prop: str | None = None
    """The prop the action handles (pick up the cup), if any."""
    turn_deg: float = 0.0
    """How far the clip turns the whole figure about +Y (degrees, the sense of
    `Character.heading_deg`), eased over its whole span (all loops); the turn stays after it."""

    @property
    def name(self) -> str:
        return self.animation


@dataclass(frozen=True)
class SpeechContent:
    """A line of speech (EML `voice-text`); `audio` is its synthesised WAV (a path relative to
    the project file), once `studio speak` has made it."""

    markup: Markup
    audio: str | None = None

    @property
    def name(self) -> str:
        return layout(self.markup).text


@dataclass(frozen=True)
class PhaseTime:
    """A time inside a gesture: seconds from its start, or a percentage of its duration."""

    value: float
    percent: bool = False

    def seconds(self, duration_s: float) -> float:
        return self.value * duration_s / 100.0 if self.percent else self.value


@dataclass(frozen=True)
class HandShapeKey:
    time: PhaseTime
    shape: int
    blend_shape: int | None = None
    blend: float = 0.0


@dataclass(frozen=True)
class PalmKey:
    """Palm orientation: the palm's normal (x, y, z) and an angle about it, in degrees."""

    time: PhaseTime
    angle_deg: float
    axis: tuple[float, float, float]


@dataclass(frozen=True)
class MotionKey:
    """Hand position, in centimetres in the speaker's frame (or metres in the world's)."""

    time: PhaseTime
    position: tuple[float, float, float]


@dataclass(frozen=True)
class GestureContent:
    """An EML `gesture-key`: constraints on hand shape, palm orientation and hand position."""

    handedness: Handedness
    hand_shapes: tuple[HandShapeKey, ...] = ()
    palms: tuple[PalmKey, ...] = ()
    motion: tuple[MotionKey, ...] = ()
    coords: GestureCoords = GestureCoords.SPEAKER

    @property
    def name(self) -> str:
        return f"gesture ({self.handedness.value})"


@dataclass(frozen=True)
class CameraShotContent:
    target: str
    shot: ShotDistance = ShotDistance.MEDIUM
    angle: CameraAngle = CameraAngle.EYE
    rule: str = ""
    pinned: bool = False

    @property
    def name(self) -> str:
        return f"{self.shot.value} {self.angle.value} on {self.target}"


@dataclass(frozen=True)
class LightContent:
    role: LightRole
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0

    @property
    def name(self) -> str:
        return f"{self.role.value} light"


@dataclass(frozen=True)
class MusicContent:
    piece: str
    valence: Valence = Valence.NEUTRAL
    tempo_bpm: float = 100.0
    fade_s: float = 0.0

    @property
    def name(self) -> str:
        return self.piece


ClipContent = (
    AnimationContent
    | SpeechContent
    | GestureContent
    | CameraShotContent
    | LightContent
    | MusicContent
)

CONTENT_KIND: dict[type, TrackKind] = {
    AnimationContent: TrackKind.BODY,
    SpeechContent: TrackKind.SPEECH,
    GestureContent: TrackKind.GESTURE,
    CameraShotContent: TrackKind.CAMERA,
    LightContent: TrackKind.LIGHT,
    MusicContent: TrackKind.MUSIC,
}
"""The one track kind each content goes on."""

ID_PREFIX: dict[TrackKind, str] = {
    TrackKind.BODY: "c",
    TrackKind.SPEECH: "s",
    TrackKind.GESTURE: "g",
    TrackKind.CAMERA: "cam",
    TrackKind.LIGHT: "l",
    TrackKind.MUSIC: "m",
}
"""How new clip ids start, per track kind (`c1`, `s1`, `g1`, ...)."""
