"""Writing a project as EML, in one canonical form: the same project gives the same bytes.

Order: head, cast, props, registration overrides, the timeline's non-empty tracks in lane
order, relations, markers (only when there are some). What defines a clip's look (a shot's distance and angle, a light's colour) is
always written; modifiers at their neutral value (scale 1, speed 1, loops 1, weight 1, linear
interpolation) are left out. Numbers are written in their shortest exact form, so a saved file
reads back to exactly the same project.
"""

from __future__ import annotations

from lxml import etree

from studio.core.time import format_number, format_seconds
from studio.formats.eml.clips import ITEM_ELEMENT
from studio.formats.eml.markup import write_markup
from studio.formats.eml.versions import SCHEMA_VERSION
from studio.model.content import (
    AnimationContent,
    CameraShotContent,
    GestureContent,
    LightContent,
    MusicContent,
    PhaseTime,
    SpeechContent,
)
from studio.model.kinds import GestureCoords, Interpolation, TrackKind, Valence
from studio.model.project import (
    Clip,
    EmotionKey,
    ExpressionKey,
    Key,
    Project,
    Track,
)

INDENT = "  "
MIXED_CONTENT = {"voice-text"}


def _set(el: etree._Element, name: str, value: str | None) -> None:
    if value is not None:
        el.set(name, value)


def _num(x: float, default: float | None = None) -> str | None:
    return None if default is not None and x == default else format_number(x)


def _vec(xs: tuple[float, ...]) -> str:
    return " ".join(format_number(x) for x in xs)


def _phase(t: PhaseTime) -> str:
    return f"{format_number(t.value)}%" if t.percent else format_seconds(t.value)


def _head(root: etree._Element, project: Project) -> None:
    head = etree.SubElement(root, "head")
    etree.SubElement(head, "title").text = project.title
    settings = etree.SubElement(head, "settings")
    settings.set("frame-rate", format_number(project.settings.frame_rate))
    settings.set("viseme-set", project.settings.viseme_set.value)
    for name in sorted(project.meta):
        etree.SubElement(head, "meta", {"name": name, "content": project.meta[name]})


def _cast(root: etree._Element, project: Project) -> None:
    for c in project.characters:
        el = etree.SubElement(root, "character", {"id": c.id, "name": c.name, "loa": str(c.loa)})
        _set(el, "scale", _num(c.scale, 1.0))
        if any(c.position):
            el.set("position", _vec(c.position))
        _set(el, "heading", _num(c.heading_deg, 0.0))
        _set(el, "voice", None if c.voice == "en" else c.voice)
        _set(el, "rate", None if c.rate_wpm == 175 else str(c.rate_wpm))
        _set(el, "pitch", None if c.pitch == 50 else str(c.pitch))
    for p in project.props:
        el = etree.SubElement(
            root, "prop", {"id": p.id, "kind": p.kind, "class": p.prop_class.value}
        )
        if p.name:
            el.set("name", p.name)
        if any(p.position):
            el.set("position", _vec(p.position))
        _set(el, "heading", _num(p.heading_deg, 0.0))
    for ref in project.motions:
        etree.SubElement(root, "motion", {"name": ref.name, "src": ref.src})
    for anim in sorted(project.registration):
        reg = etree.SubElement(root, "registration", {"animation": anim})
        for joint in sorted(project.registration[anim]):
            value = str(project.registration[anim][joint])
            etree.SubElement(reg, "joint", {"name": joint, "value": value})


def _clip_common(el: etree._Element, clip: Clip) -> None:
    el.set("id", clip.id)
    el.set("time", str(clip.start))
    # Speech lasts as long as it takes to say: its length is never written.
    if clip.duration_s is not None and not isinstance(clip.content, SpeechContent):
        el.set("duration", format_seconds(clip.duration_s))
    if clip.loops != 1:
        el.set("loops", str(clip.loops))
    if clip.offset_s:  # an uncut clip is written as it always was
        el.set("clipBegin", format_seconds(clip.offset_s))
    _set(el, "timeId", clip.time_id)


def _gesture(el: etree._Element, g: GestureContent) -> None:
    el.set("handedness", g.handedness.value)
    if g.hand_shapes:
        shapes = etree.SubElement(el, "hand-shapes")
        for k in g.hand_shapes:
            key = etree.SubElement(shapes, "key", {"time": _phase(k.time), "id": str(k.shape)})
            if k.blend_shape is not None:
                key.set("id2", str(k.blend_shape))
            _set(key, "blend", _num(k.blend, 0.0))
    if g.palms:
        palms = etree.SubElement(el, "palms")
        for p in g.palms:
            x, y, z = (format_number(c) for c in p.axis)
            attrs = {
                "time": _phase(p.time),
                "a": format_number(p.angle_deg),
                "x": x,
                "y": y,
                "z": z,
            }
            etree.SubElement(palms, "key", attrs)
    if g.motion or g.coords is not GestureCoords.SPEAKER:
        motion = etree.SubElement(el, "motion", {"coords": g.coords.value})
        for m in g.motion:
            x, y, z = (format_number(c) for c in m.position)
            etree.SubElement(motion, "key", {"time": _phase(m.time), "x": x, "y": y, "z": z})


def _clip(track_el: etree._Element, kind: TrackKind, clip: Clip) -> None:
    el = etree.SubElement(track_el, ITEM_ELEMENT[kind])
    c = clip.content
    if isinstance(c, AnimationContent):
        el.set("name", c.animation)
    _clip_common(el, clip)
    if isinstance(c, AnimationContent):
        _set(el, "speed", _num(c.speed, 1.0))
        _set(el, "weight", _num(c.weight, 1.0))
        _set(el, "priority", None if c.priority == 0 else str(c.priority))
        _set(el, "prop", c.prop)
        _set(el, "turn", _num(c.turn_deg, 0.0))
    elif isinstance(c, SpeechContent):
        _set(el, "audio", c.audio)
        write_markup(el, c.markup)
    elif isinstance(c, GestureContent):
        _gesture(el, c)
    elif isinstance(c, CameraShotContent):
        el.set("target", c.target)
        el.set("shot", c.shot.value)
        el.set("angle", c.angle.value)
        if c.rule:
            el.set("rule", c.rule)
        if c.pinned:
            el.set("pinned", "true")
    elif isinstance(c, LightContent):
        el.set("role", c.role.value)
        el.set("color", _vec(c.color))
        el.set("intensity", format_number(c.intensity))
    elif isinstance(c, MusicContent):
        el.set("piece", c.piece)
        if c.valence is not Valence.NEUTRAL:
            el.set("valence", c.valence.value)
        el.set("tempo-bpm", format_number(c.tempo_bpm))
        if c.fade_s:
            el.set("fade", format_seconds(c.fade_s))


def _key(track_el: etree._Element, key: Key) -> None:
    if isinstance(key, EmotionKey):
        el = etree.SubElement(track_el, "emotion-key")
        el.set("time", str(key.time))
        el.set("emotion", key.emotion.value)
        el.set("intensity", format_number(key.intensity))
    elif isinstance(key, ExpressionKey):
        el = etree.SubElement(track_el, "body-set-control-parameter")
        el.set("time", str(key.time))
        el.set("parameterId", key.expression.value.capitalize())
        el.set("value", format_number(key.weight))
    else:
        el = etree.SubElement(track_el, "viseme-key")
        el.set("time", str(key.time))
        el.set("viseme", key.viseme)
        el.set("weight", format_number(key.weight))
    if key.interpolation is not Interpolation.LINEAR:
        el.set("interpolation", key.interpolation.value)


def _track(timeline: etree._Element, track: Track) -> None:
    el = etree.SubElement(timeline, "track", {"kind": track.kind.value})
    _set(el, "character", track.character_id)
    _set(el, "channel", track.channel.value if track.channel else None)
    for clip in track.clips:
        _clip(el, track.kind, clip)
    for key in track.keys:
        _key(el, key)


def _markers(root: etree._Element, project: Project) -> None:
    if not project.markers:
        return  # absent when there are none: files without markers read as they always did
    el = etree.SubElement(root, "markers")
    for m in project.markers:
        attrs = {"id": m.id, "time": format_seconds(m.time_s), "name": m.name}
        etree.SubElement(el, "marker", attrs)


def _indent(el: etree._Element, level: int = 0) -> None:
    if el.tag in MIXED_CONTENT or len(el) == 0:
        return
    inner = "\n" + INDENT * (level + 1)
    el.text = inner
    for child in el:
        _indent(child, level + 1)
        child.tail = inner
    el[-1].tail = "\n" + INDENT * level


def to_tree(project: Project) -> etree._Element:
    root = etree.Element("eml", {"version": str(SCHEMA_VERSION)})
    _head(root, project)
    _cast(root, project)
    tracks = [t for t in project.tracks if not t.is_empty]
    if tracks:
        timeline = etree.SubElement(root, "timeline")
        for t in tracks:
            _track(timeline, t)
    if project.relations:
        rels = etree.SubElement(root, "relations")
        for r in project.relations:
            etree.SubElement(rels, "relation", {"a": r.a, "b": r.b, "type": r.relation.value})
    _markers(root, project)
    _indent(root)
    return root


def to_bytes(project: Project) -> bytes:
    body: str = etree.tostring(to_tree(project), encoding="unicode")
    return f'<?xml version="1.0" encoding="UTF-8"?>\n{body}\n'.encode()
