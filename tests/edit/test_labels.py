"""History names what each edit did, in the user's words: what was added, where, by how much."""

from __future__ import annotations

from studio.core.time import TimeExpr
from studio.edit import InsertClip, MoveClip, RemoveClip, RemoveRelation, SetKey
from studio.edit.markers import AddMarker, RemoveMarker, RenameMarker
from studio.model.allen import AllenRelation
from studio.model.content import AnimationContent, SpeechContent
from studio.model.kinds import Expression
from studio.model.markup import Markup
from studio.model.project import (
    Character,
    Clip,
    ExpressionKey,
    Project,
    Relation,
    character_tracks,
)


def two() -> Project:
    p = Project()
    for i, (ident, name) in enumerate([("mary", "Mary"), ("john", "John")]):
        p.insert_character(i, Character(ident, name), character_tracks(ident))
    return p


def test_adding_names_the_animation_and_the_body_part() -> None:
    wave = Clip("c4", TimeExpr.at(1.0), AnimationContent("wave"), 1.5)
    assert InsertClip("mary/right_arm", wave).label == "Add wave to Mary's right arm"
    sit = Clip("c5", TimeExpr.at(0.0), AnimationContent("sit_down"), 1.0)
    assert InsertClip("john/whole_body", sit).label == "Add sit down to John"
    line = Clip("s1", TimeExpr.at(0.0), SpeechContent(Markup.plain("Hello John!")))
    assert InsertClip("mary/speech", line).label == "Add Mary's line “Hello John!”"


def test_once_done_removing_and_moving_name_the_clip() -> None:
    p = two()
    wave = Clip("c4", TimeExpr.at(1.0), AnimationContent("wave"), 1.5)
    walk = Clip("c1", TimeExpr.at(0.0), AnimationContent("walk"), 4.0)
    InsertClip("mary/right_arm", wave).do(p)
    InsertClip("john/lower_body", walk).do(p)
    move = MoveClip("c1", 0.5)
    assert move.label == "Move clip c1"  # before it is done it only knows the id
    move.do(p)
    assert move.label == "Move walk (John's legs) +0.50 s"
    remove = RemoveClip("c4")
    remove.do(p)
    assert remove.label == "Remove wave from Mary's right arm"


def test_keys_relations_and_markers_say_what_they_are() -> None:
    p = two()
    joy = ExpressionKey(TimeExpr.at(1.2), Expression.JOY, 0.7)
    assert SetKey("mary/expression", joy).label == "Set joy 0.7 at 1.2s on Mary's face"
    p.tracks[0].clips.append(Clip("a", TimeExpr.at(0.0), AnimationContent("walk"), 1.0))
    p.tracks[1].clips.append(Clip("b", TimeExpr.at(1.0), AnimationContent("walk"), 1.0))
    p.relations.append(Relation("a", "b", AllenRelation.PRECEDED_BY))
    remove = RemoveRelation(0)
    remove.do(p)
    assert remove.label == "Remove relation a preceded by b"
    add = AddMarker(2.0)
    add.do(p)
    assert add.label == "Add marker M1 at 2.00 s"
    rename = RenameMarker("mk1", "Entrance")
    rename.do(p)
    assert rename.label == "Rename marker M1 to Entrance"
    gone = RemoveMarker("mk1")
    gone.do(p)
    assert gone.label == "Remove marker Entrance"
    gone.undo(p)
    assert [m.name for m in p.markers] == ["Entrance"]
