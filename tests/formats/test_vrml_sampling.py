"""The export samples only the frames where a clip moves a character (and the ends of each
still stretch): filled in, that is the pose at every frame, and the director's camera and
lights worked out for all frames at once are the ones worked out frame by frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from studio.director.camera import SceneCamera
from studio.director.lighting import three_point_positions
from studio.formats.world.humanoid import sampled_pose, sparse_pose
from studio.pipeline.spoken import evaluator_for, load_spoken

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"


@pytest.mark.parametrize("name", ["walk_and_wave", "props", "director", "dialogue"])
def test_the_sparse_pose_is_the_pose_at_every_frame(name: str) -> None:
    result, _, schedule = load_spoken(EXAMPLES / f"{name}.eml")
    ev = evaluator_for(result, schedule)
    times = np.arange(0.0, schedule.duration_s + 2.0, 1 / 30)  # a still stretch at the end
    for character in result.project.characters:
        kept, _rot, _root = sparse_pose(ev, character.id, times)
        assert 2 <= len(kept) <= len(times)
        rotations, roots = sampled_pose(ev, character.id, times)
        every = ev.pose(character.id, times)
        assert np.allclose(rotations, every.rotations, atol=1e-9)
        assert np.allclose(roots, every.root_translation, atol=1e-9)


def test_a_character_standing_still_is_sampled_at_two_frames() -> None:
    result, _, schedule = load_spoken(EXAMPLES / "walk_and_wave.eml")
    ev = evaluator_for(result, schedule)
    start = max(p.active_until_s for plan in ev.plans.values() for p in plan.clips) + 1.0
    times = start + np.arange(0.0, 10.0, 1 / 30)
    kept, _rot, _root = sparse_pose(ev, result.project.characters[0].id, times)
    assert kept.tolist() == [0, len(times) - 1]


def test_cameras_and_lights_for_all_frames_are_those_frame_by_frame() -> None:
    result, _, schedule = load_spoken(EXAMPLES / "director.eml")
    ev = evaluator_for(result, schedule)
    filming = SceneCamera(ev)
    times = np.arange(0.0, schedule.duration_s, 1 / 10)
    shots = filming.shot_spans()
    assert len(shots) >= 2  # the director cut at least once
    path = filming.over(times)
    assert len(np.unique(np.round(path.position_m, 6), axis=0)) >= 2
    lights = filming.lights_over(times, path)
    for i in range(0, len(times), 7):
        t = float(times[i])
        playing = [c for start, end, c in shots if start <= t < end + 1e-9]
        assert playing, f"no shot at {t}"
        one, directed = filming.at(t)
        assert directed
        assert np.allclose(one.position_m, path.position_m[i], atol=1e-9)
        places = three_point_positions(one.position_m, one.look_at_m)
        for light in lights:
            assert np.allclose(light.position_m[i], places[light.role])
    assert np.allclose(np.linalg.norm(path.orientations(), axis=1), 1.0)
