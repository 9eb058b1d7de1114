"""Crouching to the floor with the feet flat: legs whose knees open sideways (so the trunk can
lean down between them), an arm whose hand arrives turned as it will carry, and a head that
looks at what the hand goes for.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.humanoid import PoseResult
from studio.engine.limits import standard_limits, to_euler
from studio.engine.sites import site_position

from .curves import tracks_from_keys
from .rig import SK, Float, Pose
from .solve import planted_root, reach
from .spec import Spec

GRIP_SITE = "r_metacarpal_pha2_pt"
"""The right hand's grip site (studio/data/hand_postures.json): where a held prop's grasp site
rides."""
Angles = tuple[float, float, float]
PELVIS = ("HumanoidRoot", "sacroiliac")
LEG_JOINTS = tuple(f"{s}_{j}" for s in "lr" for j in ("hip", "knee", "ankle"))


def pose_of(pose: Pose) -> PoseResult:
    """One frame of `pose` with its root planted (the left ankle where it stands at rest)."""
    names = list(pose) or ["HumanoidRoot"]
    euler = np.array([[pose.get(n, (0.0, 0.0, 0.0)) for n in names]], float)
    local = SK.rest_rotations((1,))
    local[:, [SK.index(n) for n in names]] = quat.from_euler(euler, "XYZ")
    return SK.global_transforms(local, planted_root(names, euler))


def _angles(q: Float) -> Angles:
    x, y, z = (round(float(v), 3) + 0.0 for v in to_euler(q, "XYZ"))
    return (x, y, z)


def _clamped(joint: str, angles: Sequence[float], inset_deg: float = 0.0) -> Angles:
    """`angles` clamped into the joint's limits, `inset_deg` inside them."""
    lim = standard_limits()[joint]
    x, y, z = (
        float(np.clip(a, lo + inset_deg, hi - inset_deg))
        for a, lo, hi in zip(angles, lim.low_deg, lim.high_deg, strict=True)
    )
    return (x, y, z)


def _overshoot(joint: str, angles: Float) -> Float:
    """How far `angles` (..., 3) lie outside the joint's limits, in parts of each range; 0 in."""
    lim = standard_limits()[joint]
    lo, hi = np.array(lim.low_deg), np.array(lim.high_deg)
    out: Float = np.max(np.maximum(lo - angles, angles - hi) / (hi - lo), axis=-1).clip(0.0)
    return out


def open_knees(pelvis: Pose, hip_deg: float, knee_deg: float, swivel_deg: float) -> Pose:
    """`pelvis` (HumanoidRoot and sacroiliac rotations) with both legs flexed by `hip_deg`
    (-: thigh forward) and `knee_deg`, then turned out by `swivel_deg` about the line from hip
    to ankle, the feet flat where they stood.

    Turning a leg about that line moves its knee outward and neither its ankle nor its hip, so
    the root that plants the left ankle keeps the right one planted too. The ankle takes the
    turn back, helped by the tibia's own twist, which spares the ankle's small side ranges.
    """
    pitch = sum(pelvis.get(j, (0.0, 0.0, 0.0))[0] for j in PELVIS)
    out = dict(pelvis)
    for s in "lr":
        out[f"{s}_hip"] = (hip_deg, 0.0, 0.0)
        out[f"{s}_knee"] = (knee_deg, 0.0, 0.0)
        out[f"{s}_ankle"] = (-(pitch + hip_deg + knee_deg), 0.0, 0.0)
    posed = pose_of(out)
    world = posed.global_rotations[0]
    at = posed.joint_positions[0]
    pelvis_q = world[SK.index("sacroiliac")]
    for s, outward in (("l", 1.0), ("r", -1.0)):
        hip, knee, ankle = (at[SK.index(f"{s}_{j}")] for j in ("hip", "knee", "ankle"))
        axis = (ankle - hip) / np.linalg.norm(ankle - hip)
        # The sense of turn that takes this knee (ahead of the line) towards the figure's side.
        sense = outward * float(np.sign(np.cross(axis, knee - hip)[0]))
        turn = quat.from_axis_angle(axis, np.deg2rad(swivel_deg) * sense)
        thigh = quat.multiply(turn, world[SK.index(f"{s}_hip")])
        # The tibia's twist turns the shank about its own line, knee to ankle: the ankle stays.
        # Of the twists the knee allows, the one that leaves the ankle least turned sideways.
        shin = SK.center(f"{s}_ankle") - SK.center(f"{s}_knee")
        twists = np.deg2rad(np.linspace(-15.0, 15.0, 301))
        knee_q = quat.multiply(
            quat.from_euler(np.array([knee_deg, 0.0, 0.0]), "XYZ"),
            quat.from_axis_angle(shin / np.linalg.norm(shin), twists),
        )
        knee_a = to_euler(knee_q, "XYZ")
        ankle_a = to_euler(quat.conjugate(quat.multiply(thigh, knee_q)), "XYZ")
        cost = np.maximum(_overshoot(f"{s}_knee", knee_a), _overshoot(f"{s}_ankle", ankle_a))
        best = int(np.argmin(cost + np.abs(ankle_a[:, 1]) / 1000))
        out[f"{s}_hip"] = _angles(quat.multiply(quat.conjugate(pelvis_q), thigh))
        out[f"{s}_knee"] = _angles(knee_q[best])
        out[f"{s}_ankle"] = _angles(quat.conjugate(quat.multiply(thigh, knee_q[best])))
    return out


def hand_turn(pose: Pose) -> Float:
    """The right hand's world rotation (4,) in `pose`."""
    return np.asarray(pose_of(pose).global_rotations[0, SK.index("r_wrist")])


def reach_turned(body: Pose, grip_m: Sequence[float], turn: Float) -> Pose:
    """The right arm (shoulder, elbow, wrist) that puts the grip site of `body` on `grip_m` (m,
    from the planted ground point) with the hand turned `turn` (world), as near as the joints
    allow: the elbow's pronation and the wrist share the turn the forearm leaves."""
    rest = pose_of({})
    offset = site_position(SK, rest, GRIP_SITE)[0] - rest.joint_positions[0, SK.index("r_wrist")]
    wrist = np.asarray(grip_m, float) - quat.rotate(turn, offset)
    drop = pose_of(body).joint_positions[0, 0] - SK.center("HumanoidRoot")
    arm = reach(dict(body), "r", tuple(wrist - drop))

    def fitted(pronation: float) -> tuple[float, Pose]:
        """The arm pronated so, its wrist taking the rest: how far from the turn, and the arm."""
        trial = {**arm, "r_elbow": (arm["r_elbow"][0], pronation, 0.0)}
        forearm = pose_of(trial).global_rotations[0, SK.index("r_elbow")]
        w = _angles(quat.multiply(quat.conjugate(forearm), turn))
        cost = 10 * float(_overshoot("r_wrist", np.array(w))) + float(np.abs(w).sum()) / 300
        return cost, {**trial, "r_wrist": _clamped("r_wrist", w, inset_deg=1.0)}

    # Every 10° over the forearm's range of pronation, then every degree round the best.
    coarse = min(range(-90, 91, 10), key=lambda p: fitted(p)[0])
    fine = range(max(-90, coarse - 9), min(90, coarse + 9) + 1)
    _, best = min((fitted(p) for p in fine), key=lambda c: c[0])
    return {k: v for k, v in best.items() if k.startswith("r_")}


def look_at(body: Pose, target_m: Sequence[float]) -> Angles:
    """The skullbase nod that turns the face of `body` up or down to `target_m` (m)."""
    posed = pose_of({**body, "skullbase": (0.0, 0.0, 0.0)})
    head = posed.global_rotations[0, SK.index("skullbase")]
    eye = posed.joint_positions[0, SK.index("skullbase")]
    seen = quat.rotate(quat.conjugate(head), np.asarray(target_m, float) - eye)
    nod = float(np.degrees(np.arctan2(-seen[1], seen[2])))
    return _clamped("skullbase", (round(nod, 2), 0.0, 0.0))


def open_knees_keyed(spec: Spec, keys: Sequence[tuple[float, Angles]]) -> Spec:
    """`spec` with its legs rebuilt by `open_knees` on every key time, from (hip, knee, swivel)
    degrees keyed at `keys` and interpolated as the tracks are, on the pelvis its HumanoidRoot
    and sacroiliac tracks give. Leg angles interpolated one by one would let the ankles stray
    between keys (the feet would slide); rebuilt, every frame keeps them planted and flat."""
    legs = tracks_from_keys([(t, {"legs": p}) for t, p in keys], spec.t, False)["legs"]
    for i, (hip, knee, swivel) in enumerate(legs):
        pelvis: Pose = {}
        for j in PELVIS:
            x, y, z = (float(v) for v in spec.tracks[j][i])
            pelvis[j] = (x, y, z)
        rebuilt = open_knees(pelvis, float(hip), float(knee), float(swivel))
        for j in LEG_JOINTS:
            spec.tracks.setdefault(j, np.zeros((len(spec.t), 3)))[i] = rebuilt[j]
    return spec
