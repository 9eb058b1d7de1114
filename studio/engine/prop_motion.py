"""Where each prop is at a time: at its place, in a hand after a pick-up, where it was let go.

A body clip whose `prop` names a prop acts on it. `GRASP_EVENTS` says, per library animation,
at which fraction of the clip the hand takes the prop (`attach`: pick_up, and drink, which
lifts a cup it was given) or lets it go (`release`: put_down, give, throw). From an attach on,
the prop is a `HeldProp` on the hand site of the posture its catalogue entry names for the
purpose, keeping the turn it had relative to the hand; after a release it stays where the hand
left it. Props the catalogue does not know are held at the hand site as they are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.grasp import HeldProp, attach, pick_up, site_transform
from studio.engine.hand_postures import posture
from studio.engine.humanoid import PoseResult, Skeleton
from studio.engine.props import RigidTransform, catalogue
from studio.model.content import AnimationContent
from studio.model.project import Prop

GRASP_EVENTS: dict[str, tuple[str, float]] = {
    "pick_up": ("attach", 0.55),
    "drink": ("attach", 0.1),
    "put_down": ("release", 0.6),
    "give": ("release", 0.7),
    "throw": ("release", 0.5),
}
"""Animation -> (what its hand does to the clip's prop, at which fraction of the clip)."""


@dataclass(frozen=True)
class PropEvent:
    time_s: float
    prop_id: str
    character: str
    action: str  # "attach" or "release"


def prop_events(ev: Evaluator) -> list[PropEvent]:
    """Every attach and release in the project, in time order."""
    events = []
    for character in ev.project.characters:
        for track in ev.project.tracks_of(character.id):
            for clip in track.clips:
                content = clip.content
                if not isinstance(content, AnimationContent) or content.prop is None:
                    continue
                event = GRASP_EVENTS.get(content.animation)
                span = ev.schedule.clip_ranges.get(clip.id)
                if event is None or span is None:
                    continue
                action, fraction = event
                events.append(
                    PropEvent(
                        span.start_s + fraction * span.duration_s,
                        content.prop,
                        character.id,
                        action,
                    )
                )
    return sorted(events, key=lambda e: e.time_s)


def _rest(prop: Prop) -> RigidTransform:
    return RigidTransform.of(quat.identity(), np.asarray(prop.position, np.float64))


def _hand_frame(ev: Evaluator, character: str, t: float) -> tuple[Skeleton, PoseResult]:
    pose = ev.pose(character, t)
    skeleton = pose.skeleton
    return skeleton, skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])


def _held(ev: Evaluator, prop: Prop, where: RigidTransform, e: PropEvent) -> HeldProp:
    skeleton, posed = _hand_frame(ev, e.character, e.time_s)
    entry = catalogue().resolve(prop.kind).entry if prop.kind in catalogue() else None
    if entry is not None and "pick_up" in entry.purposes():
        return pick_up(prop, entry, where, skeleton, posed, character=e.character, hand="right")
    site = posture("grip").site_for("right")
    assert site is not None
    return attach(prop, site, character=e.character)


def prop_transforms(ev: Evaluator, t: float) -> dict[str, RigidTransform]:
    """Every prop's world transform at project time `t`."""
    out = {}
    events = prop_events(ev)
    for prop in ev.project.props:
        where = _rest(prop)
        held: HeldProp | None = None
        for e in (e for e in events if e.prop_id == prop.id and e.time_s <= t):
            if e.action == "attach":
                held = _held(ev, prop, where, e)
            elif held is not None:
                skeleton, posed = _hand_frame(ev, held.character, e.time_s)
                where = site_transform(skeleton, posed, held.site).compose(held.offset)
                held = None
        if held is not None:
            skeleton, posed = _hand_frame(ev, held.character, t)
            where = held.transforms(skeleton, posed)
        out[prop.id] = where
    return out
