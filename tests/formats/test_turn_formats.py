"""Turns in the files: EML's `turn` on a body clip survives a round trip and the schema, and the
VRML97 and X3D exports move and turn the root as the evaluator does (sampled, and as written)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from studio.core.errors import InputError
from studio.core.time import TimeExpr
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.formats.read import vrml97
from studio.formats.read import x3d as x3d_motion
from studio.formats.read.humanoid_motion import JointTrack, extract_humanoid_motion
from studio.formats.world import build_world
from studio.formats.world.humanoid import sampled_pose
from studio.formats.write.vrml97 import vrml_bytes
from studio.formats.write.x3d import x3d_bytes
from studio.formats.xml_source import parse_bytes
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project, character_tracks


def _story() -> Project:
    """Anna turns a quarter left, walks, sits (held), waves seated, stands up, turns back."""
    p = Project(title="Turns")
    anna = Character("anna", "Anna", 1, position=(0.5, 0.0, -1.0), heading_deg=20.0)
    p.insert_character(0, anna, character_tracks("anna"))
    for cid, track, anim, start, duration, loops, turn in [
        ("c1", "lower_body", "turn", 0.0, 1.0, 1, 90.0),
        ("c2", "lower_body", "walk", 1.0, 1.1, 2, 0.0),
        ("c3", "whole_body", "sit_down", 3.4, 2.0, 1, 0.0),
        ("c4", "right_arm", "wave", 6.0, 1.5, 1, 0.0),
        ("c5", "whole_body", "stand_up", 8.5, 2.0, 1, 0.0),
        ("c6", "lower_body", "turn", 10.5, 1.0, 1, -180.0),
    ]:
        p.track(f"anna/{track}").clips.append(
            Clip(cid, TimeExpr.at(start), AnimationContent(anim, turn_deg=turn), duration, loops)
        )
    return p


def test_turn_round_trips_and_is_left_out_at_zero() -> None:
    project = _story()
    data = to_bytes(project)
    assert eml.schema_problems(parse_bytes(data, "turns.eml")) == []
    text = data.decode("utf-8")
    assert 'turn="90"' in text and 'turn="-180"' in text
    assert text.count("turn=") == 2, "no turn attribute on clips that do not turn"
    loaded = eml.read_bytes(data, "turns.eml").project
    assert loaded == project
    assert to_bytes(loaded) == data


@pytest.mark.parametrize("value", ["left", "4000", "nan"])
def test_a_bad_turn_is_reported_at_its_place(value: str) -> None:
    data = (
        '<eml><character id="anna"/><timeline><track kind="body" character="anna" '
        'channel="lower_body">\n'
        f'<animation name="turn" time="0" duration="1s" turn="{value}"/></track></timeline></eml>'
    ).encode()
    with pytest.raises(InputError) as caught:
        eml.read_bytes(data, "bad.eml")
    problem = caught.value.problems[0]
    assert "turn" in problem.message and problem.location.line == 2


def test_the_sampled_export_pose_is_the_evaluators_pose() -> None:
    ev = Evaluator(_story())
    times = np.arange(0.0, 14.0, 1 / 30)
    rotations, roots = sampled_pose(ev, "anna", times)
    every = ev.pose("anna", times)
    assert np.allclose(rotations, every.rotations, atol=1e-9)
    assert np.allclose(roots, every.root_translation, atol=1e-9)


def _track(tracks: list[JointTrack], channel: str) -> JointTrack:
    return next(t for t in tracks if t.joint == "HumanoidRoot" and t.channel == channel)


def _check_root(tracks: list[JointTrack], ev: Evaluator, duration_s: float) -> None:
    """At keys inside the turns, the walk and the seated hold, the file's root is the pose's."""
    rotation, translation = _track(tracks, "rotation"), _track(tracks, "translation")
    checked = 0
    for t in (0.5, 1.0, 2.0, 3.1, 5.0, 7.0, 9.5, 11.0, 11.4):
        for track in (rotation, translation):
            at = np.flatnonzero(np.abs(track.times * duration_s - t) < 1e-3)
            if not len(at):
                continue
            pose = ev.pose("anna", float(track.times[at[0]] * duration_s))
            value = track.values[at[0]]
            if track.channel == "rotation":
                q = quat.from_axis_angle(value[:3], value[3])
                assert abs(float(np.dot(q, pose.rotations[0, 0]))) > 1 - 1e-6, t
            else:
                assert np.allclose(value, pose.root_translation[0], atol=1e-3), t
            checked += 1
    assert checked >= 12


def test_the_vrml_and_x3d_files_turn_and_move_the_root_as_the_pose_does(
    tmp_path: Path,
) -> None:
    ev = Evaluator(_story())
    world = build_world(ev, tmp_path / "turns.eml", tmp_path / "turns.wrl")
    facing = quat.rotate(ev.pose("anna", np.array([9.0, 13.0])).rotations[:, 0], [0, 0, 1])
    assert np.allclose(np.degrees(np.arctan2(facing[:, 0], facing[:, 2])), [110.0, -70.0])
    scene = vrml97.parse(vrml_bytes(world).decode("utf-8"), "turns.wrl")
    (vrml,) = extract_humanoid_motion(scene)
    _check_root(vrml.tracks, ev, world.duration_s)
    x3d = x3d_motion.parse_bytes(x3d_bytes(world), "turns.x3d")
    _check_root(x3d.animations[0].tracks, ev, world.duration_s)
