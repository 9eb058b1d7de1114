"""Motions that move the whole body on its legs: walk, run, jump and kick."""

from __future__ import annotations

import numpy as np

from studio.engine.motion import Motion

from .curves import key_times
from .gait import gait
from .poses import legs
from .rig import BODY, CHECK_RATE_HZ, GRAVITY, L_ARM, LEGS, R_ARM, REST, SPINE, Float, Pose
from .solve import planted, planted_root_motion
from .spec import Spec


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


def _kick_keys() -> list[tuple[float, Pose]]:
    """Right leg drawn back, kicked forward above knee height, and set down again."""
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
    return keys


def kick() -> Spec:
    keys = _kick_keys()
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
