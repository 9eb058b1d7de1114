"""Each edit command does what a user would see, undoes to the very bytes it started from, and
redoes to the same bytes; a command that cannot apply raises and changes nothing."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from studio.core.time import TimeExpr
from studio.edit import (
    AddCharacter,
    AddMotion,
    AddProp,
    AddRelation,
    Change,
    Command,
    InsertClip,
    Macro,
    MoveClip,
    MoveKey,
    RemoveCharacter,
    RemoveClip,
    RemoveKey,
    RemoveProp,
    RemoveRelation,
    ResizeClip,
    SetCharacterField,
    SetClipField,
    SetContentField,
    SetKey,
    SetMeta,
    SetPropField,
    SetRegistration,
    SetSettings,
    SetTitle,
    merge_changes,
)
from studio.formats.eml import read, read_bytes, to_bytes
from studio.model.allen import AllenRelation
from studio.model.content import AnimationContent, CameraShotContent, SpeechContent
from studio.model.kinds import Expression, Handedness, PropClass, VisemeSet
from studio.model.markup import Markup
from studio.model.project import (
    Character,
    Clip,
    ExpressionKey,
    MotionRef,
    Project,
    Prop,
    Relation,
    Settings,
    VisemeKey,
)


def walk(clip_id: str = "c9", start_s: float = 0.0, duration_s: float = 1.0) -> Clip:
    return Clip(clip_id, TimeExpr.at(start_s), AnimationContent("walk"), duration_s)


@pytest.fixture
def project(hello_world_path: Path) -> Project:
    """Hello world, plus Mary, three body clips (c3 starting at Mary's wave), two relations, a
    registration override, a prop, a viseme key and a camera shot."""
    p = read(hello_world_path).project
    wave = Clip("c2", TimeExpr("t1", 0.5), AnimationContent("wave", 1.5), 1.0, time_id="w1")
    setup: list[Command] = [
        AddCharacter(Character("mary", "Mary", loa=1, scale=0.9)),
        InsertClip("actor/lower_body", Clip("c1", TimeExpr.at(0), AnimationContent("walk"), 2, 2)),
        InsertClip("mary/upper_body", wave),
        InsertClip("mary/right_arm", Clip("c3", TimeExpr("w1", 0.2), AnimationContent("point"), 1)),
        AddRelation(Relation("c2", "c1", AllenRelation.DURING)),
        AddRelation(Relation("g1", "c1", AllenRelation.DURING)),
        SetRegistration("wave", "r_shoulder", 2),
        AddProp(Prop("cup1", "cup", PropClass.SMALL, "Cup", (0.5, 0.9, 0.2))),
        SetKey("mary/viseme", VisemeKey(TimeExpr.at(0.3), "o")),
        InsertClip("camera", Clip("cam1", TimeExpr.at(0), CameraShotContent("actor"), 3.0)),
    ]
    for command in setup:
        command.do(p)
    return p


def exercise(project: Project, command: Command) -> Change:
    """Do, undo, redo: undo restores the bytes (and the model) exactly, redo gives the bytes of
    the first do, and what was done saves to a file that loads back to the same bytes."""
    before, snapshot = to_bytes(project), copy.deepcopy(project)
    change = command.do(project)
    after = to_bytes(project)
    assert after != before, "the command changed nothing"
    assert to_bytes(read_bytes(after).project) == after
    assert command.undo(project) == change
    assert to_bytes(project) == before
    assert project == snapshot
    assert command.do(project) == change
    assert to_bytes(project) == after
    return change


def refused(project: Project, command: Command, error: type[Exception]) -> None:
    before, snapshot = to_bytes(project), copy.deepcopy(project)
    with pytest.raises(error):
        command.do(project)
    assert to_bytes(project) == before
    assert project == snapshot


def test_fixture_loads_back(project: Project) -> None:
    data = to_bytes(project)
    assert to_bytes(read_bytes(data).project) == data


# -- clips ---------------------------------------------------------------------------------


def test_insert_clip_appends_or_goes_at_index(project: Project) -> None:
    change = exercise(project, InsertClip("actor/lower_body", walk("c9", 4.0)))
    assert [c.id for c in project.track("actor/lower_body").clips] == ["c1", "c9"]
    assert change.ids == {"c9"} and change.tracks == {"actor/lower_body"}
    exercise(project, InsertClip("actor/lower_body", walk("c10"), index=0))
    assert [c.id for c in project.track("actor/lower_body").clips] == ["c10", "c1", "c9"]


def test_insert_clip_refuses_what_does_not_fit(project: Project) -> None:
    refused(project, InsertClip("nobody/lower_body", walk()), KeyError)
    refused(project, InsertClip("actor/gesture", walk()), ValueError)  # wrong kind
    refused(project, InsertClip("actor/viseme", walk()), ValueError)  # a key track
    refused(project, InsertClip("actor/head", walk("c1")), ValueError)  # id in use
    refused(project, InsertClip("actor/head", walk("mary")), ValueError)  # a character's id
    refused(project, InsertClip("actor/head", walk(duration_s=-1.0)), ValueError)
    refused(project, InsertClip("actor/head", walk(), index=5), KeyError)
    late = Clip("c9", TimeExpr("nope", 1.0), AnimationContent("walk"), 1.0)
    refused(project, InsertClip("actor/head", late), ValueError)  # unknown time id
    twice = Clip("c9", TimeExpr.at(0), AnimationContent("walk"), 1.0, time_id="t1")
    refused(project, InsertClip("actor/head", twice), ValueError)  # t1 is the speech's
    speech = Clip("s9", TimeExpr.at(0), SpeechContent(Markup.plain("Hi")), 1.0)
    refused(project, InsertClip("mary/speech", speech), ValueError)  # speech has no duration


def test_remove_clip_takes_its_relations_and_undo_restores_them(project: Project) -> None:
    relations = list(project.relations)
    change = exercise(project, RemoveClip("g1"))
    assert "g1" not in project.ids()
    assert [c.id for c in project.track("actor/gesture").clips] == ["g2"]
    assert project.relations == [relations[0]]
    assert change.structure


def test_remove_clip_at_the_front_restores_order(project: Project) -> None:
    exercise(project, RemoveClip("c1"))
    assert project.relations == []


def test_remove_clip_refuses_one_whose_times_others_use(project: Project) -> None:
    refused(project, RemoveClip("s1"), ValueError)  # g1 starts at t1-0.1s
    refused(project, RemoveClip("c2"), ValueError)  # c3 starts at w1+0.2s
    refused(project, RemoveClip("zz"), KeyError)


def test_move_clip_by_delta_keeps_its_reference(project: Project) -> None:
    exercise(project, MoveClip("g1", 0.3))
    assert project.clip("g1").start == TimeExpr("t1", 0.2)
    assert b'time="t1+0.2s"' in to_bytes(project)
    exercise(project, MoveClip("c1", -0.25))
    assert project.clip("c1").start == TimeExpr.at(-0.25)


def test_move_clip_to_another_track(project: Project) -> None:
    change = exercise(project, MoveClip("c1", 1.0, to_track_id="mary/lower_body"))
    assert project.find_clip("c1")[0].id == "mary/lower_body"
    assert project.clip("c1").start == TimeExpr.at(1.0)
    assert change.tracks == {"actor/lower_body", "mary/lower_body"}
    refused(project, MoveClip("c1", 0.0, to_track_id="mary/speech"), ValueError)
    refused(project, MoveClip("c1", 0.0, to_track_id="nowhere"), KeyError)
    refused(project, MoveClip("c1", float("nan")), ValueError)


def test_move_clip_back_to_its_old_index_on_undo(project: Project) -> None:
    InsertClip("actor/lower_body", walk("c9", 5.0)).do(project)
    exercise(project, MoveClip("c1", 0.0, to_track_id="actor/head"))
    assert [c.id for c in project.track("actor/lower_body").clips] == ["c9"]


def test_resize_clip(project: Project) -> None:
    exercise(project, ResizeClip("c1", 3.0))
    clip = project.clip("c1")
    assert (clip.start, clip.duration_s) == (TimeExpr.at(0), 3.0)


def test_resize_clip_keeping_its_end(project: Project) -> None:
    # c1 plays 2 s twice from 0: it ends at 4 s, and still does with 1.5 s passes.
    exercise(project, ResizeClip("c1", 1.5, keep_end=True))
    clip = project.clip("c1")
    assert clip.start == TimeExpr.at(1.0) and clip.duration_s == 1.5


def test_resize_clip_refuses(project: Project) -> None:
    refused(project, ResizeClip("c1", -1.0), ValueError)
    refused(project, ResizeClip("c1", 0.0), ValueError)
    refused(project, ResizeClip("s1", 1.0), ValueError)  # speech lasts as long as its words
    refused(project, ResizeClip("nope", 1.0), KeyError)


def test_set_clip_fields(project: Project) -> None:
    exercise(project, SetClipField("c1", "loops", 3))
    assert project.clip("c1").loops == 3
    exercise(project, SetClipField("c1", "time_id", "walk1"))
    exercise(project, SetClipField("c1", "start", TimeExpr("t2", 0.1)))
    assert b'timeId="walk1"' in to_bytes(project)
    exercise(project, SetClipField("c1", "content", AnimationContent("run")))
    assert project.clip("c1").name == "run"
    exercise(project, SetClipField("c1", "duration_s", 0.5))


def test_set_clip_field_refuses(project: Project) -> None:
    refused(project, SetClipField("c1", "loops", 0), ValueError)
    refused(project, SetClipField("c1", "loops", 1.5), ValueError)
    refused(project, SetClipField("c1", "id", "c7"), ValueError)
    refused(project, SetClipField("c1", "duration_s", None), ValueError)
    refused(project, SetClipField("s1", "duration_s", 2.0), ValueError)
    refused(project, SetClipField("c1", "content", CameraShotContent("actor")), ValueError)
    refused(project, SetClipField("c1", "start", TimeExpr("nope")), ValueError)
    refused(project, SetClipField("c1", "time_id", "t2"), ValueError)  # the speech's marker
    refused(project, SetClipField("c1", "time_id", "bad-id"), ValueError)
    refused(project, SetClipField("s1", "time_id", None), ValueError)  # g1 refers to t1
    # s1 at w1 would need c2, which starts at t1, which is s1's own start: a cycle.
    refused(project, SetClipField("s1", "start", TimeExpr("w1")), ValueError)
    refused(project, SetClipField("zz", "loops", 2), KeyError)


def test_set_content_field(project: Project) -> None:
    exercise(project, SetContentField("c2", "speed", 2.0))
    content = project.clip("c2").content
    assert isinstance(content, AnimationContent) and content.speed == 2.0
    exercise(project, SetContentField("g1", "handedness", Handedness.LEFT))
    assert b'handedness="left"' in to_bytes(project)


def test_set_content_field_refuses(project: Project) -> None:
    refused(project, SetContentField("c2", "speed", 0.0), ValueError)
    refused(project, SetContentField("c2", "weight", 2.0), ValueError)
    refused(project, SetContentField("c2", "colour", 1), ValueError)
    refused(project, SetContentField("g1", "handedness", "left"), ValueError)  # not the enum
    refused(project, SetContentField("s1", "markup", Markup.plain("Hi")), ValueError)  # t2 used


# -- keys ----------------------------------------------------------------------------------


def test_set_key_adds_a_key(project: Project) -> None:
    key = ExpressionKey(TimeExpr("t2"), Expression.SURPRISE, 0.5)
    exercise(project, SetKey("actor/expression", key))
    assert project.track("actor/expression").keys[-1] == key


def test_set_key_replaces_the_key_for_the_same_target_and_time(project: Project) -> None:
    key = VisemeKey(TimeExpr.at(0.3), "o", 0.4)
    exercise(project, SetKey("mary/viseme", key))
    assert project.track("mary/viseme").keys == [key]
    exercise(project, SetKey("mary/viseme", VisemeKey(TimeExpr.at(0.3), "a")))
    keys = project.track("mary/viseme").keys
    assert [k.viseme for k in keys if isinstance(k, VisemeKey)] == ["o", "a"]


def test_set_key_refuses(project: Project) -> None:
    viseme = VisemeKey(TimeExpr.at(0.3), "o")
    refused(project, SetKey("actor/expression", viseme), ValueError)
    refused(project, SetKey("actor/gesture", viseme), ValueError)
    refused(project, SetKey("actor/viseme", VisemeKey(TimeExpr.at(0), "pbm")), ValueError)
    refused(project, SetKey("actor/viseme", VisemeKey(TimeExpr.at(0), "a", 2.0)), ValueError)
    refused(project, SetKey("actor/viseme", VisemeKey(TimeExpr("nope"), "a")), ValueError)
    refused(project, SetKey("nobody/viseme", viseme), KeyError)


def test_remove_and_move_keys(project: Project) -> None:
    exercise(project, RemoveKey("actor/expression", 0))
    assert project.track("actor/expression").keys == []
    exercise(project, MoveKey("mary/viseme", 0, 0.2))
    assert project.track("mary/viseme").keys[0].time == TimeExpr.at(0.5)
    refused(project, RemoveKey("mary/viseme", 1), KeyError)
    refused(project, MoveKey("mary/viseme", -1, 0.1), KeyError)
    refused(project, RemoveKey("mary/speech", 0), ValueError)


# -- cast ----------------------------------------------------------------------------------


def test_add_character_brings_its_ten_tracks(project: Project) -> None:
    change = exercise(project, AddCharacter(Character("john", "John")))
    tracks = [t.id for t in project.tracks_of("john")]
    assert len(tracks) == 10 and "john/lower_body" in tracks and "john/speech" in tracks
    lanes = [t.id for t in project.tracks]
    assert lanes.index("john/gesture") < lanes.index("camera")
    assert lanes.index("mary/gesture") < lanes.index("john/whole_body")
    assert change.structure and change.tracks == set(tracks)


def test_add_character_at_the_front(project: Project) -> None:
    exercise(project, AddCharacter(Character("john", "John"), index=0))
    assert [c.id for c in project.characters] == ["john", "actor", "mary"]
    assert project.tracks[0].id == "john/whole_body"


def test_add_character_refuses(project: Project) -> None:
    refused(project, AddCharacter(Character("mary", "Mary 2")), ValueError)
    refused(project, AddCharacter(Character("c1", "Clip")), ValueError)
    refused(project, AddCharacter(Character("bob", "Bob", loa=3)), ValueError)
    refused(project, AddCharacter(Character("bob", "Bob", scale=0.0)), ValueError)
    refused(project, AddCharacter(Character("bob", "")), ValueError)
    refused(project, AddCharacter(Character("bob", "Bob"), index=7), KeyError)


def test_remove_character_takes_tracks_clips_and_relations(project: Project) -> None:
    change = exercise(project, RemoveCharacter("mary"))
    assert [c.id for c in project.characters] == ["actor"]
    assert project.tracks_of("mary") == []
    assert {"c2", "c3"}.isdisjoint(project.ids())
    assert [r.a for r in project.relations] == ["g1"]
    assert {"mary", "c2", "c3"} <= change.ids and change.structure


def test_remove_character_refuses(project: Project) -> None:
    refused(project, RemoveCharacter("actor"), ValueError)  # mary's wave starts at t1
    refused(project, RemoveCharacter("nobody"), KeyError)


def test_set_character_fields(project: Project) -> None:
    exercise(project, SetCharacterField("mary", "name", "Mary Ann"))
    exercise(project, SetCharacterField("mary", "loa", 2))
    exercise(project, SetCharacterField("mary", "scale", 1.2))
    assert project.character("mary") == Character("mary", "Mary Ann", 2, 1.2)
    refused(project, SetCharacterField("mary", "loa", 3), ValueError)
    refused(project, SetCharacterField("mary", "scale", 0.0), ValueError)
    refused(project, SetCharacterField("mary", "id", "maria"), ValueError)
    refused(project, SetCharacterField("nobody", "name", "X"), KeyError)


def test_props(project: Project) -> None:
    change = exercise(project, AddProp(Prop("door", "door", PropClass.STAGE), index=0))
    assert [p.id for p in project.props] == ["door", "cup1"] and change.structure
    exercise(project, SetPropField("cup1", "position", (1.0, 0.0, 2.0)))
    exercise(project, SetPropField("cup1", "prop_class", PropClass.BIG))
    assert project.prop("cup1").position == (1.0, 0.0, 2.0)
    exercise(project, RemoveProp("cup1"))
    assert [p.id for p in project.props] == ["door"]
    refused(project, AddProp(Prop("door", "door")), ValueError)
    refused(project, SetPropField("door", "position", (1.0, 2.0)), ValueError)
    refused(project, SetPropField("door", "prop_class", "big"), ValueError)
    refused(project, RemoveProp("cup1"), KeyError)


# -- structure -----------------------------------------------------------------------------


def test_relations(project: Project) -> None:
    relation = Relation("c3", "c2", AllenRelation.STARTS)
    exercise(project, AddRelation(relation, index=0))
    assert project.relations[0] == relation
    exercise(project, RemoveRelation(1))
    assert [r.a for r in project.relations] == ["c3", "g1"]
    refused(project, AddRelation(Relation("c3", "nope", AllenRelation.MEETS)), KeyError)
    refused(project, AddRelation(Relation("c3", "c3", AllenRelation.MEETS)), ValueError)
    refused(project, RemoveRelation(2), KeyError)


def test_set_registration_adds_and_changes_overrides(project: Project) -> None:
    change = exercise(project, SetRegistration("wave", "r_elbow", 1))
    assert project.registration["wave"] == {"r_shoulder": 2, "r_elbow": 1}
    assert change.ids == {"c2"}
    exercise(project, SetRegistration("wave", "r_shoulder", 0))
    exercise(project, SetRegistration("walk", "l_hip", 2))
    assert list(project.registration) == ["wave", "walk"]


def test_set_registration_none_removes_the_last_override_and_its_table(project: Project) -> None:
    table = project.registration["wave"]
    command = SetRegistration("wave", "r_shoulder", None)
    exercise(project, command)
    assert "wave" not in project.registration
    command.undo(project)
    assert project.registration["wave"] is table and table == {"r_shoulder": 2}


def test_set_registration_refuses(project: Project) -> None:
    refused(project, SetRegistration("wave", "r_shoulder", 3), ValueError)
    refused(project, SetRegistration("wave", "", 1), ValueError)


def test_title_and_settings(project: Project) -> None:
    change = exercise(project, SetTitle("Hello,  Mary"))
    assert project.title == "Hello, Mary" and change.head
    exercise(project, SetSettings(Settings(25.0, VisemeSet.MINIMAL)))
    assert project.settings.frame_rate == 25.0
    refused(project, SetTitle("  "), ValueError)
    refused(project, SetSettings(Settings(0.0)), ValueError)
    # Mary's viseme key "o" is not an MPEG-4 viseme.
    refused(project, SetSettings(Settings(30.0, VisemeSet.MPEG4)), ValueError)


def test_meta_entries_set_replace_and_remove(project: Project) -> None:
    change = exercise(project, SetMeta("director_rules", '{"emotion_threshold": 0.5}'))
    assert project.meta["director_rules"] == '{"emotion_threshold": 0.5}' and change.head
    exercise(project, SetMeta("director_rules", "{}"))
    assert project.meta["director_rules"] == "{}"
    exercise(project, SetMeta("director_rules", None))
    assert "director_rules" not in project.meta
    refused(project, SetMeta(" ", "x"), ValueError)


def test_add_motion_lists_an_imported_animation_once(project: Project) -> None:
    ref = MotionRef("cmu_walk", "hello.assets/cmu_walk.motion.json")
    exercise(project, AddMotion(ref))
    assert project.motions == [ref]
    refused(project, AddMotion(MotionRef("cmu_walk", "other.motion.json")), ValueError)
    refused(project, AddMotion(MotionRef("", "x.motion.json")), ValueError)


# -- macros and changes ----------------------------------------------------------------------


def test_macro_does_in_order_and_undoes_in_reverse(project: Project) -> None:
    macro = Macro(
        "Walk and wave",
        [InsertClip("actor/head", walk("c9")), MoveClip("c9", 1.0), ResizeClip("c9", 2.0)],
    )
    change = exercise(project, macro)
    assert macro.label == "Walk and wave"
    assert project.clip("c9").start == TimeExpr.at(1.0) and project.clip("c9").duration_s == 2.0
    assert change.ids == {"c9"} and change.tracks == {"actor/head"}


def test_macro_whose_second_child_fails_leaves_the_project_unchanged(project: Project) -> None:
    macro = Macro("Bad", [MoveClip("c1", 1.0), ResizeClip("c1", -2.0), MoveClip("c2", 1.0)])
    refused(project, macro, ValueError)


def test_changes_merge() -> None:
    a = Change(frozenset({"c1"}), frozenset({"x/head"}))
    b = Change(frozenset({"c2"}), structure=True)
    assert merge_changes([a, b]) == Change(frozenset({"c1", "c2"}), frozenset({"x/head"}), True)
    assert merge_changes([]) == Change()


def test_every_command_has_a_label(project: Project) -> None:
    assert MoveClip("c1", 1.0).label == "Move clip c1"
    assert RemoveCharacter("mary").label == "Remove character mary"
