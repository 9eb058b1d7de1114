"""The director films a composed story (issue 14): the speaker during each line, whoever starts
to act when nobody speaks, and never an empty shot — the target's head is in the picture at
every sampled time, in the preview and in the director's own camera-at-time. The checks hold
for any sensible composition of the story, not for one timing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import NDArray

from studio.cli import main
from studio.director.camera import camera_at
from studio.director.occlusion import Surroundings, blockers
from studio.director.sets import filmed_sets
from studio.director.tracking import tracks_for
from studio.model.content import AnimationContent, CameraShotContent, SpeechContent
from studio.model.kinds import TrackKind
from studio.model.project import Project
from studio.model.schedule import Schedule
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.camera import CameraView
from studio.preview.scene import SceneBuilder

STORY = (
    "Anna walked into the kitchen and sat down on the chair. Tom came in. He waved at her and "
    'smiled. "Good morning, Anna!" he said cheerfully. She looked at him angrily and said "You '
    'ate my cake!" Tom was afraid. He ran to the door and left the room. Anna laughed.'
)
STEP_S = 0.25
Float = NDArray[np.float64]


@pytest.fixture(scope="module")
def story(tmp_path_factory: pytest.TempPathFactory) -> tuple[Project, Schedule, SceneBuilder]:
    path = tmp_path_factory.mktemp("story") / "story.eml"
    assert main(["compose", STORY, "-o", str(path)]) == 0
    assert main(["direct", str(path)]) == 0
    result, _, schedule = load_spoken(path)
    return result.project, schedule, SceneBuilder(evaluator_for(result, schedule), 16 / 9)


def _target_at(project: Project, schedule: Schedule, t: float) -> str | None:
    """The character the camera films at `t`: the latest-starting shot playing then."""
    ranges = schedule.clip_ranges
    playing = [c for c in project.track("camera").clips if ranges[c.id].contains(t)]
    if not playing:
        return None
    content = max(playing, key=lambda c: ranges[c.id].start_s).content
    assert isinstance(content, CameraShotContent)
    return content.target


def _spans(project: Project, schedule: Schedule, kind: type) -> list[tuple[str, float, float]]:
    """(character, start, end) of every clip of the content type, by start."""
    out = []
    for track in project.tracks:
        for clip in track.clips:
            if track.character_id is not None and isinstance(clip.content, kind):
                span = schedule.clip_ranges[clip.id]
                if track.kind is TrackKind.BODY or kind is SpeechContent:
                    out.append((track.character_id, span.start_s, span.end_s))
    return sorted(out, key=lambda s: s[1])


def _in_picture(eye: Float, look: Float, fov_rad: float, point: Float) -> bool:
    """Whether `point` projects inside a camera at `eye` looking at `look` (the field of view
    as VRML's: the smaller angle, so inside a square picture, the strictest one)."""
    forward = (look - eye) / np.linalg.norm(look - eye)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    v = point - eye
    depth = float(v @ forward)
    limit = math.tan(fov_rad / 2.0)
    return depth > 0 and abs(v @ right) / depth <= limit and abs(v @ up) / depth <= limit


def _on_stage(project: Project, schedule: Schedule, who: str, t: float) -> bool:
    """Whether `who` stands in the kitchen at `t` (not behind its walls, waiting or gone)."""
    root = tracks_for(project, schedule).root(who, np.array([t]))
    return bool(any(room.holds(root)[0] for room in filmed_sets(project)))


def _sample_times(schedule: Schedule) -> Float:
    return np.arange(0.0, schedule.duration_s, STEP_S)


def test_every_shot_keeps_the_rule_that_chose_it(
    story: tuple[Project, Schedule, SceneBuilder],
) -> None:
    project, _, _ = story
    shots = project.track("camera").clips
    assert len(shots) >= 3
    for clip in shots:
        assert isinstance(clip.content, CameraShotContent) and clip.content.rule


def test_the_speaker_is_filmed_for_most_of_each_line(
    story: tuple[Project, Schedule, SceneBuilder],
) -> None:
    project, schedule, _ = story
    lines = _spans(project, schedule, SpeechContent)
    assert len(lines) == 2
    for who, start, end in lines:
        times = np.linspace(start, end, 41)
        share = np.mean([_target_at(project, schedule, float(t)) == who for t in times])
        assert share >= 0.7, f"{who}'s line {start:.2f}-{end:.2f} s: filmed {share:.0%}"


def test_a_character_who_starts_to_act_is_filmed_within_half_a_second(
    story: tuple[Project, Schedule, SceneBuilder],
) -> None:
    project, schedule, _ = story
    lines = _spans(project, schedule, SpeechContent)
    actions = _spans(project, schedule, AnimationContent)
    checked = 0
    for who, start, _end in actions:
        window = (start, start + 0.5)
        if any(a < window[1] and b > window[0] for _, a, b in lines):
            continue  # someone speaks: the speaker holds the camera
        if any(w != who and abs(a - start) <= 0.5 for w, a, _ in actions):
            continue  # two start together: one of them is filmed
        if not _on_stage(project, schedule, who, start):
            continue  # behind the walls: walking round to the door, or gone
        times = np.linspace(*window, 6)
        seen = {_target_at(project, schedule, float(t)) for t in times}
        assert who in seen, f"{who} starts a clip at {start:.2f} s; the camera films {seen}"
        checked += 1
    # Anna's walk in and Tom's entrance at least (the composer may split a walk into legs).
    assert {w for w, *_ in actions} == {"anna", "tom"} and checked >= 2


def test_tom_entering_is_on_screen(story: tuple[Project, Schedule, SceneBuilder]) -> None:
    """The issue's complaint: the camera stayed on Anna while Tom entered and waved."""
    project, schedule, _ = story
    first = min(a for w, a, _ in _spans(project, schedule, AnimationContent) if w == "tom")
    grid = np.arange(first, schedule.duration_s, 0.1)
    enters = next(float(t) for t in grid if _on_stage(project, schedule, "tom", float(t)))
    times = np.arange(enters, enters + 2.0, 0.1)  # his first two seconds on stage
    share = np.mean([_target_at(project, schedule, float(t)) == "tom" for t in times])
    assert share >= 0.8


def test_the_targets_head_is_in_the_preview_at_every_sampled_time(
    story: tuple[Project, Schedule, SceneBuilder],
) -> None:
    project, schedule, builder = story
    missed = []
    for t in _sample_times(schedule).tolist():
        target = _target_at(project, schedule, t)
        scene = builder.at(t)
        frame = next(c for c in scene.characters if c.character_id == target)
        camera: CameraView = scene.camera
        head = frame.joint("skullbase")
        eye, look = np.array(camera.eye_m), np.array(camera.target_m)
        if not _in_picture(eye, look, camera.field_of_view_rad, head):
            missed.append(round(t, 2))
    assert missed == []


def test_the_directors_camera_at_time_agrees_with_the_preview(
    story: tuple[Project, Schedule, SceneBuilder],
) -> None:
    project, schedule, builder = story
    for t in _sample_times(schedule)[::4].tolist():
        ours, theirs = camera_at(project, schedule, t), builder.at(t).camera
        assert np.allclose(ours.position_m, theirs.eye_m, atol=0.02), t
        assert np.allclose(ours.look_at_m, theirs.target_m, atol=0.02), t


def test_no_wall_hides_the_target_for_long(
    story: tuple[Project, Schedule, SceneBuilder],
) -> None:
    """The sight line from the camera to the target's head crosses no wall, prop or person
    at most sampled times (a moment of someone passing in front is allowed)."""
    project, schedule, builder = story
    around = Surroundings(project, schedule)
    times = _sample_times(schedule).tolist()
    hidden = []
    for t in times:
        target = _target_at(project, schedule, t)
        assert target is not None
        scene = builder.at(t)
        frame = next(c for c in scene.characters if c.character_id == target)
        boxes = around.around(target, (t, t)).boxes
        eye = np.array(scene.camera.eye_m)[None, None]
        by = blockers(eye, frame.joint("skullbase")[None, None], boxes)[0]
        if by is not None:
            hidden.append((round(t, 2), by))
    sets = {f"the {p.name or p.kind}" for p in project.props if p.kind in ("kitchen", "room")}
    assert [h for h in hidden if h[1] in sets] == []  # never through a set's wall
    assert len(hidden) <= 0.1 * len(times), hidden
