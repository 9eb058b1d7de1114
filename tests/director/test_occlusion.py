"""Cameras that nothing stands in front of: in "John waved while he walked to the door" the
director's shot and the default camera film John past the door rather than through it (the
render shows him where it showed the door), and say so; another character in the way turns the
camera, a ring of them raises it; with nothing in the way every camera is where it was."""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from studio.cli import main
from studio.core.time import TimeExpr
from studio.director import plan
from studio.director.cinematography import frame_character, shot_camera, shot_placement
from studio.director.occlusion import (
    Boxes,
    Surroundings,
    blockers,
    orbited,
)
from studio.formats import eml
from studio.model.content import AnimationContent, CameraShotContent
from studio.model.kinds import CameraAngle, ShotDistance
from studio.model.project import Character, Clip, Project, Prop, character_tracks
from studio.model.schedule import resolve
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.camera import CameraView, default_turn, framing_camera, from_shot
from studio.preview.scene import CharacterFrame, Scene, SceneBuilder, head_top
from tests.director import cast

Float = NDArray[np.float64]
DOOR_STORY = "John waved while he walked to the door"
W, H = 320, 240
AT_S = 2.0
"""Two seconds in, John has walked past the camera's old place: the door stood in between."""


# -- the composed door scene -------------------------------------------------------------------


@pytest.fixture(scope="module")
def door(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The story composed as a user does it: `studio compose` (no speech to synthesise)."""
    path = tmp_path_factory.mktemp("door") / "door.eml"
    assert main(["compose", DOOR_STORY, "-o", str(path), "--no-speech"]) == 0
    assert 'kind="door"' in path.read_text("utf-8")
    return path


@pytest.fixture(scope="module")
def directed(door: Path) -> Path:
    """The door scene after `studio direct`."""
    out = door.with_name("door_directed.eml")
    assert main(["direct", str(door), "-o", str(out)]) == 0
    return out


def _builder(path: Path) -> SceneBuilder:
    result, _, schedule = load_spoken(path)
    return SceneBuilder(evaluator_for(result, schedule), W / H)


def _john(scene: Scene) -> CharacterFrame:
    return next(c for c in scene.characters if c.character_id == "john")


def _hidden_by(project: Project, camera: CameraView, figure: CharacterFrame) -> str | None:
    """What stands between the camera and the posed figure's head or chest (our check)."""
    boxes = Surroundings(project).around(figure.character_id, None).boxes
    sight = np.array([figure.joint("skullbase"), figure.joint("vt6")])
    return blockers(np.array(camera.eye_m)[None, None], sight[None], boxes)[0]


def _old_shot(scene: Scene, project: Project) -> CameraView:
    """The director's shot as it was placed before cameras moved off occluders: the plain
    framing, following John's walk."""
    figure, clip = _john(scene), project.track("camera").clips[0]
    assert isinstance(clip.content, CameraShotContent)
    root = figure.joint_positions[0] - figure.skeleton.centers[0]
    c = project.character("john")
    walked = (float(root[0] - c.position[0]), 0.0, float(root[2] - c.position[2]))
    return from_shot(frame_character(c, clip.content.shot, clip.content.angle, walked))


def _framed_points(scene: Scene) -> Float:
    """What the preview's default camera frames: the origin, every joint, feet, head tops."""
    points = [np.zeros((1, 3))]
    for frame in scene.characters:
        feet = frame.joint_positions.copy()
        feet[:, 1] = 0.0
        points += [frame.joint_positions, feet, head_top(frame)[None]]
    return np.concatenate(points)


@pytest.fixture(scope="module")
def renderer() -> Iterator[object]:
    from studio.preview.renderer import PreviewUnavailable, Renderer, headless_context

    try:
        ctx = headless_context()
    except PreviewUnavailable as e:
        pytest.skip(f"no off-screen OpenGL here: {e}")
    r = Renderer(ctx, W, H)
    yield r
    r.release()


def _figure_pixels(renderer: object, scene: Scene, camera: CameraView) -> int:
    """How many pixels the characters change in the picture (the scene drawn without them)."""
    from studio.preview.renderer import Renderer

    assert isinstance(renderer, Renderer)
    with_cast = renderer.render(scene, camera).astype(int)
    without = renderer.render(dataclasses.replace(scene, characters=()), camera).astype(int)
    return int((np.abs(with_cast - without).sum(axis=2) > 24).sum())


def test_the_directors_shot_moves_off_the_door_and_its_rule_says_so(directed: Path) -> None:
    project = eml.read(directed).project
    rules = [c.content.rule for c in project.track("camera").clips]
    assert any(re.search(r"moved \d+° (left|right): the door blocked the view", r) for r in rules)
    scene = _builder(directed).at(AT_S)
    assert scene.director_camera
    assert _hidden_by(project, _old_shot(scene, project), _john(scene)) == "the door"
    assert _hidden_by(project, scene.camera, _john(scene)) is None


def test_the_render_shows_john_where_it_showed_the_door(renderer: object, directed: Path) -> None:
    project = eml.read(directed).project
    scene = _builder(directed).at(AT_S)
    before = _figure_pixels(renderer, scene, _old_shot(scene, project))
    after = _figure_pixels(renderer, scene, scene.camera)
    # Measured at 320x240: ~250 pixels of John (a raised hand over the door) before, ~5000 after.
    assert after > 0.04 * W * H
    assert after > 8 * before


def test_the_default_camera_turns_off_the_door(renderer: object, door: Path) -> None:
    result, _, schedule = load_spoken(door)
    project = result.project
    assert not project.track("camera").clips  # no director: the default camera films
    turn = default_turn(project, W / H, schedule)
    assert turn.move.blocker == "the door" and turn.move.moved
    assert "the door blocked the view" in turn.move.note
    scene = _builder(door).at(AT_S)
    plain = framing_camera(_framed_points(scene), W / H)
    turned = framing_camera(
        _framed_points(scene), W / H, yaw_rad=turn.yaw_rad, pitch_rad=turn.pitch_rad
    )
    assert _hidden_by(project, plain, _john(scene)) == "the door"
    assert _hidden_by(project, turned, _john(scene)) is None
    # Measured at 320x240: ~660 pixels of John before (his raised hand), ~4300 after.
    before, after = _figure_pixels(renderer, scene, plain), _figure_pixels(renderer, scene, turned)
    assert after > 0.04 * W * H
    assert after > 4 * before


def test_the_previews_default_camera_films_john_past_the_door(door: Path) -> None:
    project = eml.read(door).project
    scene = _builder(door).at(AT_S)
    assert not scene.director_camera
    assert _hidden_by(project, scene.camera, _john(scene)) is None


def test_the_vrml_camera_is_the_previews(directed: Path, tmp_path: Path) -> None:
    out = tmp_path / "door.wrl"
    assert main(["export", str(directed), "--vrml", str(out)]) == 0
    found = re.search(r"DEF Camera Viewpoint \{\s*position (\S+) (\S+) (\S+)", out.read_text())
    assert found is not None
    exported = [float(v) for v in found.groups()]
    scene = _builder(directed).at(0.0)
    assert exported == pytest.approx(scene.camera.eye_m, abs=1e-3)
    assert exported != pytest.approx(_old_shot(scene, eml.read(directed).project).eye_m, abs=0.1)


def test_moving_the_door_away_gives_the_plain_framing_back(door: Path, tmp_path: Path) -> None:
    """The export's cache of placed shots must not hand back the placement made for the door."""
    project = eml.read(door).project
    project.track("camera").clips.append(
        Clip("cam1", TimeExpr.at(0), CameraShotContent("john", ShotDistance.LONG), 3.0)
    )
    positions = []
    for door_x in (0.0, 6.0):
        project.props[0].position = (door_x, 0.0, 3.6)
        path = tmp_path / f"door_{door_x:g}.eml"
        eml.write(project, path)
        assert main(["export", str(path), "--vrml", str(tmp_path / "out.wrl")]) == 0
        text = (tmp_path / "out.wrl").read_text()
        found = re.search(r"DEF Camera Viewpoint \{\s*position (\S+) (\S+) (\S+)", text)
        assert found is not None
        positions.append([float(v) for v in found.groups()])
    plain = frame_character(project.character("john"), ShotDistance.LONG, CameraAngle.EYE)
    assert positions[0] != pytest.approx(plain.position_m, abs=0.1)
    assert positions[1] == pytest.approx(plain.position_m, abs=1e-3)


# -- other characters in the way ----------------------------------------------------------------


def _john_and(others: list[tuple[str, tuple[float, float, float]]]) -> Project:
    """John at the origin facing +Z waving for 3 s, a long shot of him, and others standing
    where given."""
    project = Project(title="Crowd")
    project.insert_character(0, Character("john", "John"), character_tracks("john"))
    wave = Clip("c1", TimeExpr.at(0), AnimationContent("wave"), 3.0)
    project.track("john/right_arm").clips.append(wave)
    for i, (cid, where) in enumerate(others):
        c = Character(cid, cid.title(), position=where)
        project.insert_character(i + 1, c, character_tracks(cid))
    shot = CameraShotContent("john", ShotDistance.LONG)
    project.track("camera").clips.append(Clip("cam1", TimeExpr.at(0), shot, 3.0))
    return project


def test_a_character_in_front_turns_the_camera_and_is_named() -> None:
    project = _john_and([("mary", (0.0, 0.0, 1.2))])
    placed = shot_placement(project, project.track("camera").clips[0])
    assert placed.move.turn_deg != 0.0 and placed.move.clear
    assert placed.move.note.endswith("Mary blocked the view")
    eye = np.array(placed.camera.position_m)
    john = frame_character(project.characters[0], ShotDistance.LONG, CameraAngle.EYE)
    # Turned around John, keeping its distance and its height.
    look = np.array(john.look_at_m)
    assert np.linalg.norm(eye - look) == pytest.approx(math.dist(john.position_m, look))
    assert eye[1] == pytest.approx(john.position_m[1])
    # The director's rule for the shot of John says who was in the way.
    p = plan(project, resolve(project))
    assert any("Mary blocked the view" in s.rule for s in p.shots if s.target == "john")


def test_a_ring_of_people_in_front_raises_the_camera() -> None:
    ring = [
        (f"extra{i}", (1.2 * math.sin(math.radians(a)), 0.0, 1.2 * math.cos(math.radians(a))))
        for i, a in enumerate(range(-90, 91, 15))
    ]
    project = _john_and(ring)
    placed = shot_placement(project, project.track("camera").clips[0])
    plain = frame_character(project.characters[0], ShotDistance.LONG, CameraAngle.EYE)
    assert placed.move.turn_deg == 0.0 and placed.move.raise_deg > 0.0 and placed.move.clear
    assert placed.camera.position_m[1] > plain.position_m[1] + 0.3
    assert placed.move.note.startswith(f"raised {placed.move.raise_deg:g}°: Extra")


def test_with_no_clear_place_the_camera_stays_and_says_so() -> None:
    project = _john_and([("mary", (0.0, 0.0, 0.0))])  # Mary stands where John does
    placed = shot_placement(project, project.track("camera").clips[0])
    plain = frame_character(project.characters[0], ShotDistance.LONG, CameraAngle.EYE)
    assert placed.camera == plain
    assert placed.move.note == "kept: Mary blocks the view from every side tried"


# -- nothing in the way --------------------------------------------------------------------------


@pytest.mark.parametrize("shot", list(ShotDistance))
@pytest.mark.parametrize("angle", list(CameraAngle))
def test_with_nothing_in_the_way_cameras_are_where_they_were(
    shot: ShotDistance, angle: CameraAngle
) -> None:
    project = cast("john", "mary")  # side by side, 1.5 m apart, both facing the camera
    project.props.append(Prop("table1", "table", position=(0.0, 0.0, -2.0)))  # behind John
    for c in project.characters:
        clip = Clip("cam1", TimeExpr.at(0), CameraShotContent(c.id, shot, angle), 2.0)
        assert shot_camera(project, clip, 1.0) == frame_character(c, shot, angle)
        moved = shot_camera(project, clip, 1.0, root_offset_m=(0.5, 0.0, 1.0))
        assert moved == frame_character(c, shot, angle, (0.5, 0.0, 1.0))


def test_the_director_leaves_unblocked_shots_and_their_rules_alone() -> None:
    project = cast("ann", "ben")
    wave = Clip("c1", TimeExpr.at(0), AnimationContent("wave"), 3.0)
    project.track("ben/right_arm").clips.append(wave)
    p = plan(project, resolve(project))
    assert p.shots and not any("blocked" in s.rule or "kept" in s.rule for s in p.shots)
    assert default_turn(project, W / H).move.blocker is None


def test_directing_the_door_scene_twice_gives_the_same_shots(door: Path) -> None:
    result, _, schedule = load_spoken(door)
    first = plan(result.project, schedule).shots
    assert plan(result.project, schedule).shots == first
    assert any("the door" in s.rule for s in first)


# -- the line of sight ----------------------------------------------------------------------------


def _wall(centre: tuple[float, float, float], half: tuple[float, float, float]) -> Boxes:
    return Boxes(("the wall",), np.array([half]), np.identity(3)[None], np.array([[centre]]))


def test_a_box_between_the_camera_and_the_point_blocks_it_one_beside_it_does_not() -> None:
    eye, point = np.array([[[0.0, 1.6, 4.0]]]), np.array([[[0.0, 1.6, 0.0]]])
    assert blockers(eye, point, _wall((0.0, 1.0, 2.0), (0.5, 1.0, 0.05))) == ["the wall"]
    assert blockers(eye, point, _wall((1.0, 1.0, 2.0), (0.5, 1.0, 0.05))) == [None]
    assert blockers(eye, point, _wall((0.0, 0.3, 2.0), (0.5, 0.3, 0.05))) == [None]  # too low
    # A camera in the same room as the figure sees it; one outside the room does not.
    room = _wall((0.0, 1.5, 2.0), (3.0, 1.5, 3.0))
    assert blockers(eye, point, room) == [None]
    assert blockers(np.array([[[0.0, 1.6, 6.0]]]), point, room) == ["the wall"]


def test_turning_left_moves_the_camera_to_its_own_left_at_the_same_distance() -> None:
    eye, look = np.array([0.0, 1.6, 3.0]), np.array([0.0, 1.0, 0.0])
    right = np.cross(look - eye, [0.0, 1.0, 0.0])
    left = orbited(eye, look, 30.0, 0.0)
    assert float(np.dot(left - eye, right)) < 0.0
    assert float(np.dot(orbited(eye, look, -30.0, 0.0) - eye, right)) > 0.0
    assert np.linalg.norm(left - look) == pytest.approx(np.linalg.norm(eye - look))
    raised = orbited(eye, look, 0.0, 30.0)
    assert raised[1] > eye[1]
    assert np.linalg.norm(raised - look) == pytest.approx(np.linalg.norm(eye - look))
