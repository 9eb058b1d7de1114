"""Hypothesis strategies for whole projects: every track kind, references between times,
speech markup with markers, relations and registration overrides."""

from __future__ import annotations

from hypothesis import strategies as st

from studio.core.time import TimeExpr
from studio.model.allen import AllenRelation
from studio.model.content import (
    AnimationContent,
    CameraShotContent,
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
    PropClass,
    ShotDistance,
    TrackKind,
    Valence,
    VisemeSet,
)
from studio.model.markup import Markup, MarkupElement, MarkupNode
from studio.model.project import (
    Character,
    Clip,
    EmotionKey,
    ExpressionKey,
    Project,
    Prop,
    Relation,
    Settings,
    VisemeKey,
    character_tracks,
)

WORDS = st.sampled_from(["Hello", "world!", "the", "cup", "John,", "waved.", "ça", "naïve", "3"])
NAME_CHARS = st.characters(
    codec="utf-8", categories=["L", "N", "P", "Zs"], exclude_characters="\x85"
)
seconds = st.floats(0.0, 600.0, allow_nan=False, allow_infinity=False)
unit = st.floats(0.0, 1.0, allow_nan=False)
small = st.floats(-100.0, 100.0, allow_nan=False)
positive = st.floats(0.001, 60.0, allow_nan=False)


def tidy(text: str) -> str:
    return " ".join(text.split())


titles = st.text(NAME_CHARS, min_size=1, max_size=30).map(tidy).filter(bool)


@st.composite
def markup(draw: st.DrawFn, marker_names: list[str], prefix: str = "m") -> Markup:
    """Canonical markup (single spaces, trimmed ends), possibly with emphasis and markers."""
    nodes: list[MarkupNode] = []
    for i in range(draw(st.integers(1, 4))):
        words = " ".join(draw(st.lists(WORDS, min_size=1, max_size=3)))
        shape = draw(st.sampled_from(["text", "emph", "marker", "break"]))
        text = words if i == 0 else " " + words
        if shape == "emph":
            nodes.append(text)
            nodes.append(MarkupElement("emph", (), (draw(WORDS),)))
        elif shape == "marker" and len(marker_names) < 3:
            name = f"{prefix}_{len(marker_names)}"
            marker_names.append(name)
            nodes.append(text + " ")
            event = draw(st.sampled_from(["onStart", "onEnd"]))
            nodes.append(MarkupElement("tm", (("event", event), ("name", name))))
            nodes.append(draw(WORDS))
        elif shape == "break":
            nodes.append(text + " ")
            nodes.append(MarkupElement("break", (("msec", "200"),)))
            nodes.append(" " + draw(WORDS))
        else:
            nodes.append(text)
    merged: list[MarkupNode] = []
    for n in nodes:
        if isinstance(n, str) and merged and isinstance(merged[-1], str):
            merged[-1] = merged[-1] + n
        else:
            merged.append(n)
    return Markup(tuple(merged))


@st.composite
def time_expr(draw: st.DrawFn, time_ids: list[str]) -> TimeExpr:
    if time_ids and draw(st.booleans()):
        return TimeExpr(draw(st.sampled_from(time_ids)), draw(st.floats(-5.0, 5.0)))
    return TimeExpr.at(draw(seconds))


def phase_time() -> st.SearchStrategy[PhaseTime]:
    return st.one_of(
        st.builds(PhaseTime, st.floats(0.0, 2.0)),
        st.builds(PhaseTime, st.floats(0.0, 100.0), st.just(True)),
    )


def gesture() -> st.SearchStrategy[GestureContent]:
    vec = st.tuples(small, small, small)
    axis = vec.filter(lambda v: v != (0.0, 0.0, 0.0))
    return st.builds(
        GestureContent,
        st.sampled_from(Handedness),
        st.lists(
            st.builds(HandShapeKey, phase_time(), st.integers(1, 60), st.none(), st.just(0.0)),
            max_size=2,
        ).map(tuple),
        st.lists(st.builds(PalmKey, phase_time(), st.floats(-360, 360), axis), max_size=2).map(
            tuple
        ),
        st.lists(st.builds(MotionKey, phase_time(), vec), max_size=2).map(tuple),
        st.sampled_from(GestureCoords),
    )


@st.composite
def projects(draw: st.DrawFn) -> Project:
    p = Project(
        title=draw(titles),
        settings=Settings(draw(st.sampled_from([24.0, 25.0, 30.0, 60.0])), VisemeSet.MINIMAL),
    )
    for i in range(draw(st.integers(0, 3))):
        c = Character(
            f"ch{i}",
            draw(titles),
            draw(st.sampled_from([1, 2])),
            draw(st.floats(0.5, 2)),
            draw(st.tuples(small, st.just(0.0), small)),
            draw(st.floats(-180, 180)),
            draw(st.sampled_from(["en", "en-us", "en-gb-x-rp"])),
            draw(st.integers(80, 450)),
            draw(st.integers(0, 100)),
        )
        p.insert_character(i, c, character_tracks(c.id))
    for i in range(draw(st.integers(0, 2))):
        pos = draw(st.tuples(small, small, small))
        p.props.append(
            Prop(
                f"prop{i}",
                draw(st.sampled_from(["cup", "table"])),
                draw(st.sampled_from(PropClass)),
                draw(st.sampled_from(["", "Mug"])),
                pos,
                draw(st.one_of(st.just(0.0), st.floats(-360, 360))),
            )
        )
    time_ids: list[str] = []
    n = 0
    for track in p.tracks:
        for _ in range(draw(st.integers(0, 2))):
            n += 1
            start = draw(time_expr(time_ids))
            tid = draw(st.sampled_from([None, f"t{n}"]))
            clip = _clip(draw, track.kind, f"k{n}", start, tid, time_ids, bool(p.props))
            if clip is None:
                continue
            if track.kind.holds_keys:
                continue
            track.clips.append(clip)
            if tid:
                time_ids.append(tid)
        if track.kind is TrackKind.VISEME:
            for _ in range(draw(st.integers(0, 3))):
                v = draw(st.sampled_from(VisemeSet.MINIMAL.visemes))
                interp = draw(st.sampled_from(Interpolation))
                track.keys.append(VisemeKey(draw(time_expr(time_ids)), v, draw(unit), interp))
        if track.kind is TrackKind.EXPRESSION:
            for _ in range(draw(st.integers(0, 3))):
                e = draw(st.sampled_from(Expression))
                interp = draw(st.sampled_from(Interpolation))
                track.keys.append(ExpressionKey(draw(time_expr(time_ids)), e, draw(unit), interp))
            for _ in range(draw(st.integers(0, 2))):
                feel = draw(st.sampled_from(Emotion))
                interp = draw(st.sampled_from(Interpolation))
                track.keys.append(EmotionKey(draw(time_expr(time_ids)), feel, draw(unit), interp))
    clip_ids = [c.id for _, c in p.clips()]
    if len(clip_ids) >= 2:
        for _ in range(draw(st.integers(0, 2))):
            a, b = draw(st.lists(st.sampled_from(clip_ids), min_size=2, max_size=2, unique=True))
            p.relations.append(Relation(a, b, draw(st.sampled_from(AllenRelation))))
    for anim in draw(st.lists(st.sampled_from(["walk", "wave"]), unique=True, max_size=2)):
        joints = draw(st.lists(st.sampled_from(["r_shoulder", "l_hip", "sacroiliac"]), unique=True))
        p.registration[anim] = {j: draw(st.integers(0, 2)) for j in joints}
    if draw(st.booleans()):
        p.meta["author"] = draw(st.text(NAME_CHARS, max_size=20))
    return p


def _clip(
    draw: st.DrawFn,
    kind: TrackKind,
    cid: str,
    start: TimeExpr,
    tid: str | None,
    time_ids: list[str],
    has_props: bool = False,
) -> Clip | None:
    loops = draw(st.integers(1, 4))
    if kind is TrackKind.BODY:
        content = AnimationContent(
            draw(st.sampled_from(["walk", "wave", "nod"])),
            draw(st.floats(0.1, 4.0)),
            draw(unit),
            draw(st.integers(-5, 5)),
            draw(st.sampled_from([None, "prop0"])) if has_props else None,
        )
        return Clip(cid, start, content, draw(positive), loops, tid)
    if kind is TrackKind.SPEECH:
        markers: list[str] = []
        m = draw(markup(markers, f"m{cid}"))
        time_ids.extend(markers)
        audio = draw(st.sampled_from([None, f"p.assets/{cid}.wav"]))
        return Clip(cid, start, SpeechContent(m, audio), None, 1, tid)
    if kind is TrackKind.GESTURE:
        return Clip(cid, start, draw(gesture()), draw(st.floats(0.0, 3.0)), loops, tid)
    if kind is TrackKind.CAMERA:
        shot = CameraShotContent(
            draw(st.sampled_from(["ch0", "prop0", ""])),
            draw(st.sampled_from(ShotDistance)),
            draw(st.sampled_from(CameraAngle)),
            draw(st.sampled_from(["", "anger: low angle"])),
            draw(st.booleans()),
        )
        return Clip(cid, start, shot, draw(positive), loops, tid)
    if kind is TrackKind.LIGHT:
        light = LightContent(
            draw(st.sampled_from(LightRole)), draw(st.tuples(unit, unit, unit)), draw(unit)
        )
        return Clip(cid, start, light, draw(positive), loops, tid)
    if kind is TrackKind.MUSIC:
        music = MusicContent(
            draw(st.sampled_from(["calm_minor", "bright_major"])),
            draw(st.sampled_from(Valence)),
            draw(st.floats(40, 200)),
            draw(st.floats(0.0, 3.0)),
        )
        return Clip(cid, start, music, draw(positive), loops, tid)
    return None
