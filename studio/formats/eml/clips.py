"""Reading the items of each track kind: animations, speech, gesture keys, face keys, shots,
lights and music. Each reader checks its element's attributes and values.
"""

from __future__ import annotations

from collections.abc import Callable

from lxml import etree

from studio.core.time import TimeExpr, TimeSyntaxError, parse_duration
from studio.formats.eml.markup import read_markup
from studio.formats.eml.values import Values
from studio.model.content import (
    AnimationContent,
    CameraShotContent,
    ClipContent,
    GestureContent,
    HandShapeKey,
    LightContent,
    MotionKey,
    MusicContent,
    PalmKey,
    PhaseTime,
    SpeechContent,
)
from studio.model.kinds import (
    CameraAngle,
    Emotion,
    Expression,
    GestureCoords,
    Handedness,
    Interpolation,
    LightRole,
    ShotDistance,
    TrackKind,
    Valence,
)
from studio.model.project import Clip, EmotionKey, ExpressionKey, Key, Project, Track, VisemeKey

ITEM_ELEMENT = {
    TrackKind.BODY: "animation",
    TrackKind.SPEECH: "voice-text",
    TrackKind.VISEME: "viseme-key",
    TrackKind.EXPRESSION: "body-set-control-parameter",
    TrackKind.GESTURE: "gesture-key",
    TrackKind.CAMERA: "shot",
    TrackKind.LIGHT: "light",
    TrackKind.MUSIC: "music",
}
"""The one element each track kind holds."""

_CLIP_ATTRS = ("id", "time", "timeId")
TURN_LIMIT_DEG = 3600.0
"""The most an animation's `turn` may turn the figure, either way (ten whole turns)."""
EMOTION_ELEMENT = "emotion-key"
"""Expression tracks also hold what a character feels, shown or not."""


class ClipReader:
    def __init__(self, values: Values, project: Project) -> None:
        self.v = values
        self.project = project
        self.last_markers: list[etree._Element] = []
        self._readers: dict[TrackKind, Callable[[etree._Element], Clip | Key | None]] = {
            TrackKind.BODY: self._animation,
            TrackKind.SPEECH: self._speech,
            TrackKind.VISEME: self._viseme_key,
            TrackKind.EXPRESSION: self._expression_key,
            TrackKind.GESTURE: self._gesture,
            TrackKind.CAMERA: self._shot,
            TrackKind.LIGHT: self._light,
            TrackKind.MUSIC: self._music,
        }

    def read(self, track: Track, el: etree._Element) -> Clip | Key | None:
        self.last_markers = []
        expected = ITEM_ELEMENT[track.kind]
        if track.kind is TrackKind.EXPRESSION and el.tag == EMOTION_ELEMENT:
            return self._emotion_key(el)
        if el.tag != expected:
            allowed = (
                (expected, EMOTION_ELEMENT) if track.kind is TrackKind.EXPRESSION else (expected,)
            )
            self.v.unknown_element(el, f"track kind='{track.kind.value}'", allowed)
            return None
        return self._readers[track.kind](el)

    # -- shared --------------------------------------------------------------------------
    def _clip(
        self,
        el: etree._Element,
        content: ClipContent | None,
        duration_s: float | None,
        default_time: TimeExpr | None = None,
    ) -> Clip | None:
        start = self.v.time(el, "time", default_time)
        loops = self.v.integer(el, "loops", 1, low=1, high=100000)
        offset_s = self._clip_begin(el, duration_s)
        if content is None or start is None or loops is None or offset_s is None:
            return None
        return Clip(el.get("id", ""), start, content, duration_s, loops, el.get("timeId"), offset_s)

    def _clip_begin(self, el: etree._Element, duration_s: float | None) -> float | None:
        """The in-point `clipBegin` (SMIL's name): seconds cut from the start of the first
        pass, 0 when absent; it must lie inside the pass."""
        if el.get("clipBegin") is None:
            return 0.0
        offset_s = self.v.duration(el, "clipBegin")
        if offset_s is None:
            return None
        if offset_s < 0 or (duration_s is not None and offset_s >= duration_s):
            self.v.error(
                el,
                f"'clipBegin' must be at least 0 s and less than one pass (duration"
                f" {duration_s or 0:g} s), not {offset_s:g} s",
                "clipBegin",
            )
            return None
        return offset_s

    def _required_duration(self, el: etree._Element, positive: bool = True) -> float | None:
        if el.get("duration") is None:
            return None
        d = self.v.duration(el, "duration")
        if d is not None and positive and d <= 0:
            self.v.error(el, "'duration' must be more than 0", "duration")
            return None
        return d

    # -- body, speech ----------------------------------------------------------------------
    def _animation(self, el: etree._Element) -> Clip | None:
        self.v.check_attributes(
            el,
            ("name", "time", "duration"),
            (*_CLIP_ATTRS, "loops", "clipBegin", "speed", "weight", "priority", "prop", "turn"),
        )
        name = el.get("name", "")
        if el.get("name") is not None and not name.strip():
            self.v.error(el, "'name' names a library animation; it cannot be empty", "name")
        speed = self.v.number(el, "speed", 1.0, low=0.0, high=100.0, low_open=True)
        weight = self.v.number(el, "weight", 1.0, low=0.0, high=1.0)
        priority = self.v.integer(el, "priority", 0, low=-1000, high=1000)
        turn = self.v.number(el, "turn", 0.0, low=-TURN_LIMIT_DEG, high=TURN_LIMIT_DEG)
        duration = self._required_duration(el)
        content = None
        if (
            speed is not None
            and weight is not None
            and priority is not None
            and turn is not None
            and name.strip()
        ):
            prop = el.get("prop")
            if prop is not None and prop not in {p.id for p in self.project.props}:
                self.v.error(el, f"unknown prop '{prop}'", "prop")
            content = AnimationContent(name, speed, weight, priority, prop, turn)
        if duration is None:
            return None
        return self._clip(el, content, duration)

    def _speech(self, el: etree._Element) -> Clip | None:
        self.v.check_attributes(el, (), (*_CLIP_ATTRS, "loops", "audio"))
        markup, markers = read_markup(el, self.v)
        self.last_markers = markers
        if not markup.children:
            self.v.warn(el, "empty <voice-text>: nothing to say")
        audio = el.get("audio")
        return self._clip(el, SpeechContent(markup, audio or None), None, TimeExpr.at(0.0))

    # -- face keys ---------------------------------------------------------------------------
    def _viseme_key(self, el: etree._Element) -> Key | None:
        self.v.check_attributes(el, ("time", "viseme"), ("weight", "interpolation"))
        time = self.v.time(el, "time")
        weight = self.v.number(el, "weight", 1.0, low=0.0, high=1.0)
        interp = self.v.enum(el, "interpolation", Interpolation, Interpolation.LINEAR)
        viseme = el.get("viseme", "")
        vset = self.project.settings.viseme_set
        if el.get("viseme") is not None and viseme not in vset.visemes:
            self.v.error(
                el,
                f"'{viseme}' is not a viseme of the {vset.value} set ({', '.join(vset.visemes)})",
                "viseme",
            )
            return None
        if time is None or weight is None or interp is None or not viseme:
            return None
        return VisemeKey(time, viseme, weight, interp)

    def _expression_key(self, el: etree._Element) -> Key | None:
        self.v.check_attributes(el, ("time", "parameterId", "value"), ("interpolation",))
        time = self.v.time(el, "time")
        weight = self.v.number(el, "value", low=0.0, high=1.0)
        interp = self.v.enum(el, "interpolation", Interpolation, Interpolation.LINEAR)
        param = el.get("parameterId")
        expression = None
        if param is not None:
            expression = next((e for e in Expression if e.value == param.lower()), None)
            if expression is None:
                names = ", ".join(e.value.capitalize() for e in Expression)
                self.v.error(
                    el, f"unknown control parameter '{param}' (known: {names})", "parameterId"
                )
        if time is None or weight is None or interp is None or expression is None:
            return None
        return ExpressionKey(time, expression, weight, interp)

    def _emotion_key(self, el: etree._Element) -> Key | None:
        self.v.check_attributes(el, ("time", "emotion"), ("intensity", "interpolation"))
        time = self.v.time(el, "time")
        emotion = self.v.enum(el, "emotion", Emotion)
        intensity = self.v.number(el, "intensity", 1.0, low=0.0, high=1.0)
        interp = self.v.enum(el, "interpolation", Interpolation, Interpolation.LINEAR)
        if time is None or emotion is None or intensity is None or interp is None:
            return None
        return EmotionKey(time, emotion, intensity, interp)

    # -- gesture -----------------------------------------------------------------------------
    def _phase_time(self, el: etree._Element) -> PhaseTime | None:
        raw = el.get("time", "0")
        try:
            if raw.strip().endswith("%"):
                value = float(raw.strip()[:-1])
                if not 0.0 <= value <= 100.0:
                    raise ValueError
                return PhaseTime(value, percent=True)
            return PhaseTime(parse_duration(raw))
        except (ValueError, TimeSyntaxError):
            self.v.error(
                el, f"'time' = '{raw}' must be seconds from the gesture's start or 0-100%", "time"
            )
            return None

    def _gesture_keys(
        self, el: etree._Element, required: tuple[str, ...], optional: tuple[str, ...]
    ) -> list[etree._Element]:
        keys = []
        for child in el.iterchildren(etree.Element):
            if child.tag != "key":
                self.v.unknown_element(child, str(el.tag), ("key",))
            elif self.v.check_attributes(child, required, ("time", *optional)):
                keys.append(child)
        return keys

    def _hand_shapes(self, el: etree._Element) -> list[HandShapeKey]:
        out = []
        for k in self._gesture_keys(el, ("id",), ("id2", "blend")):
            t = self._phase_time(k)
            shape = self.v.integer(k, "id", low=1, high=999)
            shape2 = self.v.integer(k, "id2", None, low=1, high=999)
            blend = self.v.number(k, "blend", 0.0, low=0.0, high=1.0)
            if t is not None and shape is not None and blend is not None:
                out.append(HandShapeKey(t, shape, shape2, blend))
        return out

    def _palms(self, el: etree._Element) -> list[PalmKey]:
        out = []
        for k in self._gesture_keys(el, ("a",), ("x", "y", "z")):
            t = self._phase_time(k)
            a = self.v.number(k, "a", low=-360.0, high=360.0)
            axis = tuple(self.v.number(k, c, 0.0) for c in "xyz")
            if t is None or a is None or None in axis:
                continue
            x, y, z = (float(c or 0.0) for c in axis)
            if x == y == z == 0.0:
                self.v.error(k, "the palm axis (x, y, z) cannot be zero")
                continue
            out.append(PalmKey(t, a, (x, y, z)))
        return out

    def _motion(self, el: etree._Element) -> list[MotionKey]:
        out = []
        for k in self._gesture_keys(el, (), ("x", "y", "z")):
            t = self._phase_time(k)
            xyz = tuple(self.v.number(k, c, 0.0) for c in "xyz")
            if t is not None and None not in xyz:
                x, y, z = (float(c or 0.0) for c in xyz)
                out.append(MotionKey(t, (x, y, z)))
        return out

    def _gesture(self, el: etree._Element) -> Clip | None:
        self.v.check_attributes(
            el, ("time", "duration", "handedness"), (*_CLIP_ATTRS, "loops", "clipBegin")
        )
        hand = self.v.enum(el, "handedness", Handedness)
        duration = self._required_duration(el, positive=False)
        parts: dict[str, etree._Element] = {}
        for child in el.iterchildren(etree.Element):
            if child.tag not in ("hand-shapes", "palms", "motion"):
                self.v.unknown_element(child, "gesture-key", ("hand-shapes", "palms", "motion"))
            elif child.tag in parts:
                self.v.error(child, f"<gesture-key> has one <{child.tag}>")
            else:
                parts[str(child.tag)] = child
        coords = GestureCoords.SPEAKER
        for tag, optional in (("hand-shapes", ()), ("palms", ()), ("motion", ("coords",))):
            if tag in parts:
                self.v.check_attributes(parts[tag], (), optional)
        if "motion" in parts:
            coords = self.v.enum(parts["motion"], "coords", GestureCoords, coords) or coords
        shapes = self._hand_shapes(parts["hand-shapes"]) if "hand-shapes" in parts else []
        palms = self._palms(parts["palms"]) if "palms" in parts else []
        motion = self._motion(parts["motion"]) if "motion" in parts else []
        if hand is None or duration is None:
            return None
        content = GestureContent(hand, tuple(shapes), tuple(palms), tuple(motion), coords)
        return self._clip(el, content, duration)

    # -- scene -------------------------------------------------------------------------------
    def _shot(self, el: etree._Element) -> Clip | None:
        self.v.check_attributes(
            el,
            ("time", "duration", "target"),
            (*_CLIP_ATTRS, "loops", "shot", "angle", "rule", "pinned"),
        )
        target = el.get("target", "")
        known = {c.id for c in self.project.characters} | {p.id for p in self.project.props}
        if target and target not in known:
            self.v.warn(el, f"camera target '{target}' is not a character or prop", "target")
        shot = self.v.enum(el, "shot", ShotDistance, ShotDistance.MEDIUM)
        angle = self.v.enum(el, "angle", CameraAngle, CameraAngle.EYE)
        pinned = self.v.boolean(el, "pinned")
        duration = self._required_duration(el)
        if shot is None or angle is None or duration is None:
            return None
        return self._clip(
            el, CameraShotContent(target, shot, angle, el.get("rule", ""), pinned), duration
        )

    def _light(self, el: etree._Element) -> Clip | None:
        self.v.check_attributes(
            el, ("time", "duration", "role"), (*_CLIP_ATTRS, "loops", "color", "intensity")
        )
        role = self.v.enum(el, "role", LightRole)
        color = self.v.vector(el, "color", 3, (1.0, 1.0, 1.0), low=0.0, high=1.0)
        intensity = self.v.number(el, "intensity", 1.0, low=0.0, high=1.0)
        duration = self._required_duration(el)
        if role is None or color is None or intensity is None or duration is None:
            return None
        r, g, b = color
        return self._clip(el, LightContent(role, (r, g, b), intensity), duration)

    def _music(self, el: etree._Element) -> Clip | None:
        self.v.check_attributes(
            el,
            ("time", "duration", "piece"),
            (*_CLIP_ATTRS, "loops", "valence", "tempo-bpm", "fade"),
        )
        valence = self.v.enum(el, "valence", Valence, Valence.NEUTRAL)
        tempo = self.v.number(el, "tempo-bpm", 100.0, low=0.0, high=400.0, low_open=True)
        fade = self.v.duration(el, "fade") if el.get("fade") is not None else 0.0
        duration = self._required_duration(el)
        if valence is None or tempo is None or fade is None or duration is None:
            return None
        return self._clip(el, MusicContent(el.get("piece", ""), valence, tempo, fade), duration)
