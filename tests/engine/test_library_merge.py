"""The shipped walk and wave merge as Fig. 5 of the CONFUCIUS paper shows: legs from walk, the
right arm from wave, at every sampled time while both play."""

from __future__ import annotations

import numpy as np

from studio.core.time import TimeExpr
from studio.engine.evaluate import BLEND_S, Evaluator
from studio.engine.library import builtin_library
from studio.engine.registration import channel_for, registration_row
from studio.model.content import AnimationContent
from studio.model.kinds import BodyChannel
from studio.model.project import Character, Clip, Project, character_tracks

LIB = builtin_library()


def _project(*clips: tuple[str, str, float, int]) -> Project:
    p = Project()
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    for cid, name, start, loops in clips:
        motion = LIB[name]
        channel = channel_for(registration_row(motion))
        p.track(f"john/{channel.value}").clips.append(
            Clip(cid, TimeExpr.at(start), AnimationContent(name), motion.duration_s, loops)
        )
    return p


def test_walk_and_wave_land_on_their_channels() -> None:
    assert channel_for(registration_row(LIB["walk"])) is BodyChannel.LOWER_BODY
    assert channel_for(registration_row(LIB["wave"])) is BodyChannel.RIGHT_ARM
    assert {LIB["walk"].registration[j] for j in ("r_shoulder", "r_elbow", "r_wrist")} == {1}
    assert {LIB["wave"].registration[j] for j in ("r_shoulder", "r_elbow", "r_wrist")} == {2}


def test_waving_while_walking_takes_legs_from_walk_and_the_right_arm_from_wave() -> None:
    walk_n = 6
    wave_start, wave_loops = 1.0, 2
    both = Evaluator(_project(("w", "walk", 0.0, walk_n), ("v", "wave", wave_start, wave_loops)))
    walk = Evaluator(_project(("w", "walk", 0.0, walk_n)))
    wave = Evaluator(_project(("v", "wave", wave_start, wave_loops)))
    end = wave_start + LIB["wave"].duration_s * wave_loops
    t = np.linspace(wave_start + BLEND_S, end - BLEND_S, 61)
    merged, walking, waving = (e.pose("john", t).rotations for e in (both, walk, wave))
    sk = both.plans["john"].skeleton
    legs = [j for j in LIB["walk"].joints if LIB["walk"].registration.get(j) == 2]
    arm = ["r_shoulder", "r_elbow", "r_wrist"]
    assert {"l_hip", "l_knee", "r_hip", "r_knee"} <= set(legs)
    for j in legs:
        np.testing.assert_allclose(merged[:, sk.index(j)], walking[:, sk.index(j)], atol=1e-9)
    for j in arm:
        np.testing.assert_allclose(merged[:, sk.index(j)], waving[:, sk.index(j)], atol=1e-9)
    # and the walk's own arm swing is indeed replaced, not equal by accident
    assert not np.allclose(walking[:, sk.index("r_elbow")], waving[:, sk.index("r_elbow")])
    # the root still travels with the walk
    np.testing.assert_allclose(
        both.pose("john", t).root_translation, walk.pose("john", t).root_translation
    )
