"""The motions stories ask for (shrug, laugh, cry, sigh, hug, kiss, look, kneel_down), checked
as a viewer would see them: by forward kinematics of the built-in library on the H-Anim figure,
and one through the evaluator of a project."""

from __future__ import annotations

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.humanoid import PoseResult, Skeleton, map_to_loa
from studio.engine.library import builtin_library
from studio.engine.limits import check_limits, standard_limits
from studio.engine.motion import Motion, Posture
from studio.engine.registration import channel_for, registration_row
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project, character_tracks

SK2 = Skeleton.standard(2)
SK1 = Skeleton.standard(1)
RATE_HZ = 60.0
UPPER = ["shrug", "laugh", "cry", "sigh", "hug", "kiss", "look"]
"""The story motions that leave the legs free (they play over sitting or walking)."""
LEG_OR_PELVIS = {"HumanoidRoot", "sacroiliac"} | {
    f"{s}_{j}" for s in "lr" for j in ("hip", "knee", "ankle", "subtalar", "midtarsal")
}
FORWARD = np.array([0.0, 0.0, 1.0])
HEAD_CENTRE_M = np.array([0.0, 0.09, 0.03])
"""The middle of the head in the skullbase's frame (m): about 9 cm over the joint."""
DURATIONS_S = {
    "shrug": 1.2,
    "laugh": 2.0,
    "cry": 2.5,
    "sigh": 1.8,
    "hug": 2.5,
    "kiss": 1.5,
    "look": 1.5,
    "kneel_down": 2.4,
}


@pytest.fixture(scope="module")
def library() -> dict[str, Motion]:
    return dict(builtin_library())


def frames(motion: Motion) -> np.ndarray:
    return np.arange(0.0, motion.duration_s + 1e-9, 1.0 / RATE_HZ)


def posed(motion: Motion, t: np.ndarray, skeleton: Skeleton = SK2) -> PoseResult:
    rotations, translation = motion.sample(t)
    local = map_to_loa(motion.joints, skeleton).retarget(rotations)
    return skeleton.global_transforms(local, translation)


def at(pose: PoseResult, joint: str) -> np.ndarray:
    return pose.joint_positions[:, SK2.index(joint)]


def facing(pose: PoseResult) -> np.ndarray:
    """Where the face points (F, 3): the head's forward axis in the world."""
    return quat.rotate(pose.global_rotations[:, SK2.index("skullbase")], FORWARD)


def head_centre(pose: PoseResult) -> np.ndarray:
    head = SK2.index("skullbase")
    return pose.joint_positions[:, head] + quat.rotate(
        pose.global_rotations[:, head], HEAD_CENTRE_M
    )


def reversals(values: np.ndarray, amplitude_m: float) -> int:
    """How many times a height turns round by at least `amplitude_m`: shaking, not drifting."""
    count, anchor, rising = 0, values[0], None
    for v in values[1:]:
        if rising is not False and v < anchor - amplitude_m:
            count, rising, anchor = count + (rising is True), False, v
        elif rising is not True and v > anchor + amplitude_m:
            count, rising, anchor = count + (rising is False), True, v
        elif (rising and v > anchor) or (rising is False and v < anchor):
            anchor = v
    return count


@pytest.mark.parametrize("name", [*UPPER, "kneel_down"])
def test_story_motion_loads_stays_in_limits_and_above_the_floor(
    library: dict[str, Motion], name: str
) -> None:
    motion = library[name]
    assert motion.description and motion.duration_s == pytest.approx(DURATIONS_S[name])
    assert motion.bounded
    assert all(j in standard_limits() for j in motion.joints)
    t = frames(motion)
    rotations, _ = motion.sample(t)
    assert check_limits(motion.joints, rotations) == []
    assert np.all(np.isfinite(posed(motion, t, SK1).joint_positions))
    assert posed(motion, t).joint_positions[..., 1].min() > -0.02, "nothing through the floor"
    # It registers only what it keys, so it takes no joint from a clip it does not need.
    assert set(motion.registration) == set(motion.joints)


@pytest.mark.parametrize("name", UPPER)
def test_upper_body_story_motions_leave_the_legs_free(
    library: dict[str, Motion], name: str
) -> None:
    motion = library[name]
    assert not set(motion.registration) & LEG_OR_PELVIS
    assert motion.translation is None or np.allclose(motion.translation.values, 0.0)
    assert motion.repeatable and motion.ends_in is Posture.STANDING


def test_shrug_raises_the_shoulders_with_the_palms_up(library: dict[str, Motion]) -> None:
    shrug = library["shrug"]
    p = posed(shrug, np.array([0.0, 0.55, shrug.duration_s]))
    for side, palm in (("l", -1.0), ("r", 1.0)):
        height = at(p, f"{side}_shoulder")[:, 1]
        assert height[1] - height[0] > 0.03, "the shoulder goes up"
        assert abs(height[2] - height[0]) < 1e-3, "and comes back down"
        hand = quat.rotate(p.global_rotations[1, SK2.index(f"{side}_wrist")], [palm, 0.0, 0.0])
        assert hand[1] > 0.6, "the palm faces up"
        assert np.sign(at(p, f"{side}_wrist")[1, 0]) == -palm, "each hand out on its own side"


def test_laugh_throws_the_head_back_shakes_and_holds_the_belly(
    library: dict[str, Motion],
) -> None:
    laugh = library["laugh"]
    t = frames(laugh)
    p = posed(laugh, t)
    middle = (t > 0.6) & (t < 1.5)
    assert facing(p)[middle, 1].min() > 0.15, "the face turns up: the head goes back"
    assert reversals(at(p, "l_shoulder")[:, 1], 0.008) >= 4, "the shoulders shake"
    hand = at(p, "r_middle1")[middle]
    assert np.all((hand[:, 1] > 0.9) & (hand[:, 1] < 1.1)), "at the height of the belly"
    assert np.all((np.abs(hand[:, 0]) < 0.12) & (hand[:, 2] > 0.08) & (hand[:, 2] < 0.25))


def test_cry_lowers_the_head_into_both_hands(library: dict[str, Motion]) -> None:
    cry = library["cry"]
    t = frames(cry)
    p = posed(cry, t)
    head = head_centre(p)
    close = {side: np.linalg.norm(at(p, f"{side}_middle1") - head, axis=1) < 0.15 for side in "lr"}
    both = close["l"] & close["r"]
    assert both.sum() / RATE_HZ > 1.2, "both hands at the face for most of the cry"
    assert facing(p)[both, 1].max() < -0.5, "the head is down while they are"
    assert reversals(at(p, "l_shoulder")[:, 1], 0.008) >= 4, "the shoulders shake with sobs"
    assert not close["l"][0] and not close["l"][-1], "from and back to the sides"


def test_sigh_rises_then_drops_with_the_head(library: dict[str, Motion]) -> None:
    sigh = library["sigh"]
    t = frames(sigh)
    p = posed(sigh, t)
    shoulder = at(p, "l_shoulder")[:, 1]
    top, bottom = int(np.argmax(shoulder)), int(np.argmin(shoulder))
    assert shoulder[top] - shoulder[0] > 0.02 and shoulder[0] - shoulder[bottom] > 0.01
    assert t[top] < t[bottom], "the breath in comes before the drop"
    assert facing(p)[bottom, 1] < -0.3, "the head drops with the shoulders"
    assert abs(shoulder[-1] - shoulder[0]) < 1e-3


def test_hug_closes_both_arms_round_someone_in_front(library: dict[str, Motion]) -> None:
    hug = library["hug"]
    t = frames(hug)
    p = posed(hug, t)
    left, right = at(p, "l_wrist"), at(p, "r_wrist")
    gap = np.linalg.norm(left - right, axis=1)
    held = gap < 0.15
    assert held.sum() / RATE_HZ > 0.8, "the arms stay closed for a while"
    meet = (left + right)[held] / 2
    assert np.all((meet[:, 2] > 0.3) & (meet[:, 2] < 0.45)), "round someone 0.35 m ahead"
    assert np.all((meet[:, 1] > 1.1) & (meet[:, 1] < 1.4)), "at chest height"
    elbows = np.abs(at(p, "l_elbow")[held, 0]), np.abs(at(p, "r_elbow")[held, 0])
    assert min(e.min() for e in elbows) > 0.2, "elbows out: the arms go round"
    assert gap[0] > 0.3 and gap[-1] > 0.3, "released at the end"


def test_kiss_leans_the_head_forward_and_keeps_the_face_level(
    library: dict[str, Motion],
) -> None:
    kiss = library["kiss"]
    p = posed(kiss, np.array([0.0, 0.75, kiss.duration_s]))
    forward = at(p, "skullbase")[:, 2] - at(p, "skullbase")[0, 2]
    assert forward[1] > 0.12 and abs(forward[2]) < 1e-3
    assert abs(facing(p)[1, 1]) < 0.3, "the face stays about level, towards the other"


def test_look_lifts_the_head_a_little_and_holds(library: dict[str, Motion]) -> None:
    look = library["look"]
    assert set(look.joints) <= {"skullbase", "vc4", "vc2"}
    t = frames(look)
    up = np.degrees(np.arcsin(facing(posed(look, t))[:, 1]))
    held = t >= 0.5
    assert np.all((up[held] > 5) & (up[held] < 15)), "a little up, and it holds to the end"
    assert np.ptp(up[held]) < 0.5


def test_kneel_down_ends_on_one_knee(library: dict[str, Motion]) -> None:
    kneel = library["kneel_down"]
    assert kneel.ends_in is Posture.KNEELING and not kneel.repeatable
    p = posed(kneel, frames(kneel))
    end = posed(kneel, np.array([kneel.duration_s]))
    assert at(end, "r_knee")[0, 1] < 0.1, "the right knee on the floor"
    assert at(end, "l_knee")[0, 1] > 0.4, "the left knee up, its foot in front"
    assert 0.4 < at(end, "sacroiliac")[0, 1] < 0.6
    thigh = at(end, "l_knee")[0] - at(end, "l_hip")[0]
    assert abs(thigh[1]) < 0.2 * np.linalg.norm(thigh), "the front thigh near level"
    ankle = at(p, "l_ankle")
    assert np.linalg.norm(ankle - ankle[0], axis=1).max() < 0.005, "the front foot stays put"


def test_a_kneel_lasts_after_its_clip_and_a_cry_plays_over_it(
    library: dict[str, Motion],
) -> None:
    project = Project()
    project.insert_character(0, Character("anna", "Anna"), character_tracks("anna"))
    for cid, name, start_s in (("k", "kneel_down", 0.0), ("c", "cry", 4.0)):
        channel = channel_for(registration_row(library[name]))
        project.track(f"anna/{channel.value}").clips.append(
            Clip(cid, TimeExpr.at(start_s), AnimationContent(name), library[name].duration_s)
        )
    ev = Evaluator(project)
    t = np.array([3.5, 5.5, 8.0])
    pose = ev.pose("anna", t)
    world = SK2.global_transforms(pose.rotations, pose.root_translation)
    assert np.all(at(world, "r_knee")[:, 1] < 0.12), "still kneeling, before, during, after"
    hands = np.linalg.norm(at(world, "l_middle1") - head_centre(world), axis=1)
    assert hands[1] < 0.15 < hands[0], "the cry's hands go to the face while kneeling"
