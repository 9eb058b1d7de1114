"""Whole-body postures and transitions: sit_down, stand_up, lie_down, sleep, stand and bow."""

from __future__ import annotations

import numpy as np

from studio.engine.motion import Motion

from .curves import key_times, pchip
from .poses import legs
from .rig import BODY, CHECK_RATE_HZ, L_ARM, R_ARM, REST, SK, Float
from .solve import planted, planted_root_motion, relative_positions
from .spec import Spec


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
            ends_in="seated",
        ).keys(keys)
    )


def stand_up() -> Spec:
    spec = sit_down()
    spec.name = "stand_up"
    spec.description = "Rises from a chair: leans forward over the feet and straightens up."
    spec.ends_in, spec.starts_in = "standing", "seated"
    spec.tracks = {j: e[::-1].copy() for j, e in spec.tracks.items()}
    return spec


LYING_ROOT = np.array([0.0, 0.15 - SK.center("HumanoidRoot")[1], -0.38])


def _lie_down_root(motion: Motion) -> Float:
    """Feet planted into the squat, then keyed down to the floor, never through it."""
    tt = key_times(motion.duration_s, CHECK_RATE_HZ)
    standing = planted_root_motion(motion)
    sit = np.array([0.0, -0.9, -0.36])
    t_k = [0.0, 0.9, 1.8, 3.0]
    rows = np.stack([standing[0], standing[np.argmin(abs(tt - 0.9))], sit, LYING_ROOT])
    keyed = pchip(t_k, rows, tt)
    w = np.clip(tt / 0.9, 0, 1)[:, None]  # feet planted on the way down into the squat
    out = np.where(tt[:, None] <= 0.9, standing * (1 - w) + keyed * w, keyed)
    # Past the squat the body rests on whatever part of it is lowest: never below the floor.
    low = relative_positions(motion, tt, SK.names)[..., 1].min(axis=1)
    out[:, 1] = np.maximum(out[:, 1], -low)
    return out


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
        ends_in="lying",
    ).keys(keys)
    spec.root = _lie_down_root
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
        starts_in="lying",
        ends_in="lying",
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
