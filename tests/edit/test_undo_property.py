"""Property: any sequence of edits, undone in reverse, gives back the example's exact bytes, and
redone gives the bytes of the first pass; an edit that cannot apply raises and changes nothing."""

from __future__ import annotations

import copy
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from studio.core.time import TimeExpr
from studio.edit import (
    AddCharacter,
    AddRelation,
    Command,
    InsertClip,
    MoveClip,
    MoveKey,
    RemoveCharacter,
    RemoveClip,
    RemoveKey,
    ResizeClip,
    SetClipField,
    SetKey,
    SetRegistration,
)
from studio.formats.eml import read, to_bytes
from studio.model.allen import AllenRelation
from studio.model.content import AnimationContent
from studio.model.kinds import Expression, TrackKind
from studio.model.project import Character, Clip, ExpressionKey, Project, Relation, VisemeKey

EXAMPLE = Path(__file__).resolve().parents[2] / "projects_example" / "hello_world.eml"
ANIMATIONS = ("walk", "wave", "nod", "sit")
JOINTS = ("r_shoulder", "l_hip", "skullbase")
deltas = st.floats(-2.0, 2.0, allow_nan=False).map(lambda x: round(x, 3))
durations = st.floats(0.1, 5.0).map(lambda x: round(x, 3))


def draw_command(data: st.DataObject, project: Project) -> Command:
    """One edit of the project as it stands; most are valid, a few are refused."""
    clips = [c.id for _, c in project.clips()] or ["none"]
    clip = st.sampled_from(clips)
    key_tracks = [t for t in project.tracks if t.kind.holds_keys]
    body = [t.id for t in project.tracks if t.kind is TrackKind.BODY]
    # With nobody left in the cast, only a new character makes sense (the others need tracks).
    kind = data.draw(st.sampled_from(range(12))) if project.characters else 9
    if kind == 0:
        return MoveClip(data.draw(clip), data.draw(deltas))
    if kind == 1:
        return MoveClip(data.draw(clip), data.draw(deltas), data.draw(st.sampled_from(body)))
    if kind == 2:
        return ResizeClip(data.draw(clip), data.draw(durations), data.draw(st.booleans()))
    if kind == 3:
        ident = project.new_clip_id(TrackKind.BODY)
        start = TimeExpr(data.draw(st.sampled_from([None, "t1", "t2"])), data.draw(deltas))
        content = AnimationContent(data.draw(st.sampled_from(ANIMATIONS)))
        new = Clip(ident, start, content, data.draw(durations), data.draw(st.integers(1, 3)))
        lane = data.draw(st.sampled_from(body))
        index = data.draw(st.integers(0, len(project.track(lane).clips)))
        return InsertClip(lane, new, index)
    if kind == 4:
        return RemoveClip(data.draw(clip))
    if kind == 5:
        track = data.draw(st.sampled_from(key_tracks))
        time = TimeExpr(data.draw(st.sampled_from([None, "t1"])), data.draw(deltas))
        weight = data.draw(st.sampled_from([0.0, 0.5, 1.0]))
        if track.kind is TrackKind.VISEME:
            return SetKey(track.id, VisemeKey(time, data.draw(st.sampled_from("aio")), weight))
        expression = data.draw(st.sampled_from(list(Expression)))
        return SetKey(track.id, ExpressionKey(time, expression, weight))
    if kind in (6, 7):
        track = data.draw(st.sampled_from(key_tracks))
        index = data.draw(st.integers(0, max(0, len(track.keys) - 1)))
        if kind == 6:
            return RemoveKey(track.id, index)
        return MoveKey(track.id, index, data.draw(deltas))
    if kind == 8:
        value = data.draw(st.sampled_from([None, 0, 1, 2]))
        return SetRegistration(
            data.draw(st.sampled_from(ANIMATIONS)), data.draw(st.sampled_from(JOINTS)), value
        )
    if kind == 9:
        n = len(project.characters)
        ident = f"extra{n}"
        return AddCharacter(Character(ident, f"Extra {n}"), data.draw(st.integers(0, n)))
    if kind == 10:
        ids = [c.id for c in project.characters]
        return RemoveCharacter(data.draw(st.sampled_from(ids)))
    a, b = data.draw(clip), data.draw(clip)
    if data.draw(st.booleans()):
        return SetClipField(a, "loops", data.draw(st.integers(1, 4)))
    return AddRelation(Relation(a, b, data.draw(st.sampled_from(list(AllenRelation)))))


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_undo_in_reverse_restores_the_bytes_and_redo_repeats_them(data: st.DataObject) -> None:
    project = read(EXAMPLE).project
    original, snapshot = to_bytes(project), copy.deepcopy(project)
    done: list[Command] = []
    states: list[bytes] = []
    for _ in range(data.draw(st.integers(1, 15))):
        command = draw_command(data, project)
        before = to_bytes(project)
        try:
            command.do(project)
        except (KeyError, ValueError):
            assert to_bytes(project) == before, f"refused {command.label!r} changed the project"
            continue
        done.append(command)
        states.append(to_bytes(project))
    for command in reversed(done):
        command.undo(project)
    assert to_bytes(project) == original
    assert project == snapshot
    for command, state in zip(done, states, strict=True):
        command.do(project)
        assert to_bytes(project) == state, command.label
