"""Evaluation semantics on small motions made for the test: merging by the registration table
(Fig. 5 of the CONFUCIUS paper), conflicts, looping, pace, easing, root travel, LOA1 playback."""

from __future__ import annotations

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine import quaternion as quat
from studio.engine.evaluate import BLEND_S, Evaluator
from studio.engine.library import MotionLibrary
from studio.engine.motion_json import motion_from_json
from studio.engine.registration import channel_for, find_conflicts, registration_row
from studio.model.content import AnimationContent
from studio.model.kinds import BodyChannel
from studio.model.project import Character, Clip, Project, character_tracks
from studio.model.schedule import resolve

LEGS = ["l_hip", "l_knee", "r_hip", "r_knee"]
ARM = ["r_shoulder", "r_elbow", "r_wrist"]


def _motion(name: str, joints: dict[str, int], angle: float, loop: str = "repeat", **extra: object):  # type: ignore[no-untyped-def]
    rotations = {
        j: {"times": [0.0, 0.5, 1.0], "euler_deg": [[0, 0, 0], [angle, 0, 0], [0, 0, 0]]}
        for j in joints
    }
    return motion_from_json(
        {
            "format": "studio-motion",
            "name": name,
            "duration_s": 1.0,
            "loop": loop,
            "registration": joints,
            "rotations": rotations,
            **extra,
        },
        f"{name}.motion.json",
    )


WALK = _motion(
    "walk",
    {**dict.fromkeys(LEGS, 2), **dict.fromkeys(ARM, 1)},
    30.0,
    loop="cycle",
    translation={"times": [0, 1], "values": [[0, 0, 0], [0, 0, 1.2]]},
)
WAVE = _motion("wave", dict.fromkeys(ARM, 2), -60.0)
PUNCH = _motion("punch", {"r_shoulder": 2, "r_elbow": 2}, 45.0)
LIBRARY = MotionLibrary([WALK, WAVE, PUNCH])


def _project(*clips: tuple[str, str, float, float, int], loa: int = 2) -> Project:
    p = Project()
    p.insert_character(0, Character("john", "John", loa), character_tracks("john"))
    for cid, anim, start, duration, loops in clips:
        channel = channel_for(registration_row(LIBRARY[anim]))
        p.track(f"john/{channel.value}").clips.append(
            Clip(cid, TimeExpr.at(start), AnimationContent(anim), duration, loops)
        )
    return p


def _angles(ev: Evaluator, joint: str, times: np.ndarray) -> np.ndarray:
    pose = ev.pose("john", times)
    j = pose.skeleton.index(joint)
    return np.degrees(quat.to_axis_angle(pose.rotations[:, j])[:, 3])


def test_channels_follow_the_joints_held_at_2() -> None:
    assert channel_for(registration_row(WALK)) is BodyChannel.LOWER_BODY
    assert channel_for(registration_row(WAVE)) is BodyChannel.RIGHT_ARM


def test_wave_over_walk_merges_as_in_fig_5() -> None:
    """Legs from walk, right arm from wave, at every sampled time inside both clips."""
    both = Evaluator(_project(("w", "walk", 0, 1, 4), ("v", "wave", 1, 1, 2)), LIBRARY)
    walk = Evaluator(_project(("w", "walk", 0, 1, 4)), LIBRARY)
    wave = Evaluator(_project(("v", "wave", 1, 1, 2)), LIBRARY)
    t = np.linspace(1 + BLEND_S, 3 - BLEND_S, 37)
    merged, walking, waving = (e.pose("john", t).rotations for e in (both, walk, wave))
    sk = both.pose("john", 0.0).skeleton
    for j in LEGS:
        np.testing.assert_allclose(merged[:, sk.index(j)], walking[:, sk.index(j)], atol=1e-9)
    for j in ARM:
        np.testing.assert_allclose(merged[:, sk.index(j)], waving[:, sk.index(j)], atol=1e-9)
    assert not np.allclose(walking[:, sk.index("r_elbow")], waving[:, sk.index("r_elbow")])


def test_walk_keeps_its_arms_when_the_wave_is_over() -> None:
    ev = Evaluator(_project(("w", "walk", 0, 1, 4), ("v", "wave", 1, 1, 1)), LIBRARY)
    # At 3.5 s the wave has ended; walk's own arm swing is back (30 degrees at mid-cycle).
    assert _angles(ev, "r_elbow", np.array([3.5]))[0] == pytest.approx(30.0, abs=1e-6)


def test_two_animations_holding_a_joint_at_2_conflict() -> None:
    p = _project(("v", "wave", 0, 1, 2), ("p", "punch", 1, 1, 1))
    (conflict,) = find_conflicts(p, LIBRARY, resolve(p))
    assert (conflict.a, conflict.b, conflict.joints) == ("v", "p", ("r_elbow", "r_shoulder"))
    apart = _project(("v", "wave", 0, 1, 1), ("p", "punch", 1, 1, 1))
    assert find_conflicts(apart, LIBRARY, resolve(apart)) == []


def test_a_project_override_removes_the_conflict() -> None:
    p = _project(("v", "wave", 0, 1, 2), ("p", "punch", 1, 1, 1))
    p.registration["punch"] = {"r_shoulder": 1, "r_elbow": 1}
    assert find_conflicts(p, LIBRARY, resolve(p)) == []


def test_loops_repeat_the_motion_and_pace_follows_speed() -> None:
    ev = Evaluator(_project(("v", "wave", 0, 1, 3)), LIBRARY)
    a = _angles(ev, "r_elbow", np.array([0.5, 1.5, 2.5]))
    np.testing.assert_allclose(a, 60.0, atol=1e-6)
    p = _project(("v", "wave", 0, 0.5, 1))
    clip = p.clip("v")
    clip.content = AnimationContent("wave", speed=2.0)
    fast = Evaluator(p, LIBRARY)
    assert _angles(fast, "r_elbow", np.array([0.25]))[0] == pytest.approx(60.0, abs=1e-6)


def test_clip_edges_are_eased_not_popped() -> None:
    ev = Evaluator(_project(("p", "punch", 1.0, 1.0, 1)), LIBRARY)
    t = np.array([0.99, 1.0, 1.05, 1.5, 2.0, 2.01])
    a = _angles(ev, "r_elbow", t)
    assert a[0] == a[1] == 0.0 and a[-1] == 0.0
    assert 0.0 < a[2] < 45.0 * 0.2 and a[3] == pytest.approx(45.0) and a[4] == 0.0
    times = np.linspace(0.9, 2.1, 241)
    steps = np.abs(np.diff(_angles(ev, "r_elbow", times)))
    assert steps.max() < 3.0  # no jump bigger than 3 degrees between 5 ms samples


def test_walk_travels_and_stays_where_it_went() -> None:
    ev = Evaluator(_project(("w", "walk", 0, 1, 3)), LIBRARY)
    z = ev.pose("john", np.array([0.0, 1.0, 2.0, 3.0, 10.0])).root_translation[:, 2]
    np.testing.assert_allclose(z, [0.0, 1.2, 2.4, 3.6, 3.6], atol=1e-9)


def test_character_placement_turns_and_moves_the_walk() -> None:
    p = _project(("w", "walk", 0, 1, 1))
    p.character("john").position = (2.0, 0.0, 0.0)
    p.character("john").heading_deg = 90.0
    end = Evaluator(p, LIBRARY).pose("john", 1.0).root_translation[0]
    np.testing.assert_allclose(end, [2.0 + 1.2, 0.0, 0.0], atol=1e-9)


def test_loa2_animation_plays_on_loa1_skipping_missing_joints() -> None:
    fingers = _motion("grab", {"r_wrist": 2, "r_index1": 2, "r_thumb1": 2}, 40.0)
    lib = MotionLibrary([fingers])
    p = Project()
    p.insert_character(0, Character("john", "John", 1), character_tracks("john"))
    p.track("john/right_arm").clips.append(
        Clip("g", TimeExpr.at(0), AnimationContent("grab"), 1.0, 1)
    )
    pose = Evaluator(p, lib).pose("john", 0.5)
    assert len(pose.skeleton) == 18
    wrist = quat.to_axis_angle(pose.rotations[0, pose.skeleton.index("r_wrist")])
    assert np.degrees(wrist[3]) == pytest.approx(40.0)


def test_one_frame_path_equals_the_vectorised_path() -> None:
    p = _project(("w", "walk", 0, 1, 4), ("v", "wave", 1, 1, 2), ("p", "punch", 2.5, 1, 1))
    ev = Evaluator(p, LIBRARY)
    times = np.linspace(0, 5, 41)
    many = ev.pose("john", times)
    for i, t in enumerate(times):
        one = ev.pose("john", float(t))
        np.testing.assert_allclose(one.rotations[0], many.rotations[i], atol=1e-6)
        np.testing.assert_allclose(one.root_translation[0], many.root_translation[i], atol=1e-9)


def test_two_stances_blend_by_the_second_clips_weight() -> None:
    """Pose animation: a one-key motion is a stance; a second stance at weight p blends them."""
    lean = motion_from_json(
        {
            "format": "studio-motion",
            "name": "lean",
            "duration_s": 1.0,
            "registration": {"vl5": 2},
            "rotations": {"vl5": {"times": [0.0], "euler_deg": [[20, 0, 0]]}},
        },
        "lean",
    )
    bend = motion_from_json(
        {
            "format": "studio-motion",
            "name": "bend",
            "duration_s": 1.0,
            "registration": {"vl5": 2},
            "rotations": {"vl5": {"times": [0.0], "euler_deg": [[60, 0, 0]]}},
        },
        "bend",
    )
    lib = MotionLibrary([lean, bend])
    p = Project()
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    track = p.track("john/upper_body")
    track.clips.append(Clip("a", TimeExpr.at(0), AnimationContent("lean"), 4.0))
    track.clips.append(Clip("b", TimeExpr.at(0), AnimationContent("bend", weight=0.5), 4.0))
    pose = Evaluator(p, lib).pose("john", 2.0)
    angle = quat.to_axis_angle(pose.rotations[0, pose.skeleton.index("vl5")])[3]
    assert np.degrees(angle) == pytest.approx(40.0, abs=0.5)
