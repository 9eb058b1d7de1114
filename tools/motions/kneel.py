"""kneel_down: from standing onto the right knee, the left foot flat in front, and it stays there.

The left foot stays planted where it stood (the root is solved to keep it there) while the right
foot steps back and the body lowers onto the right knee: the figure ends about 0.4 m behind
where it started, which is where a kneeling body's hips are behind its front foot.
"""

from __future__ import annotations

from .rig import LEGS, SPINE, Pose
from .solve import planted
from .spec import Spec

KNEELING_RIGHT: Pose = {"r_hip": (10, 0, 0), "r_knee": (75, 0, 0), "r_ankle": (20, 0, 0)}
"""The right leg kneeling: thigh a little behind the vertical, knee on the floor, toes on it."""
KNEELING_LEFT_DEG = 85.0
"""The front (left) leg's hip and knee flexion: thigh near level, shin upright, foot flat."""


def _left(hip_flex_deg: float, knee_deg: float) -> Pose:
    """The planted left leg flexed, its ankle keeping the foot flat on the floor."""
    return {
        "l_hip": (-hip_flex_deg, 0, 0),
        "l_knee": (knee_deg, 0, 0),
        "l_ankle": (hip_flex_deg - knee_deg, 0, 0),
    }


def _pelvis(lean_deg: float) -> Pose:
    return {"HumanoidRoot": (0, 0, 0), "sacroiliac": (0, 0, 0), "vl5": (lean_deg, 0, 0)}


def kneel_down() -> Spec:
    kneeling = {**_pelvis(3), **_left(KNEELING_LEFT_DEG, KNEELING_LEFT_DEG), **KNEELING_RIGHT}
    keys = [
        (
            0.0,
            {
                **_pelvis(0),
                **_left(0, 0),
                "r_hip": (0, 0, 0),
                "r_knee": (0, 0, 0),
                "r_ankle": (0, 0, 0),
                "l_midtarsal": (0, 0, 0),
                "r_midtarsal": (0, 0, 0),
            },
        ),
        # The right foot lifts and goes back while the left knee starts to bend.
        (
            0.6,
            {
                **_pelvis(6),
                **_left(20, 25),
                "r_hip": (18, 0, 0),
                "r_knee": (55, 0, 0),
                "r_ankle": (25, 0, 0),
            },
        ),
        # Lowering over the front foot, the right toes down behind.
        (
            1.3,
            {
                **_pelvis(8),
                **_left(55, 60),
                "r_hip": (14, 0, 0),
                "r_knee": (60, 0, 0),
                "r_ankle": (25, 0, 0),
                "r_midtarsal": (-15, 0, 0),
            },
        ),
        (2.0, {**kneeling, "r_midtarsal": (-20, 0, 0)}),
        (2.4, {**kneeling, "vl5": (1, 0, 0)}),
    ]
    return planted(
        Spec(
            "kneel_down",
            "posture",
            2.4,
            "once",
            repeatable=False,
            description="Kneels on the right knee, left foot flat in front, and stays kneeling.",
            at2=["HumanoidRoot", *LEGS],
            at1=SPINE,
            ends_in="kneeling",
        ).keys(keys)
    )
