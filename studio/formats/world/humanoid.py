"""The humanoids: each character's body sampled on the frame grid, and written as an H-Anim 1.1
Humanoid of Joint and Segment PROTO instances whose geometry is drawn from the skeleton.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from studio import __version__
from studio.engine.evaluate import Evaluator
from studio.engine.humanoid import Skeleton
from studio.formats.vrml_face import face_morph, write_face
from studio.formats.vrml_text import (
    Part,
    Writer,
    num,
    rotation_text,
    write_interpolator,
    write_shape,
)
from studio.formats.vrml_world import Float, HumanoidWorld, reduced, reduced_each
from studio.model.project import Character, Project

BONE_RADIUS_M = {
    "pelvis": 0.09, "spine": 0.1, "neck": 0.05, "head": 0.05, "left_arm": 0.045,
    "right_arm": 0.045, "left_leg": 0.065, "right_leg": 0.065, "left_hand": 0.01,
    "right_hand": 0.01,
}  # fmt: skip
"""A bone's radius, by the region of the joint it leads to."""
SEGMENT_NAMES = {
    "HumanoidRoot": "sacrum", "sacroiliac": "pelvis", "vl5": "l5", "skullbase": "skull",
    **{f"{s}_{j}": f"{s}_{g}" for s in "lr" for j, g in (
        ("hip", "thigh"), ("knee", "calf"), ("ankle", "hindfoot"), ("midtarsal", "middistal"),
        ("shoulder", "upperarm"), ("elbow", "forearm"), ("wrist", "hand"))},
}  # fmt: skip
"""H-Anim 1.1's segment names for the LOA1 joints; other joints' segments are JOINT_segment."""
HAND_SITES = ("l_metacarpal_pha2_pt", "r_metacarpal_pha2_pt", "skull_tip")
CHUNK_FRAMES = 300
"""Frames evaluated at once: a window of a long project has few clips playing."""


def humanoid_world(
    ev: Evaluator, character: Character, times: Float, prefix: str, project: Project
) -> HumanoidWorld:
    """One character's joint rotations, root translation and face, keyed on `times`."""
    kept, rot, root = sparse_pose(ev, character.id, times)
    # Between the kept frames the pose does not change, so reducing the kept frames gives the
    # keys reducing every frame would.
    rotations = dict(enumerate(reduced_each(times[kept], rot, 5)))
    translation = reduced(times[kept], root)
    face = face_morph(ev, character, float(times[-1]), project.settings.viseme_set)
    skeleton = ev.plans[character.id].skeleton
    return HumanoidWorld(
        character, prefix, skeleton, rotations, translation, face, root[_filled(kept, len(times))]
    )


def _busy(ev: Evaluator, character_id: str, times: Float) -> NDArray[np.bool_]:
    """The frames where some clip moves the character (outside them it holds still: a held
    posture, a finished turn and travel stay as they were)."""
    busy = np.zeros(len(times), bool)
    for p in ev.plans[character_id].clips:
        for start_s, end_s in p.moving_spans():
            lo = np.searchsorted(times, start_s - 1e-6, side="left")
            hi = np.searchsorted(times, end_s + 1e-6, side="right")
            busy[lo:hi] = True
    return busy


def _filled(kept: NDArray[np.int64], frames: int) -> NDArray[np.int64]:
    """For every frame, the index among `kept` of the last kept frame at or before it."""
    return np.searchsorted(kept, np.arange(frames), side="right") - 1


def sparse_pose(
    ev: Evaluator, character_id: str, times: Float
) -> tuple[NDArray[np.int64], Float, Float]:
    """The frames worth sampling (K,) (every frame a clip plays, and the first and last of each
    still stretch), and the local rotations (K, J, 4) and root translation (K, 3) there."""
    busy = _busy(ev, character_id, times)
    kept = np.flatnonzero(busy | _run_edges(~busy))
    # Runs of busy frames in windows (a window has few clips playing), then the still ones.
    pieces = np.split(kept, np.flatnonzero(np.diff(kept) > 1) + 1)
    batches = [r[i : i + CHUNK_FRAMES] for r in pieces if busy[r].any()
               for i in range(0, len(r), CHUNK_FRAMES)]  # fmt: skip
    stills = [r for r in pieces if not busy[r].any()]
    if stills:
        batches.append(np.concatenate(stills))  # the rest pose: one evaluation for them all
    joints = len(ev.plans[character_id].skeleton)
    rotations, roots = np.empty((len(kept), joints, 4)), np.empty((len(kept), 3))
    for frames in batches:
        pose = ev.pose(character_id, times[frames])
        at = np.searchsorted(kept, frames)
        rotations[at], roots[at] = pose.rotations, pose.root_translation
    return kept, rotations, roots


def _run_edges(still: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """The first and last frame of each run of still frames (and the first and last frame)."""
    edges = np.zeros(len(still), bool)
    if len(still):
        edges[0] = edges[-1] = True
        edges[1:] |= still[1:] & ~still[:-1]
        edges[:-1] |= still[:-1] & ~still[1:]
    return edges


def sampled_pose(ev: Evaluator, character_id: str, times: Float) -> tuple[Float, Float]:
    """Local rotations (F, J, 4) and root translation (F, 3) at every one of `times`."""
    kept, rotations, roots = sparse_pose(ev, character_id, times)
    fill = _filled(kept, len(times))
    return rotations[fill], roots[fill]


def _along(a: Float, b: Float) -> Float:
    """The VRML rotation turning +Y onto the direction a -> b."""
    d = (b - a) / max(float(np.linalg.norm(b - a)), 1e-9)
    axis = np.cross([0.0, 1.0, 0.0], d)
    angle = float(np.arccos(np.clip(d[1], -1.0, 1.0)))
    if np.linalg.norm(axis) < 1e-9:
        axis = np.array([1.0, 0.0, 0.0])
    return np.array([*(axis / np.linalg.norm(axis)), angle])


def body_parts(skeleton: Skeleton, j: int) -> list[Part]:
    """Capsule-ish bones from joint `j` to each child, a ball at the joint, a head, hands."""
    name, c = skeleton.names[j], skeleton.centers[j]
    s = skeleton.scale
    parts = []
    kids = [k for k in range(len(skeleton)) if skeleton.parents[k] == j]
    radius = BONE_RADIUS_M[skeleton.regions[j]] * s
    parts.append(Part("sphere", (radius,), c, np.array([0.0, 0.0, 1.0, 0.0])))
    for k in kids:
        end = skeleton.centers[k]
        length = float(np.linalg.norm(end - c))
        if length > 0.01 * s and name != "skullbase":
            r = BONE_RADIUS_M[skeleton.regions[k]] * s
            parts.append(Part("cylinder", (r, length), (c + end) / 2, _along(c, end)))
    if name == "skullbase":
        head = c + np.array([0.0, 0.012, -0.03]) * s
        size = (0.074 * s, 0.118 * s, 0.08 * s)
        parts.append(Part("ellipsoid", size, head, np.array([0.0, 0.0, 1.0, 0.0])))
    if name.endswith("_wrist") and not kids:
        elbow = skeleton.centers[skeleton.parents[j]]
        d = (c - elbow) / np.linalg.norm(c - elbow)
        size = (0.08 * s, 0.17 * s, 0.03 * s)
        parts.append(Part("box", size, c + d * 0.085 * s, _along(elbow, c)))
    if name.endswith("_midtarsal") and not kids:
        parts.append(Part("box", (0.09 * s, 0.05 * s, 0.16 * s), c + np.array([0, -0.02, 0.06]) * s,
                          np.array([0.0, 0.0, 1.0, 0.0])))  # fmt: skip
    return parts


def joint_def(h: HumanoidWorld, j: int) -> str:
    """The DEF name of joint `j` (`hanim_l_knee`, prefixed when there are several characters)."""
    return f"{h.prefix}hanim_{h.skeleton.names[j]}"


def _joint(w: Writer, h: HumanoidWorld, j: int, kids: dict[int, list[int]]) -> None:
    sk = h.skeleton
    name = sk.names[j]
    w.open(f"DEF {joint_def(h, j)} Joint {{")
    w.line(f'name "{name}"')
    w.line(f"center {num(sk.centers[j])}")
    first = h.rotations[j].first
    if abs(first[3]) < 1.0:
        w.line(f"rotation {rotation_text(first)}")
    if j == 0:
        w.line(f"translation {num(h.root_translation.first - sk.centers[0] * 0)}")
    w.open("children [")
    segment = SEGMENT_NAMES.get(name, f"{name}_segment")
    w.open(f"DEF {joint_def(h, j)}_segment Segment {{")
    w.line(f'name "{segment}"')
    w.open("children [")
    for part in body_parts(sk, j):
        write_shape(w, part, f"{h.prefix}skin")
    if name == "skullbase":
        write_face(w, h)
    w.close("]")
    w.close()
    for k in kids.get(j, []):
        _joint(w, h, k, kids)
    w.close("]")
    w.close()


def write_humanoid(w: Writer, h: HumanoidWorld) -> None:
    """The character's Humanoid: its Joint tree, then the joints and segments USEd."""
    sk = h.skeleton
    kids: dict[int, list[int]] = {}
    for k in range(1, len(sk)):
        kids.setdefault(int(sk.parents[k]), []).append(k)
    w.open(f"DEF {h.prefix}hanim_humanoid Humanoid {{")
    w.line(f'name "{h.character.name}"')
    w.line('version "1.1"')
    w.line(f'info [ "humanoidVersion=1.1" "LOA={sk.loa}" "exported by studio {__version__}" ]')
    w.open("skeleton [")
    _joint(w, h, 0, kids)
    w.close("]")
    w.block("joints", (f"USE {joint_def(h, j)}" for j in range(len(sk))))
    w.block("segments", (f"USE {joint_def(h, j)}_segment" for j in range(len(sk))))
    w.close()


def write_body_animations(w: Writer, h: HumanoidWorld, d: float, routes: list[str]) -> None:
    """An OrientationInterpolator per moving joint, a PositionInterpolator for a moving root."""
    for j, curve in h.rotations.items():
        if curve.animated:
            jd = joint_def(h, j)
            write_interpolator(
                w, "Orientation", f"{jd}_rotation", curve, d, routes, f"{jd}.set_rotation"
            )
    if h.root_translation.animated:
        jd = joint_def(h, 0)
        write_interpolator(
            w,
            "Position",
            f"{jd}_translation",
            h.root_translation,
            d,
            routes,
            f"{jd}.set_translation",
        )
