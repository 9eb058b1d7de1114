"""Motions of feeling that stories ask for: shrug, laugh, cry and sigh.

They move only the upper body (spine, clavicles, arms, neck and head), so a seated or walking
character can play them over its legs.
"""

from __future__ import annotations

from .poses import fist
from .rig import L_ARM, NECK, R_ARM, REST, SPINE, Pose
from .solve import reach
from .spec import Spec

CLAVICLES = ["l_sternoclavicular", "r_sternoclavicular"]
"""The clavicles (LOA2): raising them lifts the shoulders. An LOA1 body has none and plays the
rest of each motion without the lift."""
BELLY = (-0.12, 1.05, 0.16)
"""Where the laughing right wrist rests, palm on the belly (m, figure frame)."""
FACE_WRISTS = ((0.075, 1.46, 0.23), (-0.075, 1.46, 0.23))
"""Where the crying wrists go (left, right; m): under the face of the lowered head, so the
palms cover it."""


def clavicles(lift_deg: float) -> Pose:
    """Both shoulders raised by `lift_deg` of clavicle elevation (negative: dropped)."""
    return {"l_sternoclavicular": (0, 0, lift_deg), "r_sternoclavicular": (0, 0, -lift_deg)}


def _rest_arms() -> Pose:
    return {**REST, "l_wrist": (0, 0, 0), "r_wrist": (0, 0, 0)}


def shrug() -> Spec:
    up: Pose = {
        **clavicles(22),
        # Upper arms by the sides turned out, forearms forward and out, palms up and open.
        "l_shoulder": (-5, 40, 12),
        "r_shoulder": (-5, -40, -12),
        "l_elbow": (-80, 75, 0),
        "r_elbow": (-80, -75, 0),
        "l_wrist": (0, 0, 20),
        "r_wrist": (0, 0, -20),
        "skullbase": (0, 0, 6),
    }
    rest = {**clavicles(0), **_rest_arms(), "skullbase": (0, 0, 0)}
    keys = [(0.0, rest), (0.35, up), (0.75, up), (1.2, rest)]
    return Spec(
        "shrug",
        "gesture",
        1.2,
        "once",
        repeatable=True,
        description="Shrugs: raises both shoulders, palms up and out, head tilted, and drops them.",
        at2=[*CLAVICLES, *L_ARM, *R_ARM],
        at1=["skullbase"],
    ).keys(keys)


def laugh() -> Spec:
    hand = fist("r", 0.15, 0.1)
    on_belly = reach({"r_elbow": (-60, 0, 0)}, "r", BELLY, twist=20)
    on_belly["r_wrist"] = (0, 0, 60)  # flexed: the palm flat on the belly, fingers across it

    def shake(t: float, k: int) -> tuple[float, Pose]:
        # Chest and shoulders shake in short bursts, a little over 3 a second.
        high = k % 2 == 0
        return t, {
            **clavicles(10 if high else 3),
            "vl5": (-3 if high else 2, 0, 0),
            "skullbase": (-14 if high else -10, 0, 0),
        }

    rest = {
        **clavicles(0),
        "r_shoulder": REST["r_shoulder"],
        "r_elbow": REST["r_elbow"],
        "r_wrist": (0, 0, 0),
        **fist("r", 0.0, 0.0),
        "vl5": (0, 0, 0),
        "vc4": (0, 0, 0),
        "skullbase": (0, 0, 0),
    }
    start: Pose = {**on_belly, **hand, "vc4": (-4, 0, 0), **shake(0, 1)[1]}
    keys = [
        (0.0, rest),
        (0.4, start),
        *(shake(0.55 + 0.15 * k, k) for k in range(7)),
        (1.6, {**on_belly, **clavicles(4), "vl5": (0, 0, 0), "skullbase": (-8, 0, 0)}),
        (2.0, rest),
    ]
    return Spec(
        "laugh",
        "communication",
        2.0,
        "once",
        repeatable=True,
        description="Laughs: head back a little, chest and shoulders shaking, right hand on the belly.",
        at2=[*CLAVICLES, *R_ARM, "vc4", "skullbase"],
        at1=[*SPINE, *hand],
    ).keys(keys)


def cry() -> Spec:
    head_down: Pose = {"skullbase": (24, 0, 0), "vc4": (10, 0, 0), "vc2": (8, 0, 0)}
    face: Pose = {"vl5": (6, 0, 0), **head_down}
    for side, target, twist in (("l", FACE_WRISTS[0], -40), ("r", FACE_WRISTS[1], 40)):
        face.update(reach({**face, f"{side}_elbow": (-120, 0, 0)}, side, target, twist=twist))
    # Palms turned to the face, fingers up over the eyes.
    face.update({"l_wrist": (0, 0, 25), "r_wrist": (0, 0, -25)})
    hands = {**fist("l", 0.2, 0.2), **fist("r", 0.2, 0.2)}

    def sob(t: float, k: int) -> tuple[float, Pose]:
        high = k % 2 == 0
        return t, {**clavicles(9 if high else 2), "vl5": (8 if high else 4, 0, 0)}

    rest = {
        **clavicles(0),
        **_rest_arms(),
        **fist("l", 0.0, 0.0),
        **fist("r", 0.0, 0.0),
        "vl5": (0, 0, 0),
        "vc4": (0, 0, 0),
        "vc2": (0, 0, 0),
        "skullbase": (0, 0, 0),
    }
    keys = [
        (0.0, rest),
        (0.6, {**face, **hands, **clavicles(2)}),
        *(sob(0.8 + 0.2 * k, k) for k in range(7)),
        (2.1, {**face, **clavicles(2)}),
        (2.5, rest),
    ]
    return Spec(
        "cry",
        "communication",
        2.5,
        "once",
        repeatable=True,
        description="Cries: head down, both hands over the face, shoulders shaking with sobs.",
        at2=[*CLAVICLES, *L_ARM, *R_ARM, *NECK],
        at1=[*SPINE, *hands],
    ).keys(keys)


def sigh() -> Spec:
    def breath(chest_deg: float, lift_deg: float, head_deg: float) -> Pose:
        return {
            **clavicles(lift_deg),
            "vl5": (chest_deg, 0, 0),
            "vc4": (head_deg / 4, 0, 0),
            "skullbase": (head_deg, 0, 0),
        }

    keys = [
        (0.0, breath(0, 0, 0)),
        (0.7, breath(-5, 12, -6)),  # breathes in: chest up, shoulders up, chin up
        (0.85, breath(-5, 12, -6)),
        (1.35, breath(5, -6, 16)),  # lets it out: everything drops with the head
        (1.8, breath(0, 0, 0)),
    ]
    return Spec(
        "sigh",
        "communication",
        1.8,
        "once",
        repeatable=True,
        description="Sighs: chest and shoulders rise with a breath, then drop with the head.",
        at2=[*CLAVICLES, "vc4", "skullbase"],
        at1=SPINE,
    ).keys(keys)
