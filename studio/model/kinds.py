"""The closed vocabularies of a project: track kinds, body channels, emotions, shots, lights.

Each is an enum whose values are the words EML and `studio info --json` use.
"""

from __future__ import annotations

from enum import StrEnum


class TrackKind(StrEnum):
    BODY = "body"
    SPEECH = "speech"
    VISEME = "viseme"
    EXPRESSION = "expression"
    GESTURE = "gesture"
    CAMERA = "camera"
    LIGHT = "light"
    MUSIC = "music"

    @property
    def is_scene(self) -> bool:
        """Camera, light and music belong to the scene, not to a character."""
        return self in (TrackKind.CAMERA, TrackKind.LIGHT, TrackKind.MUSIC)

    @property
    def holds_keys(self) -> bool:
        """Viseme and expression tracks hold keys (values at times); the others hold clips."""
        return self in (TrackKind.VISEME, TrackKind.EXPRESSION)


CHARACTER_MODALITIES = (TrackKind.SPEECH, TrackKind.VISEME, TrackKind.EXPRESSION, TrackKind.GESTURE)
SCENE_KINDS = (TrackKind.CAMERA, TrackKind.LIGHT, TrackKind.MUSIC)


class BodyChannel(StrEnum):
    """Which part of the body a body track drives (CONFUCIUS' animation channels)."""

    WHOLE_BODY = "whole_body"
    LOWER_BODY = "lower_body"
    UPPER_BODY = "upper_body"
    LEFT_ARM = "left_arm"
    RIGHT_ARM = "right_arm"
    HEAD = "head"


class Interpolation(StrEnum):
    """How a key's value goes on to the next key."""

    STEP = "step"
    LINEAR = "linear"
    SMOOTH = "smooth"


class Handedness(StrEnum):
    LEFT = "left"
    RIGHT = "right"
    BOTH = "both"


class GestureCoords(StrEnum):
    """Hand positions are in the speaker's frame or the world's (EML `motion coords`)."""

    SPEAKER = "speaker"
    WORLD = "world"


class Expression(StrEnum):
    """The six basic emotions of MPEG-4 and Ekman, as facial expressions."""

    JOY = "joy"
    SADNESS = "sadness"
    ANGER = "anger"
    FEAR = "fear"
    DISGUST = "disgust"
    SURPRISE = "surprise"


class Emotion(StrEnum):
    """What a character feels (OCC theory): the six basic emotions and the OCC emotions the
    director's rules use. Explicit emotion keys name them; the face shows only the six."""

    JOY = "joy"
    SADNESS = "sadness"
    ANGER = "anger"
    FEAR = "fear"
    DISGUST = "disgust"
    SURPRISE = "surprise"
    PRIDE = "pride"  # OCC attribution: approving of one's own action (low-angle shots)
    SHAME = "shame"  # OCC attribution: disapproving of one's own action
    HOPE = "hope"  # OCC prospect: a desirable event may come
    RELIEF = "relief"  # OCC prospect: a feared event did not come
    DISTRESS = "distress"  # OCC well-being: an undesirable event (what sadness appraises)
    GRATITUDE = "gratitude"  # OCC compound: joy + admiration of another's action
    REPROACH = "reproach"  # OCC attribution: disapproving of another's action (part of anger)
    ADMIRATION = "admiration"  # OCC attribution: approving of another's action


class VisemeSet(StrEnum):
    MINIMAL = "minimal"
    MPEG4 = "mpeg4"

    @property
    def visemes(self) -> tuple[str, ...]:
        return VISEMES[self]


VISEMES: dict[VisemeSet, tuple[str, ...]] = {
    # CONFUCIUS' three vowel visemes (Table 7 of the paper).
    VisemeSet.MINIMAL: ("a", "i", "o"),
    # The 14 MPEG-4 visemes (Table 5), by their H-Anim displacer names without `Viseme_`.
    VisemeSet.MPEG4: (
        "pbm",
        "fv",
        "th",
        "td",
        "kg",
        "ts",
        "sz",
        "nl",
        "r",
        "a",
        "e",
        "i",
        "q",
        "u",
    ),
}


class PropClass(StrEnum):
    """CONFUCIUS' three kinds of object (section 4.3)."""

    SMALL = "small"
    BIG = "big"
    STAGE = "stage"


class ShotDistance(StrEnum):
    LONG = "long"
    MEDIUM = "medium"
    CLOSE_UP = "close_up"
    EXTREME_CLOSE_UP = "extreme_close_up"


class CameraAngle(StrEnum):
    LOW = "low"
    EYE = "eye"
    HIGH = "high"


class LightRole(StrEnum):
    KEY = "key"
    FILL = "fill"
    BACK = "back"


class Valence(StrEnum):
    POSITIVE = "positive"
    NEUTRAL = "neutral"
    NEGATIVE = "negative"
