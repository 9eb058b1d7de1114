"""Stories that hold together (issue 14): each story of tests/stories/stories.py is composed
with the real `studio compose` (eSpeak NG speaks the lines) and directed with `studio direct`,
then checked from the evaluated pose as a viewer would see it: every verb understood, postures
that last, sitters on their seats, props in reach when taken and in the receiver's hand after a
give, heads facing whom they look at or speak to, nobody faster than a run, and the camera on
the speaker for most of each line.
"""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import dataclass

import numpy as np
import pytest

from studio.composer.compose import compose
from studio.core.time import TimeExpr
from studio.edit import AddCharacter
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.prop_motion import prop_events, prop_places
from studio.formats.eml.writer import to_bytes
from studio.model.content import AnimationContent, SpeechContent
from studio.model.project import Character, Clip, Project
from studio.model.schedule import Schedule
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.scene import SceneBuilder
from tests.stories.stories import STORIES, Story

ASPECT = 16 / 9
SEATED_DROP_M = 0.3
"""A seated figure's root is at least this much lower than standing."""
FACING_DEG = 45.0


@dataclass
class Scene:
    story: Story
    problems: list[str]
    project: Project
    schedule: Schedule
    ev: Evaluator
    builder: SceneBuilder


@pytest.fixture(scope="module", params=STORIES, ids=[s.name for s in STORIES])
def scene(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Scene:
    story: Story = request.param
    folder = tmp_path_factory.mktemp(story.name)
    out = folder / f"{story.name}.eml"
    studio = [sys.executable, "-m", "studio"]
    made = subprocess.run(
        [*studio, "compose", story.text, "-o", str(out)],
        capture_output=True,
        text=True,
        cwd=folder,
        check=False,
    )
    assert made.returncode == 0, made.stderr
    directed = subprocess.run(
        [*studio, "direct", str(out)], capture_output=True, text=True, cwd=folder, check=False
    )
    assert directed.returncode == 0, directed.stderr
    problems = [ln for ln in made.stderr.splitlines() if ln.startswith("studio compose:")]
    result, _, schedule = load_spoken(out)
    ev = evaluator_for(result, schedule)
    return Scene(story, problems, result.project, schedule, ev, SceneBuilder(ev, ASPECT))


def _clips(s: Scene, character: str, name: str) -> list[tuple[float, float]]:
    """(start, end) of the character's body clips of animation `name`, or of its lines that
    start with `name`."""
    out = []
    for track in s.project.tracks_of(character):
        for clip in track.clips:
            span = s.schedule.clip_ranges[clip.id]
            content = clip.content
            moves = isinstance(content, AnimationContent) and content.animation == name
            says = isinstance(content, SpeechContent) and clip.name.startswith(name)
            if moves or says:
                out.append((span.start_s, span.end_s))
    return sorted(out)


def _head(s: Scene, character: str, t: float) -> tuple[np.ndarray, np.ndarray]:
    """The head's world position and the way it faces (the skull's +Z) at time t."""
    pose = s.ev.pose(character, t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    k = pose.skeleton.index("skullbase")
    forward = quat.rotate(posed.global_rotations[k], np.array([0.0, 0.0, 1.0]))
    return posed.joint_positions[k], forward


def _root(s: Scene, character: str, t: float) -> np.ndarray:
    return np.asarray(s.ev.pose(character, t).root_translation[0])


def test_every_verb_is_understood(scene: Scene) -> None:
    assert scene.problems == []


def test_postures_last_until_something_changes_them(scene: Scene) -> None:
    for c in scene.project.characters:
        standing = _root(scene, c.id, 0.0)[1]
        rises = [start for start, _ in _clips(scene, c.id, "stand_up")]
        for name in ("sit_down", "lie_down"):
            for start, end in _clips(scene, c.id, name):
                until = min([r for r in rises if r > start], default=scene.schedule.duration_s)
                for t in np.arange(end + 0.3, until, 0.5):
                    drop = standing - _root(scene, c.id, float(t))[1]
                    assert drop > SEATED_DROP_M, f"{c.id} is up again at {t:.1f} s after {name}"


def test_sitters_are_on_their_seats(scene: Scene) -> None:
    seats = [p for p in scene.project.props if p.kind == "chair"]
    for who in scene.story.sitters:
        sits = _clips(scene, who, "sit_down")
        assert sits, f"{who} never sits"
        for _, end in sits:
            root = _root(scene, who, end + 0.5)
            gaps = [math.hypot(root[0] - p.position[0], root[2] - p.position[2]) for p in seats]
            assert gaps and min(gaps) < 0.15, f"{who}'s hip is {min(gaps, default=99):.2f} m off"


def test_props_are_in_reach_when_taken(scene: Scene) -> None:
    for e in prop_events(scene.ev):
        if e.action != "attach":
            continue
        before = prop_places(scene.ev, e.time_s - 0.02)[e.prop_id].transform.translation
        after = prop_places(scene.ev, e.time_s + 0.02)[e.prop_id].transform.translation
        jump = float(np.linalg.norm(np.asarray(after) - np.asarray(before)))
        assert jump < 0.08, f"{e.prop_id} jumps {jump:.2f} m into {e.character}'s hand"


def test_a_given_prop_ends_in_the_receivers_hand(scene: Scene) -> None:
    for giver, receiver in scene.story.gives:
        gives = _clips(scene, giver, "give")
        assert gives, f"{giver} gives nothing"
        after = gives[-1][1] + 0.5
        held = {p: place.held_by for p, place in prop_places(scene.ev, after).items()}
        assert receiver in held.values(), f"after the give the holders are {held}"


def test_heads_face_whom_they_look_at_or_speak_to(scene: Scene) -> None:
    for f in scene.story.facing:
        spans = _clips(scene, f.who, f.what)
        assert spans, f"{f.who} has no {f.what!r}"
        start, end = spans[0]
        for t in (start + 0.25 * (end - start), 0.5 * (start + end)):
            head, forward = _head(scene, f.who, t)
            other, _ = _head(scene, f.whom, t)
            to = other - head
            off = math.degrees(abs(math.atan2(forward[0], forward[2]) - math.atan2(to[0], to[2])))
            off = min(off, 360.0 - off)
            assert off < FACING_DEG, (
                f"{f.who}'s head is {off:.0f}° off {f.whom} at {t:.2f} s ({f.what})"
            )


def _fastest_run_m_s() -> float:
    """The library run's fastest pace over 0.1 s steps (its stride is not even)."""
    p = Project()
    AddCharacter(Character("runner", "Runner")).do(p)
    p.track("runner/lower_body").clips.append(
        Clip("c1", TimeExpr.at(0.0), AnimationContent("run"), 0.7, 6)
    )
    roots = Evaluator(p).pose("runner", np.arange(0.0, 4.2, 0.1)).root_translation
    return float(np.max(np.hypot(np.diff(roots[:, 0]), np.diff(roots[:, 2]))) / 0.1)


def test_nobody_moves_faster_than_a_run(scene: Scene) -> None:
    limit = 1.1 * _fastest_run_m_s()
    times = np.arange(0.0, scene.schedule.duration_s, 0.1)
    for c in scene.project.characters:
        roots = scene.ev.pose(c.id, times).root_translation
        steps = np.hypot(np.diff(roots[:, 0]), np.diff(roots[:, 2])) / 0.1
        worst = int(np.argmax(steps))
        assert steps[worst] < limit, f"{c.id} moves {steps[worst]:.1f} m/s at {times[worst]:.1f} s"


def test_the_camera_films_the_speaker_for_most_of_each_line(scene: Scene) -> None:
    for track in scene.project.tracks:
        for clip in track.clips:
            if not isinstance(clip.content, SpeechContent) or track.character_id is None:
                continue
            span = scene.schedule.clip_ranges[clip.id]
            times = np.arange(span.start_s, span.end_s, 0.1)
            seen = [_in_frame(scene, track.character_id, float(t)) for t in times]
            share = sum(seen) / max(1, len(seen))
            assert share >= 0.7, f"{track.character_id} is in frame {share:.0%} of {clip.name!r}"


def _in_frame(s: Scene, character: str, t: float) -> bool:
    camera = s.builder.at(t).camera
    head, _ = _head(s, character, t)
    clip = camera.view_projection(ASPECT) @ np.array([*head, 1.0])
    if clip[3] <= 0:
        return False
    ndc = clip[:3] / clip[3]
    return bool(abs(ndc[0]) < 0.95 and abs(ndc[1]) < 0.95)


def test_a_composed_story_is_one_undo_step() -> None:
    project = Project()
    before = to_bytes(project)
    composition = compose(STORIES[0].text, project)
    composition.macro.do(project)
    assert len(project.characters) == 2 and any(True for _ in project.clips())
    composition.macro.undo(project)
    assert to_bytes(project) == before
