"""The humanoids in VRML97: each character an H-Anim 1.1 Humanoid of Joint and Segment PROTO
instances whose geometry is drawn from the skeleton, and the interpolators of its motion."""

from __future__ import annotations

from studio import __version__
from studio.engine.humanoid import Skeleton
from studio.formats.world import looks
from studio.formats.world.records import HumanoidWorld
from studio.formats.write.vrml97.face import write_face
from studio.formats.write.vrml97.text import (
    Writer,
    num,
    rotation_text,
    write_appearance,
    write_interpolator,
)

SEGMENT_NAMES = {
    "HumanoidRoot": "sacrum", "sacroiliac": "pelvis", "vl5": "l5", "skullbase": "skull",
    **{f"{s}_{j}": f"{s}_{g}" for s in "lr" for j, g in (
        ("hip", "thigh"), ("knee", "calf"), ("ankle", "hindfoot"), ("midtarsal", "middistal"),
        ("shoulder", "upperarm"), ("elbow", "forearm"), ("wrist", "hand"))},
}  # fmt: skip
"""H-Anim 1.1's segment names for the LOA1 joints; other joints' segments are JOINT_segment."""


HAND_SITES = ("l_metacarpal_pha2_pt", "r_metacarpal_pha2_pt", "skull_tip")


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
    shirt = looks.SHIRTS[h.index % len(looks.SHIRTS)]
    names = looks.figure_looks(shirt)
    for piece in looks.dress(sk, shirt):
        if piece.joint == j:
            write_piece(w, piece, sk, f"{h.prefix}{names[piece.color]}")
    if name == "skullbase":
        write_face(w, h)
    w.close("]")
    w.close()
    for k in kids.get(j, []):
        _joint(w, h, k, kids)
    w.close("]")
    w.close()


def _unit(w: Writer, look: str, color: looks.Color, geometry: str, kind: str) -> None:
    """A unit shape (ball, tube) in one look: DEF'd on its first use, USEd after."""
    name = f"{look}_{kind}"
    if name in w.defined:
        w.line(f"children USE {name}")
        return
    w.defined.add(name)
    w.open(f"children DEF {name} Shape {{")
    write_appearance(w, look, color)
    w.line(f"geometry {geometry}")
    w.close()


def write_piece(w: Writer, piece: looks.Piece, skeleton: Skeleton, look: str) -> None:
    """One piece of the figure's dress (looks.dress) in its look, at rest in world axes: a
    capsule as two half-balls and a tube between them, or a box."""
    centre, rotation = looks.piece_pose(piece, skeleton)
    rx, ry, rz, length = piece.scale_len
    w.open("Transform {")
    w.line(f"translation {num(centre)}")
    if rotation[3] != 0.0:
        w.line(f"rotation {num(rotation)}")
    if piece.shape == "box":
        w.open("children Shape {")
        write_appearance(w, look, piece.color)
        w.line(f"geometry Box {{ size {num([rx, ry, rz])} }}")
        w.close()
        w.close()
        return
    w.open("children [")
    ends = [0.0, length] if length > 1e-4 else [0.0]
    for y in ends:
        w.open(f"Transform {{ translation 0 {num([y])} 0 scale {num([rx, ry, rz])}")
        _unit(w, look, piece.color, "Sphere { radius 1 }", "ball")
        w.close()
    if length > 1e-4:
        w.open(f"Transform {{ translation 0 {num([length / 2])} 0 scale {num([rx, length, rz])}")
        _unit(w, look, piece.color, "Cylinder { radius 1 height 1 top FALSE bottom FALSE }", "tube")
        w.close()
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
