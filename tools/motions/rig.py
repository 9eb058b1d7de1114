"""The skeleton the library is authored on, its joint groups, rest pose and shared constants.

Poses are Euler XYZ degrees per joint, in the convention of studio/data/joint_limits.json.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from studio.engine.humanoid import Skeleton

ROOT = Path(__file__).resolve().parents[2]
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
BODY = ["HumanoidRoot", *LEGS, *SPINE, "skullbase", *L_ARM, *R_ARM]
ARM2 = [*R_ARM]
