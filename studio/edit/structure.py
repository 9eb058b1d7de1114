"""Edits of what ties the project together: relations between clips, registration table
overrides, the head (title, settings, meta entries) and the imported animations it lists.
"""

from __future__ import annotations

from studio.edit import naming
from studio.edit.base import Change, Command, change, check_index, check_range, check_text
from studio.model.allen import AllenRelation
from studio.model.content import AnimationContent
from studio.model.kinds import TrackKind, VisemeSet
from studio.model.project import MotionRef, Project, Relation, Settings, VisemeKey

REGISTRATION_VALUES = (0, 1, 2)
"""A joint's registration: 0 free, 1 used, 2 held (two clips holding one joint conflict)."""
MAX_FRAME_RATE = 1000.0


def _relation_change(project: Project, r: Relation) -> Change:
    tracks = [project.find_clip(r.a)[0].id, project.find_clip(r.b)[0].id]
    return change([r.a, r.b], tracks, structure=True)


class AddRelation(Command):
    def __init__(self, relation: Relation, index: int | None = None) -> None:
        self.relation, self.index = relation, index
        self._at = 0

    @property
    def label(self) -> str:
        r = self.relation
        return f"Relate {r.a} {r.relation.value.replace('_', ' ')} {r.b}"

    def do(self, project: Project) -> Change:
        r = self.relation
        at = len(project.relations) if self.index is None else self.index
        check_index(project.relations, at, "relation", inserting=True)
        for end in (r.a, r.b):
            project.find_clip(end)  # KeyError for a clip that is not there
        if r.a == r.b:
            raise ValueError("a relation ties two different clips")
        if not isinstance(r.relation, AllenRelation):
            raise ValueError(f"unknown relation {r.relation!r}")
        project.relations.insert(at, r)
        self._at = at
        return _relation_change(project, r)

    def undo(self, project: Project) -> Change:
        del project.relations[self._at]
        return _relation_change(project, self.relation)


class RemoveRelation(Command):
    def __init__(self, index: int) -> None:
        self.index = index
        self._relation: Relation | None = None

    @property
    def label(self) -> str:
        r = self._relation
        if r is None:  # not done yet: all it knows is the index
            return f"Remove relation {self.index}"
        return f"Remove relation {r.a} {r.relation.value.replace('_', ' ')} {r.b}"

    def do(self, project: Project) -> Change:
        check_index(project.relations, self.index, "relation")
        self._relation = project.relations.pop(self.index)
        return _relation_change(project, self._relation)

    def undo(self, project: Project) -> Change:
        assert self._relation is not None, "undo before do"
        project.relations.insert(self.index, self._relation)
        return _relation_change(project, self._relation)


class SetRegistration(Command):
    """Overrides the library's registration of one joint for one animation; None removes the
    override. An animation's table goes when its last override does, and comes back on undo.
    """

    def __init__(self, animation: str, joint: str, value: int | None) -> None:
        self.animation, self.joint, self.value = animation, joint, value
        self._table: dict[str, int] | None = None
        self._before: dict[str, int] = {}
        self._order: list[str] = []

    @property
    def label(self) -> str:
        return f"Set registration of {self.joint} in {self.animation}"

    def do(self, project: Project) -> Change:
        check_text(self.animation, "the animation")
        check_text(self.joint, "the joint")
        v = self.value
        if v is not None and (isinstance(v, bool) or v not in REGISTRATION_VALUES):
            raise ValueError(f"a registration value is 0, 1 or 2, not {v!r}")
        reg = project.registration
        # Keep the table object itself, so whoever holds it still sees the project's table.
        self._table = reg.get(self.animation)
        self._before = dict(self._table or {})
        self._order = list(reg)
        table = reg.setdefault(self.animation, {})
        if v is None:
            table.pop(self.joint, None)
        else:
            table[self.joint] = int(v)
        if not table:
            del reg[self.animation]
        return self._change(project)

    def undo(self, project: Project) -> Change:
        reg = project.registration
        reg.pop(self.animation, None)
        if self._table is not None:
            self._table.clear()
            self._table.update(self._before)
            reg[self.animation] = self._table
            # Put the animation back at its place among the others.
            items = [(k, reg[k]) for k in self._order]
            reg.clear()
            reg.update(items)
        return self._change(project)

    def _change(self, project: Project) -> Change:
        """The clips that play this animation: their conflicts may have changed."""
        hits = [
            (t.id, c.id)
            for t, c in project.clips()
            if isinstance(c.content, AnimationContent) and c.content.animation == self.animation
        ]
        return change([c for _, c in hits], [t for t, _ in hits])


class SetTitle(Command):
    def __init__(self, title: str) -> None:
        self.title = title
        self._old = ""

    @property
    def label(self) -> str:
        return f"Rename project to {naming.quoted(self.title)}"

    def do(self, project: Project) -> Change:
        check_text(self.title, "the title")
        self._old = project.title
        # A saved title is read back with its white space collapsed; store what will be read.
        project.title = " ".join(self.title.split())
        return Change(head=True)

    def undo(self, project: Project) -> Change:
        project.title = self._old
        return Change(head=True)


class SetSettings(Command):
    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self._old: Settings | None = None

    @property
    def label(self) -> str:
        return "Change project settings"

    def do(self, project: Project) -> Change:
        s = self.settings
        check_range(s.frame_rate, "frame_rate", 0.0, MAX_FRAME_RATE, low_open=True)
        if not isinstance(s.viseme_set, VisemeSet):
            raise ValueError(f"unknown viseme set {s.viseme_set!r}")
        stray = sorted(
            {
                k.viseme
                for t in project.tracks
                if t.kind is TrackKind.VISEME
                for k in t.keys
                if isinstance(k, VisemeKey) and k.viseme not in s.viseme_set.visemes
            }
        )
        if stray:
            raise ValueError(
                f"visemes {', '.join(stray)} are not in the {s.viseme_set.value} set; "
                "change those keys first"
            )
        self._old = project.settings
        project.settings = s
        return self._change(project)

    def undo(self, project: Project) -> Change:
        assert self._old is not None, "undo before do"
        project.settings = self._old
        return self._change(project)

    @staticmethod
    def _change(project: Project) -> Change:
        # The viseme set decides how viseme tracks draw their keys.
        visemes = [t.id for t in project.tracks if t.kind is TrackKind.VISEME]
        return Change(tracks=frozenset(visemes), head=True)


class SetMeta(Command):
    """Sets the head's meta entry `name` to `content`, or removes it when `content` is None
    (the director's rules override is one: `director_rules`)."""

    def __init__(self, name: str, content: str | None, label: str = "") -> None:
        self.name, self.content = name, content
        self._label = label
        self._old: str | None = None

    @property
    def label(self) -> str:
        return self._label or f"Set {self.name}"

    def do(self, project: Project) -> Change:
        check_text(self.name, "the meta entry's name")
        self._old = project.meta.get(self.name)
        self._put(project, self.content)
        return Change(head=True)

    def undo(self, project: Project) -> Change:
        self._put(project, self._old)
        return Change(head=True)

    def _put(self, project: Project, content: str | None) -> None:
        if content is None:
            project.meta.pop(self.name, None)
        else:
            project.meta[self.name] = content


class AddMotion(Command):
    """Lists an imported animation in the project (its motion file is written beside it)."""

    def __init__(self, ref: MotionRef) -> None:
        self.ref = ref

    @property
    def label(self) -> str:
        return f"Import animation {self.ref.name}"

    def do(self, project: Project) -> Change:
        check_text(self.ref.name, "the animation's name")
        if any(m.name == self.ref.name for m in project.motions):
            raise ValueError(f"the project already has an animation '{self.ref.name}'")
        project.motions.append(self.ref)
        return Change(structure=True)

    def undo(self, project: Project) -> Change:
        project.motions.remove(self.ref)
        return Change(structure=True)
