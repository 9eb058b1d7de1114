"""A pick-up ends with the prop on the hand site; a put-down leaves it where the hand let go."""

from __future__ import annotations

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine.evaluate import Evaluator
from studio.engine.grasp import site_transform
from studio.engine.library import MotionLibrary
from studio.engine.motion_json import motion_from_json
from studio.engine.prop_motion import GRASP_EVENTS, prop_transforms
from studio.engine.props import catalogue
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass
from studio.model.project import Character, Clip, Project, Prop, character_tracks


def _arm(name: str) -> object:
    keys = [[0, 0, 0], [-50, 0, 10], [-20, 0, 0]]
    return motion_from_json(
        {
            "format": "studio-motion",
            "name": name,
            "duration_s": 2.0,
            "loop": "once",
            "registration": {"r_shoulder": 2, "r_elbow": 2},
            "rotations": {
                j: {"times": [0, 1, 2], "euler_deg": keys} for j in ("r_shoulder", "r_elbow")
            },
        },
        name,
    )


LIBRARY = MotionLibrary([_arm("pick_up"), _arm("put_down")])  # type: ignore[list-item]


def _project() -> Project:
    p = Project()
    p.insert_character(0, Character("nancy", "Nancy"), character_tracks("nancy"))
    p.props.append(Prop("cup1", "cup", PropClass.SMALL, "", (0.2, 0.8, 0.4)))
    track = p.track("nancy/right_arm")
    track.clips.append(Clip("c1", TimeExpr.at(0), AnimationContent("pick_up", prop="cup1"), 2.0))
    track.clips.append(Clip("c2", TimeExpr.at(4), AnimationContent("put_down", prop="cup1"), 2.0))
    return p


def _hand_site(ev: Evaluator, t: float) -> np.ndarray:
    pose = ev.pose("nancy", t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    return site_transform(pose.skeleton, posed, "r_metacarpal_pha2").translation


def test_the_cup_waits_then_rides_on_the_hand_then_stays_where_it_was_put() -> None:
    ev = Evaluator(_project(), LIBRARY)
    before = prop_transforms(ev, 0.5)["cup1"]
    np.testing.assert_allclose(before.translation, [0.2, 0.8, 0.4])
    handle = catalogue()["cup"].site("handle")
    attach_t = 2.0 * GRASP_EVENTS["pick_up"][1]
    for t in (attach_t + 0.01, 1.6, 3.0):
        held = prop_transforms(ev, t)["cup1"]
        np.testing.assert_allclose(held.apply(handle), _hand_site(ev, t), atol=1e-3)
    assert not np.allclose(prop_transforms(ev, 1.6)["cup1"].translation, before.translation)
    release_t = 4.0 + 2.0 * GRASP_EVENTS["put_down"][1]
    after = [prop_transforms(ev, t)["cup1"].translation for t in (release_t + 0.01, 7.0, 9.0)]
    np.testing.assert_allclose(after[1], after[2])
    np.testing.assert_allclose(after[0], after[1], atol=1e-9)
    assert not np.allclose(after[2], _hand_site(ev, 9.0), atol=1e-2)


def test_props_nobody_handles_stay_put() -> None:
    p = _project()
    p.props.append(Prop("table1", "table", PropClass.BIG, "", (0.0, 0.0, 1.0)))
    ev = Evaluator(p, LIBRARY)
    assert prop_transforms(ev, 3.0)["table1"].translation == pytest.approx([0.0, 0.0, 1.0])
