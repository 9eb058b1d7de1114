"""An EML gesture key as a body Motion: hand positions through arm IK, palm orientations
through the forearm and wrist, hand shapes on the fingers, sampled at `SAMPLE_RATE_HZ`.

Speaker coordinates are centimetres from the point midway between the two shoulder joints at
rest, on the paper's axes: x to the speaker's left, y up, z behind the speaker (the EML paper's
left-handed viewer frame, in which a palm axis of (0, 0, -1) faces the audience). So the Hello
World keys x=-7, y=45 (raise the right hand above the head) and then x=-15 (the hand moves to
the speaker's right) come out as the paper says. World coordinates are the studio's world metres
(Y up, right-handed), turned into the body frame by the character's position and heading. Palm
axes are in the same frame as the positions; see docs/gestures.md.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat
from studio.engine.hand_postures import hand_joints, mirror
from studio.engine.humanoid import Skeleton
from studio.engine.motion import KeyInterpolation, LoopMode, Motion, RotationCurve
from studio.gesture import ik
from studio.gesture.hand_shapes import blend_poses, key_pose
from studio.model.content import GestureContent
from studio.model.kinds import GestureCoords, Handedness
from studio.model.project import Character

Float = NDArray[np.float64]
SAMPLE_RATE_HZ = 30.0
"""How often the arm is solved between keys."""
_SPEAKER_AXES = np.array([1.0, 1.0, -1.0])
"""Paper (viewer) axes -> body axes: z behind the speaker is -Z of the figure."""


def speaker_origin(skeleton: Skeleton) -> Float:
    """The speaker frame's origin (3,) in the body frame: midway between the shoulders."""
    origin: Float = 0.5 * (skeleton.center("r_shoulder") + skeleton.center("l_shoulder"))
    return origin


def to_body(
    points: Float, coords: GestureCoords, skeleton: Skeleton, character: Character | None
) -> Float:
    """Positions (..., 3) of a gesture (speaker cm or world m) in the body frame, metres."""
    if coords is GestureCoords.SPEAKER:
        out: Float = speaker_origin(skeleton) + np.asarray(points) * _SPEAKER_AXES / 100.0
        return out
    root = skeleton.centers[0]
    place = np.zeros(3) if character is None else np.asarray(character.position, np.float64)
    heading = 0.0 if character is None else np.deg2rad(character.heading_deg)
    turn = quat.from_axis_angle((0.0, 1.0, 0.0), -heading)
    body: Float = root + quat.rotate(turn, np.asarray(points) - place - root)
    return body


def _axis_to_body(axes: Float, coords: GestureCoords, character: Character | None) -> Float:
    if coords is GestureCoords.SPEAKER:
        out: Float = axes * _SPEAKER_AXES
        return out
    heading = 0.0 if character is None else np.deg2rad(character.heading_deg)
    return quat.rotate(quat.from_axis_angle((0.0, 1.0, 0.0), -heading), axes)


def _ease(x: Float) -> Float:
    x = np.clip(x, 0.0, 1.0)
    out: Float = x * x * (3.0 - 2.0 * x)
    return out


def _key_index(times: Float, key_times: Float) -> tuple[NDArray[np.int64], Float]:
    """For each time, the key before it and how far (0..1) it is towards the next one."""
    i = np.clip(np.searchsorted(key_times, times, side="right") - 1, 0, len(key_times) - 1)
    j = np.minimum(i + 1, len(key_times) - 1)
    span = key_times[j] - key_times[i]
    u = np.where(span > 0, (times - key_times[i]) / np.where(span > 0, span, 1.0), 0.0)
    return i, np.clip(u, 0.0, 1.0)


def sample_times(content: GestureContent, duration_s: float) -> Float:
    """Sample times (T,) of one pass: a steady rate plus every key's own time, ascending."""
    steady = np.linspace(0.0, duration_s, max(2, int(np.ceil(duration_s * SAMPLE_RATE_HZ)) + 1))
    keys = [k.time.seconds(duration_s) for k in content.motion]
    keys += [k.time.seconds(duration_s) for k in content.palms]
    keys += [k.time.seconds(duration_s) for k in content.hand_shapes]
    extra = np.clip(np.asarray(keys, np.float64), 0.0, duration_s)
    return np.unique(np.round(np.concatenate([steady, extra]), 9))


class BodyKeys(NamedTuple):
    """A gesture's position and palm keys in the body frame, for the right arm."""

    motion_t: Float
    points_m: Float
    palm_t: Float
    palm_axes: Float
    palm_angles_deg: Float


def body_keys(
    content: GestureContent, duration_s: float, skeleton: Skeleton, character: Character | None
) -> BodyKeys:
    """The keys in the body frame; a left-hand key is mirrored onto the right arm."""
    coords = content.coords
    motion_t = np.array([k.time.seconds(duration_s) for k in content.motion])
    points = to_body(np.array([k.position for k in content.motion]), coords, skeleton, character)
    palm_t = np.array([k.time.seconds(duration_s) for k in content.palms])
    axes = _axis_to_body(np.array([k.axis for k in content.palms], float), coords, character)
    angles = np.array([k.angle_deg for k in content.palms], float)
    if content.handedness is Handedness.LEFT:
        points, axes, angles = ik.mirror_point(points), ik.mirror_point(axes), -angles
    return BodyKeys(motion_t, points.reshape(-1, 3), palm_t, axes.reshape(-1, 3), angles)


def _arm_samples(keys: BodyKeys, times: Float, chain: ik.ArmChain) -> tuple[Float, Float, Float]:
    """Shoulder, elbow, wrist local rotations (T, 4) of the right arm over the samples."""
    if len(keys.motion_t):
        key_t, points = keys.motion_t, keys.points_m
        i, u = _key_index(times, key_t)
        targets = points[i] + u[:, None] * (points[np.minimum(i + 1, len(key_t) - 1)] - points[i])
    else:
        key_t = np.zeros(1)
        rest_wrist = chain.shoulder_m + chain.upper_m + chain.fore_m
        targets = np.broadcast_to(rest_wrist, (len(times), 3))
    hand = None
    if len(keys.palm_t):
        frames = ik.hand_rotation(keys.palm_axes, keys.palm_angles_deg, "right")
        j, w = _key_index(times, keys.palm_t)
        hand = quat.slerp(frames[j], frames[np.minimum(j + 1, len(keys.palm_t) - 1)], w)
    pose = ik.reach(chain, targets, hand)
    # Before the first position key the arm comes from rest (the preparation phase).
    prep = _ease(times / key_t[0]) if key_t[0] > 0 else np.ones(len(times))
    rest = quat.identity((len(times),))
    shoulder, elbow, wrist = (quat.slerp(rest, q, prep) for q in pose[:3])
    return shoulder, elbow, wrist


def _finger_samples(content: GestureContent, times: Float, duration_s: float) -> dict[str, Float]:
    """Right-hand finger rotations (T, 4) per joint: shapes held, blended between keys."""
    joints = hand_joints("right")
    if not content.hand_shapes:
        return {}
    key_t = np.array([k.time.seconds(duration_s) for k in content.hand_shapes])
    poses = [key_pose(k, "right") for k in content.hand_shapes]
    i, u = _key_index(times, key_t)
    rest = {j: quat.identity() for j in joints}
    out: dict[str, Float] = {}
    for joint in joints:
        stack = np.stack([p[joint] for p in poses])
        after = np.minimum(i + 1, len(poses) - 1)
        out[joint] = quat.slerp(stack[i], stack[after], u)
    if key_t[0] > 0:
        prep = _ease(times / key_t[0])
        out = blend_poses({j: np.broadcast_to(rest[j], (len(times), 4)) for j in joints}, out, prep)
    return out


def _arm_joint_names(side: str) -> tuple[str, ...]:
    s = side[0]
    names = ("sternoclavicular", "acromioclavicular", "shoulder", "elbow", "wrist")
    return tuple(f"{s}_{n}" for n in names)


def _curves(rotations: Mapping[str, Float], times: Float) -> dict[str, RotationCurve]:
    return {
        j: RotationCurve(times, np.asarray(q, np.float64), KeyInterpolation.LINEAR)
        for j, q in rotations.items()
    }


def _for_side(right: Mapping[str, Float], side: str) -> dict[str, Float]:
    """Right-arm rotations as the `side` arm's: the same, or mirrored on the sagittal plane."""
    if side == "right":
        return dict(right)
    return {f"l{j[1:]}": mirror(q) for j, q in right.items()}


def gesture_to_motion(
    content: GestureContent,
    duration_s: float,
    skeleton: Skeleton,
    name: str = "gesture",
    character: Character | None = None,
) -> Motion:
    """The Motion (played once) that performs a gesture key over `duration_s` seconds.

    The right hand does the keys as written; `left` solves for the left arm by solving the
    sagittal mirror image for the right and mirroring it back (so a left key's x is where the
    left hand goes); `both` gives the dominant right hand the keys and the left the mirror
    image. The arm's joints (clavicles to wrist, and fingers) register at 2.
    """
    duration_s = max(float(duration_s), 1e-3)
    times = sample_times(content, duration_s)
    keys = body_keys(content, duration_s, skeleton, character)
    chain = ik.ArmChain.from_skeleton(skeleton, "right")
    shoulder, elbow, wrist = _arm_samples(keys, times, chain)
    clav = quat.identity((len(times),))
    names = _arm_joint_names("right")
    right: dict[str, Float] = dict(zip(names, (clav, clav, shoulder, elbow, wrist), strict=True))
    right.update(_finger_samples(content, times, duration_s))
    sides: Sequence[str] = {
        Handedness.RIGHT: ("right",),
        Handedness.LEFT: ("left",),
        Handedness.BOTH: ("right", "left"),
    }[content.handedness]
    rotations: dict[str, Float] = {}
    for side in sides:
        rotations.update(_for_side(right, side))
    rotations = {j: q for j, q in rotations.items() if skeleton.has(j)}
    return Motion(
        name=name,
        duration_s=duration_s,
        rotations=_curves(rotations, times),
        registration=dict.fromkeys(rotations, 2),
        loop=LoopMode.ONCE,
        repeatable=False,
        category="gesture",
        description=f"gesture key ({content.handedness.value} hand, {content.coords.value} coords)",
        loa=skeleton.loa,
        source="gesture",
    )
