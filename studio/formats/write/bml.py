"""BML 1.0 export of a project's behaviours, one <bml> block per character.

Speech with <sync> ids at its time markers, gesture keys and arm animations as <gesture> with
their stroke, nod/shake_head as <head>, look_around as <gaze>, sit_down/stand_up as
<postureShift>, expression keys as <faceLexeme>. Times are seconds from the project's start;
a time that falls on a speech marker is written as a sync reference ("s1:t2+0.1"). A realizer
profile names what its target plays; the rest is left out, each with a warning.
"""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree

from studio.model.content import AnimationContent, GestureContent, SpeechContent
from studio.model.kinds import TrackKind
from studio.model.markup import MarkerEvent, layout
from studio.model.project import Clip, ExpressionKey, Project
from studio.model.schedule import Schedule

BML_NS = "http://www.bml-initiative.org/bml/bml-1.0"
SYNC_WINDOW_S = 0.5
"""A behaviour time this close after a speech marker is written relative to it."""
PROFILES: dict[str, frozenset[str]] = {
    "generic": frozenset({"speech", "gesture", "head", "gaze", "postureShift", "faceLexeme"}),
    "smartbody": frozenset({"speech", "gesture", "head", "gaze", "postureShift"}),
    "greta": frozenset({"speech", "gesture", "head", "gaze", "faceLexeme"}),
}
"""Per realizer target, the BML 1.0 behaviours it plays (SmartBody drives the face through
FACS action units rather than faceLexeme; Greta has no posture shifts)."""
BML_TARGETS = tuple(PROFILES)
"""The realisers the BML export writes for, the first the default."""
HEAD = {"nod": "NOD", "shake_head": "SHAKE"}
POSTURE = {"sit_down": "SITTING", "stand_up": "STANDING", "stand": "STANDING", "lie_down": "LYING"}
GESTURE = {
    "wave": "WAVE",
    "point": "POINT",
    "clap": "CLAP",
    "bow": "BOW",
    "scratch_head": "SCRATCH_HEAD",
}
FACE = {
    "joy": "RAISE_MOUTH_CORNERS",
    "sadness": "OBLIQUE_BROWS",
    "anger": "LOWER_BROWS",
    "fear": "WIDEN_EYES",
    "disgust": "LOWER_MOUTH_CORNERS",
    "surprise": "RAISE_BROWS",
}


@dataclass(frozen=True)
class BmlDocument:
    data: bytes
    warnings: list[str]


class _Block:
    def __init__(self, schedule: Schedule, marks: list[tuple[float, str]], target: str) -> None:
        self.schedule, self.marks, self.target = schedule, marks, target
        self.skipped: list[str] = []

    def time(self, t: float) -> str:
        """A time as a sync reference to the latest marker before it, or in seconds."""
        near = [(t - mt, ref) for mt, ref in self.marks if -1e-6 <= t - mt <= SYNC_WINDOW_S]
        if near:
            off, ref = min(near)
            return ref if off < 1e-3 else f"{ref}+{off:.3f}".rstrip("0").rstrip(".")
        return f"{max(0.0, t):.3f}".rstrip("0").rstrip(".") or "0"

    def add(
        self, root: etree._Element, kind: str, what: str, **attrs: str
    ) -> etree._Element | None:
        if kind not in PROFILES[self.target]:
            self.skipped.append(f"{what} ({kind})")
            return None
        return etree.SubElement(root, f"{{{BML_NS}}}{kind}", attrs)


def _speech(block: _Block, root: etree._Element, clip: Clip, start_s: float) -> None:
    assert isinstance(clip.content, SpeechContent)
    lay = layout(clip.content.markup)
    node = block.add(root, "speech", f"speech {clip.id}", id=clip.id, start=block.time(start_s))
    if node is None:
        return
    text = etree.SubElement(node, f"{{{BML_NS}}}text")
    last: etree._Element | None = None
    for i, word in enumerate(lay.words):
        before = [m for m in lay.markers if m.word == i and m.event is MarkerEvent.ON_START]
        after = [m for m in lay.markers if m.word == i and m.event is not MarkerEvent.ON_START]
        for m in before:
            last = etree.SubElement(text, f"{{{BML_NS}}}sync", id=m.name)
            last.tail = ""
        piece = (" " if i else "") + word.text
        if last is None:
            text.text = (text.text or "") + piece
        else:
            last.tail = (last.tail or "") + piece
        for m in after:
            last = etree.SubElement(text, f"{{{BML_NS}}}sync", id=m.name)
            last.tail = ""


def _gesture_stroke(content: GestureContent, start_s: float, duration_s: float) -> float:
    if content.motion:
        return start_s + content.motion[0].time.seconds(duration_s)
    return start_s + 0.5 * duration_s


def _animation(
    block: _Block, root: etree._Element, clip: Clip, start_s: float, end_s: float
) -> None:
    assert isinstance(clip.content, AnimationContent)
    name = clip.content.animation
    what = f"{name} {clip.id}"
    times = {"start": block.time(start_s), "end": block.time(end_s)}
    if name in HEAD:
        block.add(
            root, "head", what, id=clip.id, lexeme=HEAD[name], repetition=str(clip.loops), **times
        )
    elif name == "look_around":
        block.add(root, "gaze", what, id=clip.id, target="look_around", influence="HEAD", **times)
    elif name in POSTURE:
        node = block.add(root, "postureShift", what, id=clip.id, **times)
        if node is not None:
            etree.SubElement(node, f"{{{BML_NS}}}stance", type=POSTURE[name])
    elif name in GESTURE:
        stroke = block.time(0.5 * (start_s + end_s))
        block.add(root, "gesture", what, id=clip.id, lexeme=GESTURE[name], stroke=stroke, **times)
    else:
        block.skipped.append(f"{what} (no BML 1.0 behaviour)")


def _expressions(
    block: _Block, root: etree._Element, project: Project, schedule: Schedule, cid: str
) -> None:
    track = project.track(f"{cid}/{TrackKind.EXPRESSION.value}")
    keys = sorted(
        (schedule.key_times[(track.id, i)], k)
        for i, k in enumerate(track.keys)
        if (track.id, i) in schedule.key_times and isinstance(k, ExpressionKey)
    )
    for n, (t, key) in enumerate(keys):
        if key.weight <= 0.0:
            continue
        later = [t2 for t2, k2 in keys[n + 1 :] if k2.expression == key.expression]
        end = later[0] if later else max(schedule.duration_s, t)
        block.add(
            root,
            "faceLexeme",
            f"{key.expression.value} at {t:.2f} s",
            id=f"face{n + 1}",
            lexeme=FACE[key.expression.value],
            amount=f"{min(1.0, key.weight):.2f}",
            start=block.time(t),
            end=block.time(end),
        )


def _character(
    project: Project, schedule: Schedule, cid: str, target: str
) -> tuple[etree._Element, list[str]]:
    namespaces: dict[str | None, str] = {None: BML_NS}
    root = etree.Element(f"{{{BML_NS}}}bml", nsmap=namespaces, id=f"bml_{cid}", characterId=cid)  # type: ignore[arg-type]  # lxml takes None for the default namespace
    marks = [
        (t, f"{clip_id}:{name}")
        for clip_id, found in schedule.marks.items()
        if project.find_clip(clip_id)[0].character_id == cid
        for name, t in found.items()
    ]
    block = _Block(schedule, marks, target)
    for track in project.tracks_of(cid):
        for clip in track.clips:
            span = schedule.clip_ranges.get(clip.id)
            if span is None:
                continue
            if isinstance(clip.content, SpeechContent):
                _speech(block, root, clip, span.start_s)
            elif isinstance(clip.content, GestureContent):
                stroke = _gesture_stroke(clip.content, span.start_s, span.duration_s)
                block.add(
                    root, "gesture", f"gesture {clip.id}", id=clip.id, lexeme="BEAT",
                    mode=clip.content.handedness.value.upper(), start=block.time(span.start_s),
                    stroke=block.time(stroke), end=block.time(span.end_s),
                )  # fmt: skip
            elif isinstance(clip.content, AnimationContent):
                _animation(block, root, clip, span.start_s, span.end_s)
    _expressions(block, root, project, schedule, cid)
    return root, [f"{cid}: {target} does not play {s}; left out" for s in block.skipped]


def bml_document(project: Project, schedule: Schedule, target: str = "generic") -> BmlDocument:
    """Every character's behaviours as BML 1.0; warnings list what `target` cannot play."""
    if target not in PROFILES:
        raise ValueError(f"unknown BML target '{target}' (known: {', '.join(PROFILES)})")
    warnings: list[str] = []
    blocks = []
    for c in project.characters:
        block, skipped = _character(project, schedule, c.id, target)
        blocks.append(block)
        warnings += skipped
    if len(blocks) == 1:
        data = etree.tostring(blocks[0], pretty_print=True, xml_declaration=True, encoding="UTF-8")
    else:
        wrapper = etree.Element("bmlset", nsmap={"bml": BML_NS})
        wrapper.extend(blocks)
        data = etree.tostring(wrapper, pretty_print=True, xml_declaration=True, encoding="UTF-8")
    return BmlDocument(data, warnings)
