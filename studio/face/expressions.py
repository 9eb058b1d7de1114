"""Group parameters of the face: visemes and expressions as weights over atomic parameters, and
the rule that mixes a mouth that speaks with a face that feels (per face region; the rule is in
docs/face.md, "How visemes and expressions combine").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import numpy.typing as npt

from studio.model.kinds import Expression

Floats = npt.NDArray[np.float64]


class FaceRegion(StrEnum):
    """The region of the face an atomic parameter of the face model moves."""

    UPPER_FACE = "upper_face"
    MOUTH = "mouth"
    LIP_SHAPE = "lip_shape"


def _sided(name: str) -> tuple[str, str]:
    return f"{name}_l", f"{name}_r"


_UPPER = [
    *_sided("brow_inner_raise"),
    *_sided("brow_outer_raise"),
    *_sided("brow_lower"),
    *_sided("brow_squeeze"),
    *_sided("upper_lid_raise"),
    *_sided("lid_close"),
    *_sided("cheek_raise"),
    "nose_wrinkle",
    "gaze_left",
    "gaze_right",
    "gaze_up",
    "gaze_down",
]
_MOUTH = ["jaw_open", "upper_lip_raise", "lower_lip_depress", "lips_press", "lower_lip_tuck"]
_LIPS = [*_sided("lip_corner_pull"), *_sided("lip_corner_depress"), "lip_stretch", "lip_pucker"]

ATOMIC_PARTS: dict[str, FaceRegion] = {
    **{n: FaceRegion.UPPER_FACE for n in _UPPER},
    **{n: FaceRegion.MOUTH for n in _MOUTH},
    **{n: FaceRegion.LIP_SHAPE for n in _LIPS},
}
"""Every atomic parameter of the face model and the part of the face it moves."""

Pose = dict[str, float]
"""A group parameter: atomic parameter -> weight (0..1)."""


def _both(name: str, w: float) -> Pose:
    left, right = _sided(name)
    return {left: w, right: w}


# CONFUCIUS Table 6 (the MPEG-4 textual descriptions), one pose per expression.
EXPRESSION_DESCRIPTIONS: dict[Expression, str] = {
    Expression.JOY: "The eyebrows are relaxed. The mouth is open and the mouth corners pulled "
    "back toward the ears.",
    Expression.SADNESS: "The inner eyebrows are bent upward. The eyes are slightly closed. "
    "The mouth is relaxed.",
    Expression.ANGER: "The inner eyebrows are pulled downward and together. The eyes are wide "
    "open. The lips are pressed against each other or opened to expose the teeth.",
    Expression.FEAR: "The eyebrows are raised and pulled together. The inner eyebrows are bent "
    "upward. The eyes are tense and alert.",
    Expression.DISGUST: "The eyebrows and eyelids are relaxed. The upper lip is raised and "
    "curled, often asymmetrically.",
    Expression.SURPRISE: "The eyebrows are raised. The upper eyelids are wide open, the lower "
    "relaxed. The jaw is opened.",
}

EXPRESSION_POSES: dict[Expression, Pose] = {
    Expression.JOY: {
        **_both("lip_corner_pull", 0.9),
        **_both("cheek_raise", 0.6),
        "jaw_open": 0.1,
        "lip_stretch": 0.2,
    },
    Expression.SADNESS: {
        **_both("brow_inner_raise", 0.8),
        **_both("brow_squeeze", 0.3),
        **_both("lid_close", 0.3),
        **_both("lip_corner_depress", 0.6),
    },
    Expression.ANGER: {
        **_both("brow_lower", 0.9),
        **_both("brow_squeeze", 0.8),
        **_both("upper_lid_raise", 0.6),
        "lips_press": 0.8,
    },
    Expression.FEAR: {
        **_both("brow_inner_raise", 1.0),
        **_both("brow_outer_raise", 0.6),
        **_both("brow_squeeze", 0.6),
        **_both("upper_lid_raise", 0.8),
        "lip_stretch": 0.4,
        "jaw_open": 0.1,
    },
    Expression.DISGUST: {
        "upper_lip_raise": 0.8,
        "nose_wrinkle": 0.8,
        "lip_corner_depress_l": 0.3,  # "often asymmetrically"
        "lid_close_l": 0.1,
        "lid_close_r": 0.1,
    },
    Expression.SURPRISE: {
        **_both("brow_inner_raise", 1.0),
        **_both("brow_outer_raise", 1.0),
        **_both("upper_lid_raise", 0.9),
        "jaw_open": 0.6,
    },
}

# Each viseme of each set (studio.face.visemes). "a" opens the jaw, "i" spreads the lips over
# a nearly closed jaw, "o" rounds them; the consonants close, tuck or part the lips.
VISEME_POSES: dict[str, dict[str, Pose]] = {
    "minimal": {
        "a": {"jaw_open": 0.75, "lower_lip_depress": 0.3},
        "i": {"lip_stretch": 0.9, "jaw_open": 0.15, "upper_lip_raise": 0.2},
        "o": {"lip_pucker": 0.9, "jaw_open": 0.35},
    },
    "mpeg4": {
        "pbm": {"lips_press": 1.0},
        "fv": {"lower_lip_tuck": 1.0, "upper_lip_raise": 0.3, "jaw_open": 0.1},
        "th": {"jaw_open": 0.2, "upper_lip_raise": 0.2},
        "td": {"jaw_open": 0.2, "lip_stretch": 0.3},
        "kg": {"jaw_open": 0.3, "lip_stretch": 0.2},
        "ts": {"lip_pucker": 0.5, "upper_lip_raise": 0.3, "jaw_open": 0.15},
        "sz": {"lip_stretch": 0.6, "jaw_open": 0.1},
        "nl": {"jaw_open": 0.3, "lip_stretch": 0.1},
        "r": {"lip_pucker": 0.5, "jaw_open": 0.2},
        "a": {"jaw_open": 0.9, "lower_lip_depress": 0.3},
        "e": {"jaw_open": 0.5, "lip_stretch": 0.5},
        "i": {"lip_stretch": 0.9, "jaw_open": 0.15, "upper_lip_raise": 0.2},
        "q": {"jaw_open": 0.55, "lip_pucker": 0.6},
        "u": {"lip_pucker": 1.0, "jaw_open": 0.15},
    },
    "preston_blair": {
        "AI": {"jaw_open": 0.85, "lip_stretch": 0.2, "lower_lip_depress": 0.2},
        "E": {"jaw_open": 0.4, "lip_stretch": 0.6},
        "O": {"jaw_open": 0.5, "lip_pucker": 0.7},
        "U": {"lip_pucker": 1.0, "jaw_open": 0.15},
        "etc": {"jaw_open": 0.25, "lip_stretch": 0.3},
        "L": {"jaw_open": 0.35, "upper_lip_raise": 0.2},
        "WQ": {"lip_pucker": 0.9, "jaw_open": 0.1},
        "MBP": {"lips_press": 1.0},
        "FV": {"lower_lip_tuck": 1.0, "upper_lip_raise": 0.3},
        "rest": {},
    },
}


def _sum(poses: Mapping[str, Pose], weights: Mapping[str, float], what: str) -> Pose:
    out: Pose = {}
    for name, w in weights.items():
        if name not in poses:
            raise ValueError(f"unknown {what} '{name}' (known: {', '.join(poses)})")
        for param, amount in poses[name].items():
            out[param] = out.get(param, 0.0) + w * amount
    return out


def combine(
    viseme_weights: Mapping[str, float],
    expression_weights: Mapping[str, float],
    viseme_poses: Mapping[str, Pose],
    expression_poses: Mapping[str, Pose] | None = None,
    parts: Mapping[str, FaceRegion] = ATOMIC_PARTS,
) -> dict[str, float]:
    """The atomic parameters (0..1) of a face that shows these visemes and expressions.

    `viseme_poses` are one set's (VISEME_POSES[set]); expressions default to EXPRESSION_POSES.
    """
    if expression_poses is None:
        expression_poses = {e.value: pose for e, pose in EXPRESSION_POSES.items()}
    v = _sum(viseme_poses, viseme_weights, "viseme")
    e = _sum(expression_poses, expression_weights, "expression")
    speaking = min(1.0, max(0.0, sum(w for n, w in viseme_weights.items() if viseme_poses[n])))
    out: dict[str, float] = {}
    for param, part in parts.items():
        ve, ee = v.get(param, 0.0), e.get(param, 0.0)
        if part is FaceRegion.UPPER_FACE:
            value = ee
        elif part is FaceRegion.MOUTH:
            value = ve + (1.0 - speaking) * ee
        else:
            value = ve + ee
        if value:
            out[param] = min(1.0, max(0.0, value))
    return out


@dataclass(frozen=True)
class Landmarks:
    """Where the mesh has its features (metres from skullbase): the muscles are placed by them."""

    mouth_y: float
    eye_y: float
    fold_y: float
    """The row just above the upper lids."""
    brow_y: float
    lip_corner_x: float
    eye_x: float
    """The left eye's centre; the right one is mirrored."""


# -- atomic parameters: what each muscle does to the rest mesh at full contraction --------


def _rotation(axis: int, angle_rad: float) -> Floats:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


class _Fielder:
    """Builds dense (V, 3) displacement fields (metres at weight 1) on the rest mesh."""

    def __init__(self, rest: Floats, regions: Mapping[str, list[int]], at: Landmarks) -> None:
        self.p, self.reg, self.at = rest, regions, at
        self.x, self.y = rest[:, 0], rest[:, 1]
        self.face = 1.0 - self.mask("eye_l", "eye_r", "mouth_cavity")

    def mask(self, *names: str) -> Floats:
        m = np.zeros(len(self.p))
        for n in names:
            m[self.reg[n]] = 1.0
        return m

    def gauss(self, cx: float, cy: float, sigma: float) -> Floats:
        return np.exp(-((self.x - cx) ** 2 + (self.y - cy) ** 2) / sigma**2)

    @staticmethod
    def along(weight: Floats, vec: tuple[float, float, float]) -> Floats:
        out: Floats = weight[:, None] * np.array(vec)[None, :]
        return out

    def sideways(self, weight: Floats, scale: float) -> Floats:
        """Each vertex moves `scale` times its own x outward (negative: towards the midline)."""
        out: Floats = np.c_[scale * self.x * weight, 0 * weight, 0 * weight]
        return out


def _mouth_fields(f: _Fielder) -> dict[str, Floats]:
    x, y, my = f.x, f.y, f.at.mouth_y
    lips_area = f.face * (np.abs(y - my) < 0.03) * (np.abs(x) < 0.05)
    near_line = (
        np.exp(-(((y - my) / 0.012) ** 2)) * lips_area * np.clip((0.05 - np.abs(x)) / 0.02, 0, 1)
    )
    front = np.clip((0.06 - np.abs(x)) / 0.025, 0.0, 1.0) * f.face
    jaw = f.mask("jaw") * front * (1 + 0.3 * np.clip((my - y) / 0.05, 0, 1))
    corners = f.mask("lip_corner_l", "lip_corner_r")
    upper, lower = f.mask("upper_lip"), f.mask("lower_lip")
    upper_line, lower_line = f.mask("upper_lip_line"), f.mask("lower_lip_line")
    taper = 1 - 0.4 * np.abs(x) / f.at.lip_corner_x
    fields = {
        "jaw_open": f.along(jaw + 0.45 * corners, (0, -0.014, -0.003)),
        "lip_stretch": f.along(near_line, (0, 0, -0.002)) + f.sideways(near_line, 0.3),
        "lip_pucker": f.along(near_line * np.exp(-((x / 0.03) ** 2)), (0, 0, 0.008))
        + f.sideways(near_line, -0.38)
        + f.along(upper_line - lower_line, (0, 0.002, 0)),
        "upper_lip_raise": f.along(upper * taper + 0.3 * corners, (0, 0.005, 0.001)),
        "lower_lip_depress": f.along(lower * taper, (0, -0.005, 0.001)),
        "lips_press": f.along(upper - upper_line, (0, -0.002, -0.001))
        + f.along(lower - lower_line, (0, 0.002, -0.001))
        + f.along(upper_line + lower_line, (0, 0, -0.002)),
        "lower_lip_tuck": f.along(lower * taper, (0, 0.003, -0.006)),
    }
    for side, s in ((1.0, "l"), (-1.0, "r")):
        corner = f.gauss(side * f.at.lip_corner_x, my, 0.012) * lips_area * (side * x > -0.01)
        fields[f"lip_corner_pull_{s}"] = f.along(corner, (side * 0.005, 0.006, -0.004))
        fields[f"lip_corner_depress_{s}"] = f.along(corner, (side * 0.001, -0.006, 0))
    return fields


def _upper_face_fields(f: _Fielder, side: float, s: str) -> dict[str, Floats]:
    """Brows, lids and cheek of one side (`side` +1: the face's left, +X)."""
    x, y, ey, ex, by = f.x, f.y, f.at.eye_y, f.at.eye_x, f.at.brow_y
    half = f.face * (y > ey + 0.005) * (y < 0.05) * (side * x > -0.005)
    inner = half * f.gauss(side * (ex - 0.014), by, 0.011)
    fold_y = f.at.fold_y
    lid_fold = (np.abs(y - fold_y) < 1e-9) * f.gauss(side * ex, fold_y, 0.012) * f.face
    up, low = f.reg[f"upper_lid_{s}"], f.reg[f"lower_lid_{s}"]
    close = np.zeros_like(f.p)
    gap = f.p[up, 1] - f.p[low, 1]  # at full closure the lids meet a fifth of the way up
    close[up, 1], close[up, 2], close[low, 1] = -0.8 * gap, 0.001, 0.2 * gap
    cheek = (
        f.gauss(side * (ex + 0.004), 0.5 * (ey + f.at.mouth_y), 0.013) * f.face * (y < ey - 0.005)
    )
    cheek *= y > f.at.mouth_y + 0.005
    return {
        f"brow_inner_raise_{s}": f.along(inner, (0, 0.009, 0)),
        f"brow_outer_raise_{s}": f.along(
            half * f.gauss(side * (ex + 0.012), by - 0.001, 0.012), (0, 0.009, 0)
        ),
        f"brow_lower_{s}": f.along(
            half * f.gauss(side * (ex - 0.004), by, 0.018), (0, -0.005, 0.001)
        ),
        f"brow_squeeze_{s}": f.along(inner, (-side * 0.004, -0.001, 0.001)),
        f"upper_lid_raise_{s}": f.along(f.mask(f"upper_lid_{s}") + 0.4 * lid_fold, (0, 0.003, 0)),
        f"lid_close_{s}": close,
        f"cheek_raise_{s}": f.along(cheek, (0, 0.004, 0.002))
        + f.along(f.mask(f"lower_lid_{s}"), (0, 0.0015, 0)),
    }


def _gaze_fields(f: _Fielder, eyes: Mapping[str, list[float]]) -> dict[str, Floats]:
    """Both eyeballs turned about their centres (linearised: a morph target, as VRML's)."""
    fields = {}
    turns = {"gaze_left": (1, 0.35), "gaze_right": (1, -0.35), "gaze_up": (0, -0.3)}
    turns["gaze_down"] = (0, 0.3)
    for name, (axis, angle) in turns.items():
        g = np.zeros_like(f.p)
        for s in ("l", "r"):
            idx, centre = f.reg[f"eye_{s}"], np.array(eyes[s])
            g[idx] = (f.p[idx] - centre) @ (_rotation(axis, angle) - np.eye(3)).T
        fields[name] = g
    return fields


def atomic_fields(
    rest: Floats,
    regions: Mapping[str, list[int]],
    eyes: Mapping[str, list[float]],
    landmarks: Landmarks,
) -> dict[str, Floats]:
    """Every atomic parameter's dense (V, 3) displacement field, in metres at weight 1."""
    f = _Fielder(rest, regions, landmarks)
    y = f.y
    nose = (
        f.gauss(0, f.at.eye_y - 0.009, 0.012)
        * f.face
        * (y > f.at.mouth_y + 0.01)
        * (y < f.at.eye_y)
    )
    fields = _mouth_fields(f) | _gaze_fields(f, eyes)
    lip = f.along(0.3 * f.mask("upper_lip"), (0, 0.003, 0))
    fields["nose_wrinkle"] = f.along(nose, (0, 0.003, -0.001)) + lip
    for side, s in ((1.0, "l"), (-1.0, "r")):
        fields |= _upper_face_fields(f, side, s)
    return fields
