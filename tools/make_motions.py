"""Author the built-in motion library procedurally and write studio/data/motions/*.motion.json.

Each motion is a list of key poses (Euler XYZ degrees per joint, in the convention of
studio/data/joint_limits.json) at times in seconds; walk and run are periodic functions of the
gait phase instead. Poses are interpolated per channel with a monotone cubic (no overshoot past a
key, so a straight knee never hyper-extends), written as 30 Hz rotation keys, and the root
translation is then derived from the rotations the engine will actually play: feet that stand
are planted, jumps and running flights follow gravity. Run: `python tools/make_motions.py`.
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from studio.engine import quaternion as quat  # noqa: E402
from studio.engine.humanoid import Skeleton  # noqa: E402
from studio.engine.limits import check_limits  # noqa: E402
from studio.engine.motion import Motion  # noqa: E402
from studio.engine.motion_json import motion_from_json  # noqa: E402

OUT = ROOT / "studio" / "data" / "motions"
KEY_RATE_HZ = 30.0
CHECK_RATE_HZ = 60.0
GRAVITY = 9.81
SK = Skeleton.standard(2)
Pose = dict[str, tuple[float, float, float]]
Float = np.ndarray

LEGS = ["sacroiliac", *(f"{s}_{j}" for s in "lr" for j in ("hip", "knee", "ankle", "midtarsal"))]
SPINE = ["vl5"]
NECK = ["vc4", "vc2", "skullbase"]
R_ARM = ["r_shoulder", "r_elbow", "r_wrist"]
L_ARM = ["l_shoulder", "l_elbow", "l_wrist"]
FINGERS = ("index", "middle", "ring", "pinky")
REST: Pose = {
    "l_shoulder": (0, 0, 4),
    "r_shoulder": (0, 0, -4),
    "l_elbow": (-8, 0, 0),
    "r_elbow": (-8, 0, 0),
}


# --- interpolation ---------------------------------------------------------------------------


def _pchip_slopes(t: Float, y: Float, periodic: bool) -> Float:
    """Fritsch-Carlson slopes (K, C): zero at local extrema, so curves never overshoot keys."""
    h = np.diff(t)
    d = np.diff(y, axis=0) / h[:, None]
    m = np.zeros_like(y)
    if periodic:
        d_prev = np.concatenate([d[-1:], d])
        d_next = np.concatenate([d, d[:1]])
        h_prev = np.concatenate([h[-1:], h])
        h_next = np.concatenate([h, h[:1]])
    else:
        d_prev = np.concatenate([d[:1], d])
        d_next = np.concatenate([d, d[-1:]])
        h_prev = np.concatenate([h[:1], h])
        h_next = np.concatenate([h, h[-1:]])
    w1 = (2 * h_next + h_prev)[:, None]
    w2 = (h_next + 2 * h_prev)[:, None]
    same = d_prev * d_next > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 + w2) / (w1 / d_prev + w2 / d_next)
    m = np.where(same, harmonic, 0.0)
    if not periodic:
        m[0] = 0.0
        m[-1] = 0.0
    return m


def pchip(t_keys: Sequence[float], values: Float, t: Float, periodic: bool = False) -> Float:
    """Monotone cubic interpolation of key rows (K, C) at times t (F,); ends ease in and out."""
    tk = np.asarray(t_keys, float)
    y = np.asarray(values, float)
    if len(tk) == 1:
        return np.broadcast_to(y[0], (len(t), y.shape[1])).copy()
    m = _pchip_slopes(tk, y, periodic)
    tt = np.clip(t, tk[0], tk[-1])
    i = np.clip(np.searchsorted(tk, tt, side="right") - 1, 0, len(tk) - 2)
    h = (tk[i + 1] - tk[i])[:, None]
    s = ((tt - tk[i])[:, None]) / h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * y[i] + h10 * h * m[i] + h01 * y[i + 1] + h11 * h * m[i + 1]


def key_times(duration_s: float, rate_hz: float = KEY_RATE_HZ) -> Float:
    n = max(2, round(duration_s * rate_hz) + 1)
    return np.linspace(0.0, duration_s, n)


def tracks_from_keys(
    keys: Sequence[tuple[float, Pose]], t: Float, periodic: bool
) -> dict[str, Float]:
    """Joint -> (F, 3) Euler degrees; each key carries over the joints it does not mention."""
    joints: list[str] = []
    for _, pose in keys:
        joints.extend(j for j in pose if j not in joints)
    rows: dict[str, list[tuple[float, float, float]]] = {j: [] for j in joints}
    current: dict[str, tuple[float, float, float]] = {j: (0.0, 0.0, 0.0) for j in joints}
    for _, pose in keys:
        current.update(pose)
        for j in joints:
            rows[j].append(current[j])
    times = [k[0] for k in keys]
    return {j: pchip(times, np.asarray(rows[j]), t, periodic) for j in joints}


# --- kinematics ------------------------------------------------------------------------------


def fk(names: Sequence[str], euler: Float, translation: Float | None = None) -> Float:
    """Joint centres (F, J_skeleton, 3) of Euler tracks (F, N, 3) for joints `names`."""
    local = SK.rest_rotations((euler.shape[0],))
    idx = [SK.index(n) for n in names]
    local[:, idx] = quat.from_euler(euler, "XYZ")
    return SK.global_transforms(local, translation).joint_positions


def reach(pose: Pose, side: str, target: Sequence[float], twist: float = 0.0) -> Pose:
    """`pose` with the arm's shoulder and elbow set so the wrist centre reaches `target` (m).

    Damped least squares on (shoulder x, shoulder z, elbow x), shoulder y fixed at `twist`.
    """
    names = list(pose)
    for j in (f"{side}_shoulder", f"{side}_elbow"):
        if j not in names:
            names.append(j)
    base = {j: np.asarray(pose.get(j, (0.0, 0.0, 0.0)), float) for j in names}
    sh, el = base[f"{side}_shoulder"].copy(), base[f"{side}_elbow"].copy()
    sh[1] = twist
    wrist = SK.index(f"{side}_wrist")
    goal = np.asarray(target, float)

    def wrist_at(p: Float) -> Float:
        b = dict(base)
        b[f"{side}_shoulder"] = np.array([p[0], twist, p[1]])
        b[f"{side}_elbow"] = np.array([p[2], el[1], el[2]])
        e = np.stack([b[j] for j in names])[None]
        return fk(names, e)[0, wrist]

    sign = 1.0 if side == "l" else -1.0
    p = np.array([sh[0], sh[2], min(el[0], -10.0)])
    for _ in range(60):
        err = goal - wrist_at(p)
        if np.linalg.norm(err) < 1e-4:
            break
        jac = np.stack([(wrist_at(p + dp) - wrist_at(p)) / 0.01 for dp in np.eye(3) * 0.01], 1)
        step = jac.T @ np.linalg.solve(jac @ jac.T + 1e-4 * np.eye(3), err)
        p = p + np.clip(step, -15, 15)
        p[0] = np.clip(p[0], -170, 80)
        p[1] = np.clip(p[1] * sign, -40, 170) * sign
        p[2] = np.clip(p[2], -145, -5)
    out = dict(pose)
    out[f"{side}_shoulder"] = (round(p[0], 2), twist, round(p[1], 2))
    out[f"{side}_elbow"] = (round(p[2], 2), float(el[1]), float(el[2]))
    return out


def fist(side: str, curl: float = 1.0, thumb: float = 1.0) -> Pose:
    """Fingers of one hand curled (1 = a fist, 0 = open); right flexion is +z, left -z."""
    s = 1.0 if side == "r" else -1.0
    pose: Pose = {}
    for f in FINGERS:
        pose[f"{side}_{f}1"] = (0, 0, s * 80 * curl)
        pose[f"{side}_{f}2"] = (0, 0, s * 95 * curl)
        pose[f"{side}_{f}3"] = (0, 0, s * 60 * curl)
    pose[f"{side}_thumb2"] = (0, 0, s * 40 * thumb)
    pose[f"{side}_thumb3"] = (0, 0, s * 45 * thumb)
    return pose


def planted_root(names: Sequence[str], euler: Float, anchor: str = "l_ankle") -> Float:
    """Root translation (F, 3) that keeps `anchor` where it stands at rest (feet planted)."""
    rel = fk(names, euler)[:, SK.index(anchor)]
    return SK.center(anchor)[None] - rel


# --- building and writing -------------------------------------------------------------------


class Spec:
    """One motion being authored: metadata, Euler tracks on key times, root translation."""

    def __init__(self, name: str, category: str, duration_s: float, loop: str, **meta: Any):
        self.name, self.category, self.duration_s, self.loop = name, category, duration_s, loop
        self.bounded: bool = meta.pop("bounded", True)
        self.repeatable: bool = meta.pop("repeatable", False)
        self.description: str = meta.pop("description", "")
        self.at2: list[str] = list(meta.pop("at2", []))
        self.at1: list[str] = list(meta.pop("at1", []))
        self.t = key_times(duration_s)
        self.tracks: dict[str, Float] = {}
        self.root: Callable[[Motion], Float] | None = None

    def keys(self, keys: Sequence[tuple[float, Pose]]) -> Spec:
        self.tracks.update(tracks_from_keys(keys, self.t, self.loop == "cycle"))
        return self

    def to_json(self, translation: tuple[Float, Float] | None) -> dict[str, Any]:
        registration = {j: 2 for j in self.at2}
        for j in [*self.at1, *self.tracks]:
            registration.setdefault(j, 1)
        lo2 = any(_loa(j) == 2 for j in self.tracks)
        doc: dict[str, Any] = {
            "format": "studio-motion",
            "version": 1,
            "name": self.name,
            "category": self.category,
            "description": self.description,
            "duration_s": self.duration_s,
            "loop": self.loop,
            "bounded": self.bounded,
            "repeatable": self.repeatable,
            "loa": 2 if lo2 else 1,
            "registration": registration,
            "rotations": {
                j: {
                    "times": [round(float(x), 4) for x in self.t],
                    "order": "XYZ",
                    "euler_deg": [[round(float(v), 3) + 0.0 for v in row] for row in e],
                    "interpolation": "smooth",
                }
                for j, e in self.tracks.items()
            },
        }
        if translation is not None:
            tt, values = translation
            doc["translation"] = {
                "times": [round(float(x), 4) for x in tt],
                "values": [[round(float(v), 5) + 0.0 for v in row] for row in values],
            }
        return doc


def _loa(joint: str) -> int:
    from studio.engine.humanoid import reference_joints

    return next(j.loa for j in reference_joints() if j.name == joint)


def played(doc: dict[str, Any], times: Float) -> tuple[list[str], Float, Float]:
    """Joint names, Euler XYZ (F, N, 3) and translation of a motion as the engine samples it."""
    motion = motion_from_json(doc, doc["name"])
    rotations, translation = motion.sample(times)
    from studio.engine.limits import to_euler

    return list(motion.joints), to_euler(rotations, "XYZ"), translation


def build(spec: Spec) -> dict[str, Any]:
    doc = spec.to_json(None)
    if spec.root is not None:
        tt = key_times(spec.duration_s, CHECK_RATE_HZ)
        motion = motion_from_json(doc, spec.name)
        doc = spec.to_json((tt, spec.root(motion)))
    return doc


def check(doc: dict[str, Any]) -> list[str]:
    motion = motion_from_json(doc, doc["name"])
    times = np.arange(0.0, motion.duration_s + 1e-9, 1.0 / CHECK_RATE_HZ)
    rotations, translation = motion.sample(times)
    problems = [str(v) for v in check_limits(motion.joints, rotations)[:5]]
    local = SK.rest_rotations((len(times),))
    local[:, [SK.index(j) for j in motion.joints]] = rotations
    low = SK.global_transforms(local, translation).joint_positions[..., 1].min()
    if low < -0.02:
        problems.append(f"a joint goes {-low:.3f} m through the floor")
    return problems


def dump(doc: dict[str, Any]) -> str:
    text = json.dumps(doc, indent=1, ensure_ascii=False)
    # Rows of numbers on one line each: readable diffs without one number per line.
    return (
        re.sub(r"\[\s*([-0-9.e,\s]+?)\s*\]", lambda m: "[" + re.sub(r"\s+", " ", m[1]) + "]", text)
        + "\n"
    )


# --- gaits -----------------------------------------------------------------------------------


def _hermite(s: Float, p0: float, p1: float, m0: float, m1: float) -> Float:
    s2, s3 = s * s, s * s * s
    return (
        (2 * s3 - 3 * s2 + 1) * p0
        + (s3 - 2 * s2 + s) * m0
        + (-2 * s3 + 3 * s2) * p1
        + (s3 - s2) * m1
    )


def leg_cycle(p: Float, g: dict[str, Any]) -> tuple[Float, Float, Float]:
    """Hip, knee, ankle x (degrees) of one leg at gait phases p in [0, 1): stance first."""
    sf, h0, h1 = g["stance"], g["hip"][0], g["hip"][1]
    k0, kb = g["knee_stance"]
    hip, knee, ankle = np.zeros_like(p), np.zeros_like(p), np.zeros_like(p)
    st = p < sf
    s = p[st] / sf
    hip[st] = h0 + (h1 - h0) * s
    knee[st] = k0 + kb * np.sin(np.pi * s)
    ankle[st] = -(hip[st] + knee[st])  # foot flat on the floor while it bears weight
    sw = ~st
    s = (p[sw] - sf) / (1 - sf)
    slope = (h1 - h0) * (1 - sf) / sf
    hip[sw] = _hermite(s, h1, h0, slope, slope)
    kt, kv = zip(*g["knee_swing"], strict=True)
    knee[sw] = pchip(kt, np.array(kv)[:, None], s)[:, 0]
    at, av = zip(*[(0.0, -(h1 + k0)), *g["ankle_swing"], (1.0, -(h0 + k0))], strict=True)
    ankle[sw] = pchip(at, np.array(av)[:, None], s)[:, 0]
    return hip, knee, ankle


def level_hip(h1: float, knee: float) -> float:
    """The forward hip angle whose ankle stands as high as at `h1` behind (the rest shin leans)."""

    def height(h: float) -> float:
        e = np.array([[[h, 0, 0], [knee, 0, 0]]], float)
        return float(fk(["l_hip", "l_knee"], e)[0, SK.index("l_ankle"), 1])

    grid = np.arange(-60.0, 0.01, 0.5)
    # The ankle is lowest (the leg longest) near vertical; forward of that it rises again.
    lo, hi = -60.0, float(grid[np.argmin([height(h) for h in grid])])
    target = height(h1)
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if height(mid) > target else (lo, mid)
    return round(0.5 * (lo + hi), 3)


def gait(spec: Spec, g: dict[str, Any]) -> Spec:
    """Legs, pelvis, spine and counter-swinging arms of a walk or run; root from the feet."""
    g = {**g, "hip": (level_hip(g["hip"][1], g["knee_stance"][0]), g["hip"][1])}
    p = (spec.t / spec.duration_s) % 1.0
    p[-1] = 0.0
    zero = np.zeros_like(p)
    for side, offset in (("l", 0.0), ("r", 0.5)):
        hip, knee, ankle = leg_cycle((p + offset) % 1.0, g)
        sign = 1.0 if side == "l" else -1.0
        spec.tracks[f"{side}_hip"] = np.stack([hip, zero, zero + sign * 1.5], 1)
        spec.tracks[f"{side}_knee"] = np.stack([knee, zero, zero], 1)
        spec.tracks[f"{side}_ankle"] = np.stack([ankle, zero, zero], 1)
        spec.tracks[f"{side}_midtarsal"] = np.stack([zero, zero, zero], 1)
        other = (p + 0.5 - offset) % 1.0  # arms swing with the opposite leg
        swing = leg_cycle(other, g)[0] * g["arm"]
        spec.tracks[f"{side}_shoulder"] = np.stack([swing, zero, zero + sign * 6], 1)
        elbow = g["elbow"][0] + g["elbow"][1] * np.clip(-swing / max(g["arm"] * 20, 1e-6), -1, 1)
        spec.tracks[f"{side}_elbow"] = np.stack([np.minimum(elbow, -3.0), zero, zero], 1)
        spec.tracks[f"{side}_wrist"] = np.stack([zero, zero, zero - sign * 4], 1)
    twist = np.sin(2 * np.pi * p)
    spec.tracks["sacroiliac"] = np.stack([zero, -3 * twist, zero], 1)
    spec.tracks["vl5"] = np.stack([zero + g["lean"], 3 * twist, zero], 1)
    spec.tracks["skullbase"] = np.stack([zero - g["lean"] / 2, zero, zero], 1)
    spec.root = lambda motion: gait_root(motion, g["stance"])
    return spec


def _relative(motion: Motion, tt: Float, joints: Sequence[str]) -> Float:
    rotations, _ = motion.sample(tt)
    local = SK.rest_rotations((len(tt),))
    local[:, [SK.index(j) for j in motion.joints]] = rotations
    pos = SK.global_transforms(local).joint_positions
    return np.stack([pos[:, SK.index(j)] for j in joints], 1)


def gait_root(motion: Motion, stance: float) -> Float:
    """Root translation that holds each stance foot still; flights follow a parabola."""
    tt = key_times(motion.duration_s, CHECK_RATE_HZ)
    p = tt / motion.duration_s
    rel = _relative(motion, tt, ["l_ankle", "r_ankle"])
    floor_y = SK.center("l_ankle")[1]
    foot = np.where(p < stance, 0, np.where((p >= 0.5) & (p < 0.5 + stance), 1, -1))
    foot[-1] = 0
    out = np.full((len(tt), 3), np.nan)
    anchor = np.array([rel[0, 0, 0], floor_y, rel[0, 0, 2]])
    current, last, first = 0, 0, 0
    for f in range(len(tt)):
        if foot[f] < 0:
            continue
        if foot[f] != current or f - last > 1:
            if f - last > 1:  # landing after a flight: carry on at the stance speed
                a, b = last, f
                speed = (out[a] - out[first]) / (tt[a] - tt[first])
                land = out[a] + speed * (tt[b] - tt[a])
                land[1] = floor_y - rel[f, foot[f], 1]
                for k in range(a + 1, b):
                    u = (tt[k] - tt[a]) / (tt[b] - tt[a])
                    out[k] = out[a] + (land - out[a]) * u
                    out[k, 1] += 0.5 * GRAVITY * (tt[k] - tt[a]) * (tt[b] - tt[k])
                start = land
            else:
                start = anchor - rel[f, current]
            current = int(foot[f])
            anchor = start + rel[f, current]
            anchor[1] = floor_y
            first = f
        out[f] = anchor - rel[f, current]
        last = f
    return out


def walk() -> Spec:
    spec = Spec(
        "walk",
        "locomotion",
        1.1,
        "cycle",
        bounded=False,
        repeatable=True,
        description="Two steps of a relaxed walk along +Z: planted feet, counter-swinging arms.",
        at2=["HumanoidRoot", *LEGS],
        at1=[*SPINE, *L_ARM, *R_ARM],
    )
    return gait(
        spec,
        {
            "stance": 0.5,
            "hip": (-18.0, 14.0),
            "knee_stance": (4.0, 8.0),
            "knee_swing": [(0.0, 4.0), (0.3, 48.0), (0.45, 58.0), (0.75, 22.0), (1.0, 4.0)],
            "ankle_swing": [(0.25, -14.0), (0.6, -6.0), (0.85, 4.0)],
            "arm": 0.9,
            "elbow": (-14.0, 8.0),
            "lean": 2.0,
        },
    )


def run() -> Spec:
    spec = Spec(
        "run",
        "locomotion",
        0.7,
        "cycle",
        bounded=False,
        repeatable=True,
        description="Two strides of a jog along +Z with a short flight between steps.",
        at2=["HumanoidRoot", *LEGS],
        at1=[*SPINE, *L_ARM, *R_ARM],
    )
    return gait(
        spec,
        {
            "stance": 0.36,
            "hip": (-24.0, 4.0),
            "knee_stance": (14.0, 16.0),
            "knee_swing": [(0.0, 14.0), (0.35, 95.0), (0.6, 75.0), (0.85, 25.0), (1.0, 14.0)],
            "ankle_swing": [(0.2, 12.0), (0.55, -8.0), (0.85, 2.0)],
            "arm": 1.6,
            "elbow": (-88.0, 10.0),
            "lean": 8.0,
        },
    )


# --- whole-body motions ----------------------------------------------------------------------


def stand_pose(**extra: tuple[float, float, float]) -> Pose:
    pose = dict(REST)
    pose.update(extra)
    return pose


def legs(hip: float, knee: float, lean: float = 0.0, **extra: tuple[float, float, float]) -> Pose:
    """Both legs symmetric with the feet flat: the ankle undoes hip and knee."""
    pose: Pose = {}
    for s in "lr":
        pose[f"{s}_hip"] = (hip, 0, 0)
        pose[f"{s}_knee"] = (knee, 0, 0)
        pose[f"{s}_ankle"] = (-(hip + knee), 0, 0)
    pose["vl5"] = (lean, 0, 0)
    pose.update(extra)
    return pose


def planted(spec: Spec) -> Spec:
    spec.root = lambda m: planted_root_motion(m)
    return spec


def planted_root_motion(motion: Motion, anchor: str = "l_ankle") -> Float:
    tt = key_times(motion.duration_s, CHECK_RATE_HZ)
    return SK.center(anchor)[None] - _relative(motion, tt, [anchor])[:, 0]


BODY = ["HumanoidRoot", *LEGS, *SPINE, "skullbase", *L_ARM, *R_ARM]


def sit_down() -> Spec:
    seated = legs(
        -90,
        90,
        6,
        l_shoulder=(-28, 0, 6),
        r_shoulder=(-28, 0, -6),
        l_elbow=(-55, 0, 0),
        r_elbow=(-55, 0, 0),
        skullbase=(-4, 0, 0),
    )
    keys = [
        (0.0, {**legs(0, 0, 0), **REST, "skullbase": (0, 0, 0)}),
        (
            0.7,
            legs(
                -45,
                50,
                28,
                l_shoulder=(-45, 0, 8),
                r_shoulder=(-45, 0, -8),
                l_elbow=(-25, 0, 0),
                r_elbow=(-25, 0, 0),
                skullbase=(-12, 0, 0),
            ),
        ),
        (1.5, legs(-88, 88, 14)),
        (2.0, seated),
    ]
    return planted(
        Spec(
            "sit_down",
            "posture",
            2.0,
            "once",
            repeatable=False,
            description="Lowers onto a chair behind: leans forward, ends with thighs level at 0.49 m.",
            at2=BODY,
        ).keys(keys)
    )


def stand_up() -> Spec:
    spec = sit_down()
    spec.name = "stand_up"
    spec.description = "Rises from a chair: leans forward over the feet and straightens up."
    spec.tracks = {j: e[::-1].copy() for j, e in spec.tracks.items()}
    return spec


LYING_ROOT = np.array([0.0, 0.15 - SK.center("HumanoidRoot")[1], -0.38])


def lie_down() -> Spec:
    keys = [
        (0.0, {**legs(0, 0, 0), **REST, "HumanoidRoot": (0, 0, 0), "skullbase": (0, 0, 0)}),
        (
            0.9,
            legs(
                -105,
                125,
                35,
                l_shoulder=(-60, 0, 10),
                r_shoulder=(-60, 0, -10),
                skullbase=(-15, 0, 0),
            ),
        ),
        (
            1.8,
            {
                **legs(-90, 4, 20),
                "l_shoulder": (15, 0, 20),
                "r_shoulder": (15, 0, -20),
                "l_elbow": (-10, 0, 0),
                "r_elbow": (-10, 0, 0),
                "skullbase": (5, 0, 0),
                "l_ankle": (20, 0, 0),
                "r_ankle": (20, 0, 0),
            },
        ),
        (
            3.0,
            {
                **legs(0, 4, 0),
                **REST,
                "HumanoidRoot": (-90, 0, 0),
                "skullbase": (8, 0, 0),
                "l_ankle": (20, 0, 0),
                "r_ankle": (20, 0, 0),
            },
        ),
    ]
    spec = Spec(
        "lie_down",
        "posture",
        3.0,
        "once",
        repeatable=False,
        description="Squats, sits on the floor and rolls back to lie face up, head toward -Z.",
        at2=BODY,
    ).keys(keys)

    def root(motion: Motion) -> Float:
        tt = key_times(motion.duration_s, CHECK_RATE_HZ)
        standing = planted_root_motion(motion)
        sit = np.array([0.0, -0.9, -0.36])
        t_k = [0.0, 0.9, 1.8, 3.0]
        rows = np.stack([standing[0], standing[np.argmin(abs(tt - 0.9))], sit, LYING_ROOT])
        keyed = pchip(t_k, rows, tt)
        w = np.clip(tt / 0.9, 0, 1)[:, None]  # feet planted on the way down into the squat
        out = np.where(tt[:, None] <= 0.9, standing * (1 - w) + keyed * w, keyed)
        # Past the squat the body rests on whatever part of it is lowest: never below the floor.
        low = _relative(motion, tt, SK.names)[..., 1].min(axis=1)
        out[:, 1] = np.maximum(out[:, 1], -low)
        return out

    spec.root = root
    return spec


def sleep() -> Spec:
    lying = {
        **legs(0, 4, 0),
        **REST,
        "HumanoidRoot": (-90, 0, 0),
        "l_ankle": (20, 0, 0),
        "r_ankle": (20, 0, 0),
        "l_elbow": (-20, 0, 0),
        "r_elbow": (-20, 0, 0),
    }
    keys = [
        (0.0, {**lying, "vl5": (0, 0, 0), "skullbase": (6, 25, 0)}),
        (2.0, {"vl5": (-2.5, 0, 0), "skullbase": (5, 25, 0)}),
        (4.0, {"vl5": (0, 0, 0), "skullbase": (6, 25, 0)}),
    ]
    spec = Spec(
        "sleep",
        "posture",
        4.0,
        "cycle",
        bounded=False,
        repeatable=True,
        description="Lies on the back, head turned aside, breathing slowly.",
        at2=BODY,
    ).keys(keys)
    spec.root = lambda m: np.tile(LYING_ROOT, (len(key_times(m.duration_s, CHECK_RATE_HZ)), 1))
    return spec


def stand() -> Spec:
    keys = [
        (
            0.0,
            {
                **REST,
                "vl5": (0, 0, 0),
                "skullbase": (0, 0, 0),
                "l_wrist": (0, 0, 0),
                "r_wrist": (0, 0, 0),
            },
        ),
        (1.0, {"vl5": (1.5, 0, 0), "skullbase": (-2, 5, 0), "l_elbow": (-11, 0, 0)}),
        (2.0, {"vl5": (0, 0, 0), "skullbase": (0, 0, 0), "r_elbow": (-11, 0, 0)}),
        (3.0, {"vl5": (1.5, 0, 0), "skullbase": (-2, -5, 0), "l_elbow": (-8, 0, 0)}),
        (4.0, {"vl5": (0, 0, 0), "skullbase": (0, 0, 0), "r_elbow": (-8, 0, 0)}),
    ]
    return Spec(
        "stand",
        "posture",
        4.0,
        "cycle",
        bounded=False,
        repeatable=True,
        description="Idle standing: breathing, a glance either way, arms relaxed.",
        at1=["vl5", "skullbase", *L_ARM, *R_ARM],
    ).keys(keys)


def jump() -> Spec:
    arms_back = {"l_shoulder": (45, 0, 8), "r_shoulder": (45, 0, -8)}
    arms_up = {
        "l_shoulder": (-150, 0, 10),
        "r_shoulder": (-150, 0, -10),
        "l_elbow": (-10, 0, 0),
        "r_elbow": (-10, 0, 0),
    }
    keys = [
        (0.0, {**legs(0, 0, 0), **REST}),
        (0.45, {**legs(-60, 80, 25), **arms_back}),
        (0.6, {**legs(0, 2, 0), **arms_up}),
        (0.8, {**legs(-35, 50, 5), "l_ankle": (25, 0, 0), "r_ankle": (25, 0, 0)}),
        (1.0, legs(-5, 5, 0)),
        (
            1.2,
            {
                **legs(-45, 60, 18),
                "l_shoulder": (-35, 0, 10),
                "r_shoulder": (-35, 0, -10),
                "l_elbow": (-30, 0, 0),
                "r_elbow": (-30, 0, 0),
            },
        ),
        (1.6, {**legs(0, 0, 0), **REST}),
    ]
    spec = Spec(
        "jump",
        "locomotion",
        1.6,
        "once",
        repeatable=True,
        description="Crouches, swings the arms and jumps straight up about 20 cm, then lands.",
        at2=BODY,
    ).keys(keys)

    def root(motion: Motion) -> Float:
        tt = key_times(motion.duration_s, CHECK_RATE_HZ)
        out = planted_root_motion(motion)
        a, b = np.argmin(abs(tt - 0.6)), np.argmin(abs(tt - 1.0))
        for k in range(a + 1, b):
            u = (tt[k] - tt[a]) / (tt[b] - tt[a])
            out[k] = out[a] + (out[b] - out[a]) * u
            out[k, 1] += 0.5 * GRAVITY * (tt[k] - tt[a]) * (tt[b] - tt[k])
        return out

    spec.root = root
    return spec


def bow() -> Spec:
    down = {
        "HumanoidRoot": (22, 0, 0),
        "sacroiliac": (-22, 0, 0),
        "vl5": (32, 0, 0),
        "skullbase": (18, 0, 0),
        "l_shoulder": (-10, 0, 4),
        "r_shoulder": (-10, 0, -4),
    }
    keys = [
        (
            0.0,
            {
                **REST,
                "HumanoidRoot": (0, 0, 0),
                "sacroiliac": (0, 0, 0),
                "vl5": (0, 0, 0),
                "skullbase": (0, 0, 0),
            },
        ),
        (0.8, down),
        (1.4, down),
        (
            2.4,
            {
                **REST,
                "HumanoidRoot": (0, 0, 0),
                "sacroiliac": (0, 0, 0),
                "vl5": (0, 0, 0),
                "skullbase": (0, 0, 0),
            },
        ),
    ]
    return planted(
        Spec(
            "bow",
            "communication",
            2.4,
            "once",
            repeatable=True,
            description="Bows from the hips and waist, head lowered, and straightens up.",
            at2=["HumanoidRoot", "sacroiliac", "vl5", "skullbase"],
            at1=[*L_ARM, *R_ARM],
        ).keys(keys)
    )


def kick() -> Spec:
    stand_legs = {
        "l_hip": (0, 0, 0),
        "l_knee": (0, 0, 0),
        "l_ankle": (0, 0, 0),
        "r_hip": (0, 0, 0),
        "r_knee": (0, 0, 0),
        "r_ankle": (0, 0, 0),
        "vl5": (0, 0, 0),
    }
    keys = [
        (0.0, {**stand_legs, **REST}),
        (
            0.45,
            {
                "r_hip": (18, 0, 0),
                "r_knee": (75, 0, 0),
                "r_ankle": (20, 0, 0),
                "l_knee": (10, 0, 0),
                "l_ankle": (-10, 0, 0),
                "vl5": (4, 0, 0),
                "l_shoulder": (-25, 0, 15),
                "r_shoulder": (20, 0, -15),
            },
        ),
        (
            0.7,
            {
                "r_hip": (-80, 0, 0),
                "r_knee": (6, 0, 0),
                "r_ankle": (30, 0, 0),
                "l_knee": (6, 0, 0),
                "l_ankle": (-6, 0, 0),
                "vl5": (-10, 0, 0),
                "l_shoulder": (20, 0, 25),
                "r_shoulder": (-20, 0, -25),
            },
        ),
        (
            1.0,
            {"r_hip": (-35, 0, 0), "r_knee": (60, 0, 0), "r_ankle": (10, 0, 0), "vl5": (0, 0, 0)},
        ),
        (1.6, {**stand_legs, **REST}),
    ]
    return planted(
        Spec(
            "kick",
            "action",
            1.6,
            "once",
            repeatable=True,
            description="Draws the right leg back and kicks forward, foot above knee height.",
            at2=["HumanoidRoot", *LEGS],
            at1=[*SPINE, *L_ARM, *R_ARM],
        ).keys(keys)
    )


# --- arm and head motions --------------------------------------------------------------------

MOUTH = (-0.04, 1.47, 0.17)
ARM2 = [*R_ARM]


def right_hand(curl: float) -> Pose:
    return fist("r", curl, curl)


def wave() -> Spec:
    up = (-90.0, 30.0, -90.0)  # abducted, turned out: the elbow hinge points forward

    def at(elbow: float) -> Pose:
        return {"r_shoulder": up, "r_elbow": (elbow, 0, 0), "r_wrist": (0, 0, -10)}

    keys = [
        (0.0, {"r_shoulder": REST["r_shoulder"], "r_elbow": REST["r_elbow"], "r_wrist": (0, 0, 0)}),
        (0.35, at(-60)),
        (0.5, at(-35)),
        (0.68, at(-95)),
        (0.86, at(-35)),
        (1.04, at(-95)),
        (1.2, at(-60)),
        (1.5, {"r_shoulder": REST["r_shoulder"], "r_elbow": REST["r_elbow"], "r_wrist": (0, 0, 0)}),
    ]
    return Spec(
        "wave",
        "gesture",
        1.5,
        "repeat",
        repeatable=True,
        description="Raises the right hand above the head and waves the forearm side to side.",
        at2=ARM2,
    ).keys(keys)


def arm_keys(
    side: str, targets: Sequence[tuple[float, Sequence[float] | None, Pose]], twist: float = 0.0
) -> list[tuple[float, Pose]]:
    """Keys that put one wrist at each target (None = the rest pose), plus extra joints."""
    keys = []
    for t, target, extra in targets:
        if target is None:
            pose = {
                f"{side}_shoulder": REST[f"{side}_shoulder"],
                f"{side}_elbow": REST[f"{side}_elbow"],
            }
        else:
            pose = reach(
                {f"{side}_shoulder": (0, twist, 0), f"{side}_elbow": (-30, 0, 0)},
                side,
                target,
                twist,
            )
        keys.append((t, {**pose, **extra}))
    return keys


def point() -> Spec:
    hand = {"r_index1": (0, 0, 0), "r_index2": (0, 0, 0), "r_index3": (0, 0, 0)}
    curled = fist("r", 1.0, 0.8)
    pointing = {
        **curled,
        **hand,
        "r_shoulder": (-88, 0, -6),
        "r_elbow": (-4, 0, 0),
        "r_wrist": (0, 0, 0),
    }
    rest = {
        **fist("r", 0.0, 0.0),
        "r_shoulder": REST["r_shoulder"],
        "r_elbow": REST["r_elbow"],
        "r_wrist": (0, 0, 0),
    }
    keys = [(0.0, rest), (0.5, pointing), (1.2, pointing), (1.7, rest)]
    return Spec(
        "point",
        "gesture",
        1.7,
        "once",
        repeatable=True,
        description="Points straight ahead at shoulder height with the index finger.",
        at2=ARM2,
        at1=list(curled),
    ).keys(keys)


def nod() -> Spec:
    def head(x: float) -> Pose:
        return {"skullbase": (x, 0, 0), "vc4": (x / 4, 0, 0), "vc2": (x / 4, 0, 0)}

    keys = [(0.0, head(0)), (0.2, head(18)), (0.4, head(-3)), (0.6, head(15)), (0.8, head(0))]
    return Spec(
        "nod",
        "head",
        0.8,
        "repeat",
        repeatable=True,
        description="Nods twice: chin down and back up.",
        at2=NECK,
    ).keys(keys)


def shake_head() -> Spec:
    def head(y: float) -> Pose:
        return {"skullbase": (0, y, 0), "vc4": (0, y / 5, 0), "vc2": (0, y / 5, 0)}

    keys = [(0.0, head(0)), (0.2, head(30)), (0.45, head(-30)), (0.7, head(25)), (1.0, head(0))]
    return Spec(
        "shake_head",
        "head",
        1.0,
        "repeat",
        repeatable=True,
        description="Shakes the head: turns left, right, left and back.",
        at2=NECK,
    ).keys(keys)


def look_around() -> Spec:
    def head(y: float, x: float = 0.0) -> Pose:
        return {
            "skullbase": (x, y, 0),
            "vc4": (0, y / 7, 0),
            "vc2": (0, y / 7, 0),
            "vl5": (0, y / 6, 0),
        }

    keys = [
        (0.0, head(0)),
        (1.0, head(55, -4)),
        (1.6, head(55, -4)),
        (2.6, head(-55, -4)),
        (3.2, head(-55, -4)),
        (4.0, head(0)),
    ]
    return Spec(
        "look_around",
        "head",
        4.0,
        "cycle",
        bounded=False,
        repeatable=True,
        description="Turns the head to the left, then to the right, and back.",
        at2=NECK,
        at1=SPINE,
    ).keys(keys)


def scratch_head() -> Spec:
    top = (-0.13, 1.72, 0.0)
    wrist_a, wrist_b = (-20, 0, 25), (-20, 0, 45)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0), **right_hand(0)}),
            (0.6, top, {"r_wrist": wrist_a, "skullbase": (5, 0, 8), **right_hand(0.4)}),
            (0.8, top, {"r_wrist": wrist_b}),
            (1.0, top, {"r_wrist": wrist_a}),
            (1.2, top, {"r_wrist": wrist_b}),
            (1.4, top, {"r_wrist": wrist_a}),
            (2.0, None, {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0), **right_hand(0)}),
        ],
        twist=-30,
    )
    return Spec(
        "scratch_head",
        "gesture",
        2.0,
        "once",
        repeatable=True,
        description="Brings the right hand to the side of the head and scratches.",
        at2=ARM2,
        at1=["skullbase", *right_hand(0)],
    ).keys(keys)


def drink() -> Spec:
    grip = right_hand(0.55)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0), **grip}),
            (0.5, (-0.16, 1.05, 0.30), {"r_wrist": (0, 0, 0)}),
            (1.0, MOUTH, {"r_wrist": (0, 0, 15), "skullbase": (0, 0, 0)}),
            (1.6, MOUTH, {"r_wrist": (0, 0, 35), "skullbase": (-15, 0, 0)}),
            (2.0, (-0.16, 1.05, 0.30), {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0)}),
            (2.4, None, {"r_wrist": (0, 0, 0)}),
        ],
        twist=20,
    )
    return Spec(
        "drink",
        "manipulation",
        2.4,
        "once",
        repeatable=True,
        description="Lifts a cup in the right hand to the mouth, tips the head back.",
        at2=ARM2,
        at1=["skullbase", *grip],
    ).keys(keys)


def clap() -> Spec:
    def both(t: float, gap: float | None) -> tuple[float, Pose]:
        if gap is None:
            return t, {**REST, "l_wrist": (0, 0, 0), "r_wrist": (0, 0, 0)}
        pose: Pose = {}
        for side, s in (("l", 1.0), ("r", -1.0)):
            pose.update(reach(pose, side, (s * gap, 1.22, 0.30), twist=-s * 20))
            pose[f"{side}_wrist"] = (0, 0, s * 15)
        return t, pose

    keys = [
        both(0.0, None),
        both(0.35, 0.2),
        both(0.5, 0.035),
        both(0.68, 0.2),
        both(0.83, 0.035),
        both(1.0, 0.2),
        both(1.15, 0.035),
        both(1.6, None),
    ]
    return Spec(
        "clap",
        "gesture",
        1.6,
        "repeat",
        repeatable=True,
        description="Claps three times in front of the chest.",
        at2=[*L_ARM, *R_ARM],
    ).keys(keys)


def knock() -> Spec:
    ready, hit = (-0.16, 1.27, 0.30), (-0.16, 1.29, 0.41)
    f = right_hand(1.0)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), **right_hand(0)}),
            (0.4, ready, {"r_wrist": (0, 0, -10), **f}),
            (0.55, hit, {}),
            (0.7, ready, {}),
            (0.85, hit, {}),
            (1.0, ready, {}),
            (1.15, hit, {}),
            (1.3, ready, {}),
            (1.7, None, {"r_wrist": (0, 0, 0), **right_hand(0)}),
        ],
        twist=10,
    )
    return Spec(
        "knock",
        "action",
        1.7,
        "repeat",
        repeatable=True,
        description="Knocks three times on a door in front, right fist at chest height.",
        at2=ARM2,
        at1=list(f),
    ).keys(keys)


def hammer() -> Spec:
    raised, struck = (-0.22, 1.52, 0.18), (-0.2, 1.02, 0.42)
    f = right_hand(1.0)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0), **f}),
            (0.4, raised, {"r_wrist": (-10, 0, -40), "vl5": (-3, 0, 0)}),
            (0.6, struck, {"r_wrist": (10, 0, 30), "vl5": (10, 0, 0)}),
            (0.9, raised, {"r_wrist": (-10, 0, -40), "vl5": (-3, 0, 0)}),
            (1.1, struck, {"r_wrist": (10, 0, 30), "vl5": (10, 0, 0)}),
            (1.6, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0)}),
        ],
        twist=0,
    )
    return Spec(
        "hammer",
        "action",
        1.6,
        "repeat",
        repeatable=True,
        description="Swings a hammer in the right fist down onto something in front, twice.",
        at2=ARM2,
        at1=[*SPINE, *f],
    ).keys(keys)


def _floor_reach(name: str, picking: bool) -> Spec:
    low = {
        **legs(-75, 95, 38),
        "skullbase": (-10, 0, 0),
        "l_shoulder": (-35, 0, 12),
        "l_elbow": (-30, 0, 0),
    }
    stand_p = {**legs(0, 0, 0), "skullbase": (0, 0, 0), **REST}
    floor, carry = (-0.16, 0.17, 0.42), (-0.18, 0.95, 0.28)
    open_h, grip = right_hand(0.1), right_hand(0.6)
    body_low = dict(low)
    # The reach is solved for the crouched body, so it starts from that body's pose.
    arm_low = reach(body_low, "r", _crouch_target(body_low, floor))
    arm_low = {k: v for k, v in arm_low.items() if k.startswith("r_")}
    carry_p = reach({}, "r", carry, twist=10)
    if picking:
        keys = [
            (0.0, {**stand_p, **open_h}),
            (1.0, {**low, **arm_low, **open_h}),
            (1.3, grip),
            (2.4, {**stand_p, **carry_p}),
        ]
        description = "Squats, takes something from the floor in the right hand, stands holding it."
    else:
        keys = [
            (0.0, {**stand_p, **carry_p, **grip}),
            (1.1, {**low, **arm_low}),
            (1.4, open_h),
            (2.4, {**stand_p, **REST}),
        ]
        description = "Squats holding something in the right hand, sets it on the floor, stands."
    return planted(
        Spec(
            name,
            "manipulation",
            2.4,
            "once",
            repeatable=True,
            description=description,
            at2=[*BODY],
            at1=list(grip),
        ).keys(keys)
    )


def _crouch_target(body: Pose, floor: Sequence[float]) -> Sequence[float]:
    """The floor point as seen from the crouched body's root (reach works without translation)."""
    names = list(body)
    e = np.stack([body[j] for j in names])[None].astype(float)
    drop = SK.center("l_ankle") - fk(names, e)[0, SK.index("l_ankle")]
    return tuple(np.asarray(floor) - drop)


def pick_up() -> Spec:
    return _floor_reach("pick_up", True)


def put_down() -> Spec:
    return _floor_reach("put_down", False)


def give() -> Spec:
    offer = (-0.12, 1.12, 0.50)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0), **right_hand(0.5)}),
            (0.7, offer, {"r_wrist": (0, 0, -10), "vl5": (8, 0, 0)}),
            (1.2, offer, {**right_hand(0.1)}),
            (2.0, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0)}),
        ],
        twist=30,
    )
    return Spec(
        "give",
        "manipulation",
        2.0,
        "once",
        repeatable=True,
        description="Holds the right hand out in front, offering, and lets go.",
        at2=ARM2,
        at1=[*SPINE, *right_hand(0)],
    ).keys(keys)


def _both_arms(
    name: str, near: float, far: float, lean: tuple[float, float], pulling: bool, description: str
) -> Spec:
    def hands(z: float, y: float) -> Pose:
        pose: Pose = {}
        for side, s in (("l", 1.0), ("r", -1.0)):
            pose.update(reach(pose, side, (s * 0.19, y, z), twist=-s * 10))
            pose[f"{side}_wrist"] = (0, 0, s * 40 if not pulling else 0)
        return pose

    rest = {**REST, "l_wrist": (0, 0, 0), "r_wrist": (0, 0, 0), "vl5": (0, 0, 0)}
    first, second = (near, far) if not pulling else (far, near)
    keys = [
        (0.0, rest),
        (0.45, {**hands(first, 1.22), "vl5": (lean[0], 0, 0)}),
        (1.0, {**hands(second, 1.2), "vl5": (lean[1], 0, 0)}),
        (1.3, {**hands(second, 1.2), "vl5": (lean[1], 0, 0)}),
        (1.8, rest),
    ]
    if pulling:
        for _, pose in keys[1:4]:
            pose.update(fist("r", 0.9) | fist("l", 0.9))
    return Spec(
        name,
        "manipulation",
        1.8,
        "once",
        repeatable=True,
        description=description,
        at2=ARM2,
        at1=[*L_ARM, *SPINE],
    ).keys(keys)


def push() -> Spec:
    return _both_arms(
        "push",
        0.22,
        0.50,
        (2, 12),
        False,
        "Pushes something away with both hands at chest height, leaning in.",
    )


def pull() -> Spec:
    return _both_arms(
        "pull",
        0.20,
        0.50,
        (8, -8),
        True,
        "Grips something in front with both fists and pulls it in, leaning back.",
    )


def throw() -> Spec:
    f = right_hand(0.6)
    keys = [
        (0.0, {**REST, "r_wrist": (0, 0, 0), "vl5": (0, 0, 0), "l_elbow": REST["l_elbow"], **f}),
        (
            0.6,
            {
                "r_shoulder": (-120, 20, -85),
                "r_elbow": (-95, 0, 0),
                "r_wrist": (0, 0, -30),
                "vl5": (-6, -25, 0),
                "l_shoulder": (-70, 0, 15),
                "l_elbow": (-20, 0, 0),
            },
        ),
        (
            0.85,
            {
                "r_shoulder": (-100, 0, -25),
                "r_elbow": (-20, 0, 0),
                "r_wrist": (0, 0, 20),
                "vl5": (10, 15, 0),
                "l_shoulder": (-10, 0, 15),
                "l_elbow": (-40, 0, 0),
                **right_hand(0),
            },
        ),
        (1.1, {"r_shoulder": (-40, 0, 8), "r_elbow": (-15, 0, 0), "vl5": (20, 20, 0)}),
        (1.7, {**REST, "r_wrist": (0, 0, 0), "vl5": (0, 0, 0), "l_elbow": REST["l_elbow"]}),
    ]
    return Spec(
        "throw",
        "action",
        1.7,
        "once",
        repeatable=True,
        description="Winds the right arm back over the shoulder and throws overarm.",
        at2=ARM2,
        at1=[*SPINE, *L_ARM, *f],
    ).keys(keys)


ALL: list[Callable[[], Spec]] = [
    walk,
    run,
    jump,
    wave,
    sit_down,
    stand_up,
    kick,
    knock,
    hammer,
    point,
    nod,
    shake_head,
    scratch_head,
    pick_up,
    put_down,
    give,
    push,
    pull,
    throw,
    bow,
    clap,
    drink,
    lie_down,
    sleep,
    look_around,
    stand,
]


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    failed = False
    for make in ALL:
        spec = make()
        doc = build(spec)
        problems = check(doc)
        for p in problems:
            print(f"{spec.name}: {p}", file=sys.stderr)
        failed = failed or bool(problems)
        (OUT / f"{spec.name}.motion.json").write_text(dump(doc), encoding="utf-8")
    print(f"wrote {len(ALL)} motions to {OUT.relative_to(ROOT)}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
