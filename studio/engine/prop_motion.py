"""Where each prop is at a time: at its place, in a hand after a pick-up, where it was let go.

The grasp events, who may take a prop from whom, and where a set-down comes to rest are in
docs/props.md ("Where each prop is").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.grasp import HeldProp, attach, pick_up
from studio.engine.hand_postures import posture
from studio.engine.humanoid import PoseResult, Skeleton
from studio.engine.motion import Motion
from studio.engine.props import PropEntry, RigidTransform, catalogue, rest_transform
from studio.engine.sites import site_position
from studio.model.content import AnimationContent
from studio.model.project import Prop

Float = NDArray[np.float64]

GRASP_EVENTS: dict[str, tuple[str, float]] = {
    "pick_up": ("attach", 0.55),
    "drink": ("attach", 0.1),
    "put_down": ("release", 0.6),
    "put_on": ("release", 0.5625),
    "give": ("release", 0.7),
    "throw": ("release", 0.5),
    "take": ("attach", 0.525),
    "receive": ("attach", 0.5),
}
"""Animation -> (what its hand does to the clip's prop, at which fraction of the clip)."""

SET_DOWN = ("put_down", "put_on")
"""Releases that set the prop down on what is under it: put_down reaches the floor, put_on a
table-high top (the composer picks the one whose hand gets nearest the surface)."""
SUPPORT_MARGIN_M = 0.15
"""A base let go this close outside a top's edge still lands on it, pushed inside."""
SUPPORT_TOLERANCE_M = 0.10
"""A base let go this far below a top (the hand pressed it down) still rests on it."""


class PropPlace(NamedTuple):
    """A prop at one time: its world transform, and the character holding it (None: lying)."""

    transform: RigidTransform
    held_by: str | None


@dataclass(frozen=True)
class PropEvent:
    time_s: float
    prop_id: str
    character: str
    action: str  # "attach" or "release"
    animation: str = ""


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
                        content.animation,
                    )
                )
    return sorted(events, key=lambda e: e.time_s)


def release_point(motion: Motion, skeleton: Skeleton, hand: str = "right") -> Float:
    """Where a releasing motion's grip site lets go when it plays alone: (3,) m in the figure's
    frame from the ground point it starts on (+Z ahead, +X its left)."""
    event = GRASP_EVENTS.get(motion.name)
    if event is None or event[0] != "release":
        raise ValueError(f"{motion.name!r} lets nothing go")
    return grip_point(motion, skeleton, event[1] * motion.duration_s, hand)


def grip_point(motion: Motion, skeleton: Skeleton, time_s: float, hand: str = "right") -> Float:
    """Where `motion`, played alone on `skeleton`, has `hand`'s grip site at `time_s`: (3,) m in
    the figure's frame from the ground point it starts on."""
    rotations, translation = motion.sample(np.array([time_s]))
    local = skeleton.rest_rotations((1,))
    for m, joint in enumerate(motion.joints):
        if skeleton.has(joint):
            local[:, skeleton.index(joint)] = rotations[:, m]
    root = None
    if translation is not None:
        root = translation - motion.sample(np.zeros(1))[1]
    site = posture("grip").site_for(hand)
    assert site is not None  # the grip posture holds at metacarpal_pha2
    point: Float = site_position(skeleton, skeleton.global_transforms(local, root), site)[0]
    return point


def _rest(prop: Prop) -> RigidTransform:
    return rest_transform(prop)


def _entry(prop: Prop) -> PropEntry | None:
    return catalogue().resolve(prop.kind).entry if prop.kind in catalogue() else None


def _hand_frame(ev: Evaluator, character: str, t: float) -> tuple[Skeleton, PoseResult]:
    pose = ev.pose(character, t)
    skeleton = pose.skeleton
    return skeleton, skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])


def _held(ev: Evaluator, prop: Prop, where: RigidTransform, character: str, t: float) -> HeldProp:
    """`prop`, now at `where`, taken into `character`'s right hand at time `t`."""
    skeleton, posed = _hand_frame(ev, character, t)
    entry = _entry(prop)
    if entry is not None and "pick_up" in entry.purposes():
        return pick_up(prop, entry, where, skeleton, posed, character=character, hand="right")
    site = posture("grip").site_for("right")
    assert site is not None
    return attach(prop, site, character=character)


def _upright(rotation: Float) -> Float:
    """The turn about +Y of `rotation`: its heading, with tilt dropped."""
    front = quat.rotate(rotation, np.array([0.0, 0.0, 1.0]))
    if math.hypot(front[0], front[2]) < 1e-6:
        left = quat.rotate(rotation, np.array([1.0, 0.0, 0.0]))
        yaw = math.atan2(-left[2], left[0])
    else:
        yaw = math.atan2(front[0], front[2])
    return quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), yaw)


def resting_place(
    prop: Prop, let_go: RigidTransform, lying: dict[str, tuple[Prop, RigidTransform]]
) -> RigidTransform:
    """Where `prop`, let go at `let_go`, comes to rest: on the highest top under its base among
    the props `lying` (id -> prop, transform), else on the floor; upright, keeping its heading."""
    origin = np.asarray(let_go.translation, np.float64)
    entry = _entry(prop)
    inset = entry.base_radius_m if entry is not None else 0.0
    best = np.array([origin[0], 0.0, origin[2]])
    for other, where in lying.values():
        other_entry = _entry(other)
        top = other_entry.top_surface() if other_entry is not None else None
        if top is None or other.id == prop.id:
            continue
        local = where.inverse().apply(origin)
        height = float(where.apply([0.0, top.height_m, 0.0])[1])
        if height <= best[1] or origin[1] < height - SUPPORT_TOLERANCE_M:
            continue
        if not top.covers(local, SUPPORT_MARGIN_M):
            continue
        x, z = top.clamp(local, inset)
        best = where.apply([x, top.height_m, z])
    return RigidTransform(_upright(let_go.rotation), best)


def prop_places(ev: Evaluator, t: float) -> dict[str, PropPlace]:
    """Every prop's world transform at project time `t`, and who holds it.

    The events up to `t` are played in time order over all props at once, so a prop set down
    finds the others where they lie at that moment.
    """
    props = {p.id: p for p in ev.project.props}
    lying = {p.id: _rest(p) for p in ev.project.props}
    held: dict[str, HeldProp] = {}
    for e in prop_events(ev):
        prop = props.get(e.prop_id)
        if e.time_s > t or prop is None:
            continue
        if e.action == "attach":
            now = held.get(prop.id)
            where = lying[prop.id] if now is None else _carried(ev, now, e.time_s)
            held[prop.id] = _held(ev, prop, where, e.character, e.time_s)
            continue
        hand = held.get(prop.id)
        if hand is None or hand.character != e.character:
            continue  # nothing in this hand to let go: it lies, or someone else took it
        del held[prop.id]
        let_go = _carried(ev, hand, e.time_s)
        if e.animation in SET_DOWN:
            others = {k: (props[k], v) for k, v in lying.items() if k not in held}
            let_go = resting_place(prop, let_go, others)
        lying[prop.id] = let_go
    out = {}
    for ident, where in lying.items():
        hand = held.get(ident)
        if hand is None:
            out[ident] = PropPlace(where, None)
        else:
            out[ident] = PropPlace(_carried(ev, hand, t), hand.character)
    return out


def _carried(ev: Evaluator, hand: HeldProp, t: float) -> RigidTransform:
    """The world transform of a held prop at time `t`: on its hand site, as the hand moves."""
    skeleton, posed = _hand_frame(ev, hand.character, t)
    return hand.transforms(skeleton, posed)


def prop_transforms(ev: Evaluator, t: float) -> dict[str, RigidTransform]:
    """Every prop's world transform at project time `t` (`prop_places` without the holders)."""
    return {ident: place.transform for ident, place in prop_places(ev, t).items()}
