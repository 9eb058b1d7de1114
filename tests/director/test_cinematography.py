"""Camera geometry: the framed region fits the lens; angles put the camera where they say."""

from __future__ import annotations

import math

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.director.cinematography import (
    fits,
    frame_character,
    framed_region,
    shot_camera,
)
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.sites import rest_site_position
from studio.model.content import CameraShotContent, LightContent
from studio.model.kinds import CameraAngle, LightRole, ShotDistance
from studio.model.project import Character, Clip
from tests.director import cast

PLACED = [
    Character("a", "A"),
    Character("b", "B", scale=1.2, position=(2.0, 0.0, -3.0), heading_deg=90.0),
    Character("c", "C", loa=1, scale=0.8, position=(-1.0, 0.0, 4.0), heading_deg=-135.0),
]


def _head(c: Character) -> tuple[float, float]:
    skeleton = Skeleton.standard(c.loa, c.scale)
    chin = float(rest_site_position(skeleton, "supramenton_pt")[1])
    top = float(rest_site_position(skeleton, "skull_tip")[1])
    return chin, top


@pytest.mark.parametrize("character", PLACED, ids=lambda c: c.id)
@pytest.mark.parametrize("shot", list(ShotDistance))
@pytest.mark.parametrize("angle", list(CameraAngle))
def test_the_framed_region_fits_the_field_of_view(
    character: Character, shot: ShotDistance, angle: CameraAngle
) -> None:
    camera = frame_character(character, shot, angle)
    corners = framed_region(character, shot)
    eye, target = np.array(camera.position_m), np.array(camera.look_at_m)
    assert fits(eye, target, corners, camera.field_of_view_rad)
    # ...and fills it: a camera 30 % closer would cut the region off.
    closer = target + 0.7 * (eye - target)
    assert not fits(closer, target, corners, camera.field_of_view_rad)
    # The orientation quaternion looks where look_at says.
    forward = (target - eye) / np.linalg.norm(target - eye)
    assert np.allclose(camera.forward, forward, atol=1e-9)
    up = quat.rotate(np.array(camera.orientation), np.array([0.0, 1.0, 0.0]))
    assert abs(float(np.dot(up, np.cross(forward, [0.0, 1.0, 0.0])))) < 1e-9  # no roll


@pytest.mark.parametrize("character", PLACED, ids=lambda c: c.id)
@pytest.mark.parametrize("shot", list(ShotDistance))
def test_angles_put_the_camera_at_eye_level_below_or_above_the_head(
    character: Character, shot: ShotDistance
) -> None:
    chin, top = _head(character)
    eye_level = frame_character(character, shot, CameraAngle.EYE)
    low = frame_character(character, shot, CameraAngle.LOW)
    high = frame_character(character, shot, CameraAngle.HIGH)
    assert chin < eye_level.position_m[1] < top
    assert low.position_m[1] < chin and low.pitch_rad > 0.0
    assert high.position_m[1] > top and high.pitch_rad < 0.0


def test_closer_shots_stand_closer_and_in_front_of_the_figure() -> None:
    c = PLACED[1]
    cams = [frame_character(c, s, CameraAngle.EYE) for s in ShotDistance]
    root = np.array(c.position)
    distances = [math.dist(cam.position_m, cam.look_at_m) for cam in cams]
    assert distances == sorted(distances, reverse=True)
    front = quat.rotate(quat.from_axis_angle((0, 1, 0), math.radians(c.heading_deg)), [0, 0, 1])
    for cam in cams:
        assert float(np.dot(np.array(cam.position_m) - root, front)) > 0.3


def test_shot_camera_films_the_clips_target() -> None:
    p = cast("john", "mary")
    clip = Clip("cam1", TimeExpr.at(0), CameraShotContent("mary", ShotDistance.CLOSE_UP), 2.0)
    camera = shot_camera(p, clip, 1.0)
    assert camera.look_at_m[0] == pytest.approx(1.5 + 0.005, abs=0.01)
    moved = shot_camera(p, clip, 1.0, root_offset_m=(0.0, 0.0, 2.0))
    assert moved.position_m[2] == pytest.approx(camera.position_m[2] + 2.0)
    with pytest.raises(TypeError):
        shot_camera(p, Clip("l1", TimeExpr.at(0), LightContent(LightRole.KEY), 2.0), 0.0)
