"""The export samples only the frames where a clip moves a character (and the ends of each
still stretch): filled in, that is the pose at every frame, and the director's camera and
lights worked out for all frames at once are the ones worked out frame by frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from studio.director.lighting import three_point_positions
from studio.formats.world.humanoid import sampled_pose, sparse_pose
from studio.formats.world.scene import _cameras, _light_places, _shots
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
    project = result.project
    times = np.arange(0.0, schedule.duration_s, 1 / 10)
    shots = _shots(project, ev)
    assert len(shots) >= 2  # the director cut at least once
    positions, orientations, looks, _fov = _cameras(project, shots, times, {}, 10.0)
    assert len(np.unique(np.round(positions, 6), axis=0)) >= 2
    for i in range(0, len(times), 7):
        t = times[i]
        playing = [c for start, end, c in shots if start <= t < end + 1e-9]
        assert playing, f"no shot at {t}"
        places = three_point_positions(tuple(positions[i]), tuple(looks[i]))
        for role, place in _light_places(positions[i : i + 1], looks[i : i + 1]).items():
            assert np.allclose(place[0], places[role])
    assert np.allclose(np.linalg.norm(orientations, axis=1), 1.0)
