"""Edits of the cast: add and remove characters (with their tracks) and props, set their fields."""

from __future__ import annotations

import dataclasses
import math
from typing import Any, TypeVar

from studio.core.ids import slug, unique_id
from studio.edit import naming
from studio.edit.base import (
    Change,
    Command,
    change,
    check_index,
    check_like,
    check_new_id,
    check_range,
    check_text,
    check_unreferenced,
    clip_time_names,
)
from studio.model.kinds import PropClass
from studio.model.project import Character, Project, Prop, Relation, Track, character_tracks

T = TypeVar("T", Character, Prop)

CHARACTER_FIELDS = ("name", "loa", "scale", "position", "heading_deg", "voice", "rate_wpm", "pitch")
PROP_FIELDS = ("kind", "prop_class", "name", "position", "heading_deg")
SCALE_RANGE = (0.2, 5.0)
"""The scales the EML reader accepts (a fifth to five times the reference figure)."""


def check_character(character: Character) -> None:
    check_text(character.name, "a character's name")
    loa = character.loa
    if isinstance(loa, bool) or not isinstance(loa, int) or loa not in (1, 2):
        raise ValueError(f"the level of articulation is 1 or 2, not {character.loa!r}")
    check_range(character.scale, "scale", *SCALE_RANGE)
    check_position(character.position)
    check_range(character.heading_deg, "heading_deg", -360.0, 360.0)
    check_text(character.voice, "a character's voice")
    check_range(character.rate_wpm, "rate_wpm", 80, 450)
    check_range(character.pitch, "pitch", 0, 100)


def check_position(position: object) -> None:
    if not (
        isinstance(position, tuple)
        and len(position) == 3
        and all(isinstance(x, int | float) and math.isfinite(x) for x in position)
    ):
        raise ValueError(f"a position is three finite numbers (x, y, z), not {position!r}")


def check_prop(prop: Prop) -> None:
    check_text(prop.kind, "a prop's kind")
    if not isinstance(prop.prop_class, PropClass):
        raise ValueError(f"unknown prop class {prop.prop_class!r}")
    if not isinstance(prop.name, str):
        raise ValueError(f"a prop's name is text, not {prop.name!r}")
    check_position(prop.position)
    check_range(prop.heading_deg, "heading_deg", -360.0, 360.0)


class AddCharacter(Command):
    """Adds a character with its ten empty tracks, in the lanes of its cast position."""

    def __init__(self, character: Character, index: int | None = None) -> None:
        self.character, self.index = character, index

    @property
    def label(self) -> str:
        return f"Add character {self.character.name}"

    def do(self, project: Project) -> Change:
        at = len(project.characters) if self.index is None else self.index
        check_index(project.characters, at, "character", inserting=True)
        check_new_id(project, self.character.id)
        check_character(self.character)
        tracks = character_tracks(self.character.id)
        project.insert_character(at, self.character, tracks)
        return change([self.character.id], [t.id for t in tracks], structure=True)

    def undo(self, project: Project) -> Change:
        _, _, tracks = project.remove_character(self.character.id)
        return change([self.character.id], [t.id for t in tracks], structure=True)


def character_named(project: Project, name: str) -> tuple[str, list[Command]]:
    """The id of the character `name` is the id or the name of, and no command; or, when the
    project has none, a new id and the AddCharacter that brings that character in."""
    for c in project.characters:
        if name in (c.id, c.name):
            return c.id, []
    ident = unique_id(slug(name, "actor"), project.ids())
    return ident, [AddCharacter(Character(ident, name))]


class RemoveCharacter(Command):
    """Removes a character, its tracks (clips and keys) and the relations on its clips."""

    def __init__(self, character_id: str) -> None:
        self.character_id = character_id
        self._index = 0
        self._character: Character | None = None
        self._tracks: list[tuple[int, Track]] = []
        self._relations: list[tuple[int, Relation]] = []

    @property
    def label(self) -> str:
        if self._character is None:  # not done yet: all it knows is the id
            return f"Remove character {self.character_id}"
        return f"Remove character {self._character.name or self.character_id}"

    def do(self, project: Project) -> Change:
        character = project.character(self.character_id)
        tracks = [(i, t) for i, t in enumerate(project.tracks) if t.character_id == character.id]
        clips = frozenset(c.id for _, t in tracks for c in t.clips)
        names = {n for _, t in tracks for c in t.clips for n in clip_time_names(c)}
        check_unreferenced(project, names, clips, frozenset(t.id for _, t in tracks))
        self._index = project.characters.index(character)
        self._character, self._tracks = character, tracks
        self._relations = [(i, r) for i, r in enumerate(project.relations) if clips & {r.a, r.b}]
        for i, _ in reversed(self._relations):
            del project.relations[i]
        for i, _ in reversed(tracks):
            del project.tracks[i]
        del project.characters[self._index]
        return self._change(clips)

    def undo(self, project: Project) -> Change:
        assert self._character is not None, "undo before do"
        project.characters.insert(self._index, self._character)
        # Back at their own lane indices, not recomputed: the project reads exactly as before.
        for i, t in self._tracks:
            project.tracks.insert(i, t)
        for i, r in self._relations:
            project.relations.insert(i, r)
        return self._change(frozenset(c.id for _, t in self._tracks for c in t.clips))

    def _change(self, clips: frozenset[str]) -> Change:
        tracks = [t.id for _, t in self._tracks]
        return change({self.character_id} | clips, tracks, structure=True)


class SetCharacterField(Command):
    """Sets one of a character's fields: name, loa (1 or 2), scale, position, heading, voice."""

    def __init__(self, character_id: str, field: str, value: Any) -> None:
        self.character_id, self.field, self.value = character_id, field, value
        self._old: Any = None

    @property
    def label(self) -> str:
        return f"Set {self.field.replace('_', ' ')} of {naming.person(self.character_id)}"

    def do(self, project: Project) -> Change:
        character = project.character(self.character_id)
        if self.field not in CHARACTER_FIELDS:
            raise ValueError(f"{self.field!r} is not one of {', '.join(CHARACTER_FIELDS)}")
        old = getattr(character, self.field)
        check_like(old, self.value, self.field)
        check_character(_replaced(character, self.field, self.value))
        self._old = old
        setattr(character, self.field, self.value)
        return change([character.id])

    def undo(self, project: Project) -> Change:
        setattr(project.character(self.character_id), self.field, self._old)
        return change([self.character_id])


class AddProp(Command):
    def __init__(self, prop: Prop, index: int | None = None) -> None:
        self.prop, self.index = prop, index
        self._at = 0

    @property
    def label(self) -> str:
        return f"Add prop {self.prop.name or self.prop.id}"

    def do(self, project: Project) -> Change:
        at = len(project.props) if self.index is None else self.index
        check_index(project.props, at, "prop", inserting=True)
        check_new_id(project, self.prop.id)
        check_prop(self.prop)
        project.props.insert(at, self.prop)
        self._at = at
        return change([self.prop.id], structure=True)

    def undo(self, project: Project) -> Change:
        del project.props[self._at]
        return change([self.prop.id], structure=True)


class RemoveProp(Command):
    def __init__(self, prop_id: str) -> None:
        self.prop_id = prop_id
        self._index = 0
        self._prop: Prop | None = None

    @property
    def label(self) -> str:
        return f"Remove prop {self.prop_id.replace('_', ' ')}"

    def do(self, project: Project) -> Change:
        prop = project.prop(self.prop_id)
        self._index, self._prop = project.props.index(prop), prop
        del project.props[self._index]
        return change([self.prop_id], structure=True)

    def undo(self, project: Project) -> Change:
        assert self._prop is not None, "undo before do"
        project.props.insert(self._index, self._prop)
        return change([self.prop_id], structure=True)


class SetPropField(Command):
    """Sets a prop's `kind`, `prop_class`, `name`, `position` or `heading_deg` (-360 to 360)."""

    def __init__(self, prop_id: str, field: str, value: Any) -> None:
        self.prop_id, self.field, self.value = prop_id, field, value
        self._old: Any = None

    @property
    def label(self) -> str:
        return f"Set {self.field.replace('_', ' ')} of prop {self.prop_id.replace('_', ' ')}"

    def do(self, project: Project) -> Change:
        prop = project.prop(self.prop_id)
        if self.field not in PROP_FIELDS:
            raise ValueError(f"{self.field!r} is not one of {', '.join(PROP_FIELDS)}")
        check_prop(_replaced(prop, self.field, self.value))
        self._old = getattr(prop, self.field)
        setattr(prop, self.field, self.value)
        return change([prop.id])

    def undo(self, project: Project) -> Change:
        setattr(project.prop(self.prop_id), self.field, self._old)
        return change([self.prop_id])


def _replaced(item: T, field: str, value: Any) -> T:
    """A copy of `item` with the new value, to check before the real one changes."""
    return dataclasses.replace(item, **{field: value})
