"""Reading EML projects into studio.model, with a `FILE:LINE:COL` problem for anything wrong.

The reader checks what the schema cannot say (references, cycles, ranges, unique ids) and gives
plain messages for what it can; the RELAX NG schema (studio/data/eml.rng) then validates the
same document, so the two cannot drift apart unnoticed.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field

from lxml import etree

from studio.core.errors import Problem, Severity, SourceLocation
from studio.core.ids import is_valid_id, next_id, unique_id
from studio.core.time import TIME_ID_PATTERN
from studio.engine.library import MotionLibrary
from studio.formats.eml.clips import ClipReader
from studio.formats.eml.values import Values
from studio.formats.eml.versions import SCHEMA_VERSION, upgrade
from studio.formats.xml_source import XmlSource
from studio.model.allen import AllenRelation
from studio.model.content import ID_PREFIX, AnimationContent
from studio.model.kinds import BodyChannel, PropClass, TrackKind, VisemeSet
from studio.model.project import (
    Character,
    Clip,
    Marker,
    MotionRef,
    Project,
    Prop,
    Relation,
    Settings,
    Track,
    character_tracks,
    track_id,
)
from studio.model.schedule import Subject, resolve

ROOT = "eml"
DEFAULT_CHARACTER = Character("actor", "Actor")
"""Who performs the paper-style elements placed directly in <eml> when no character is declared."""

LOOSE_ELEMENTS = {
    "voice-text": TrackKind.SPEECH,
    "gesture-key": TrackKind.GESTURE,
    "body-set-control-parameter": TrackKind.EXPRESSION,
}
ROOT_ELEMENTS = (
    "head",
    "character",
    "prop",
    "motion",
    "registration",
    "timeline",
    "relations",
    "markers",
    *LOOSE_ELEMENTS,
)
_TIME_ID_RE = re.compile(rf"^{TIME_ID_PATTERN}$")


@dataclass
class LoadResult:
    project: Project
    warnings: list[Problem] = field(default_factory=list)
    motion_locations: dict[str, SourceLocation] = field(default_factory=dict)
    """Where each <motion> reference stands, for messages about its file."""
    library: MotionLibrary = field(default_factory=MotionLibrary)
    """The motion library this project plays with: built-in animations plus its imports."""


class EmlReader:
    def __init__(
        self,
        source: XmlSource,
        default_title: str = "Untitled",
        known_animations: frozenset[str] | None = None,
    ) -> None:
        self.source = source
        self.known_animations = known_animations
        self.motion_elements: dict[str, etree._Element] = {}
        self.v = Values(source)
        self.project = Project(title=default_title)
        self.clips = ClipReader(self.v, self.project)
        self.subjects: dict[Subject, tuple[etree._Element, str]] = {}
        self.ids: dict[str, etree._Element] = {}
        self.unnamed: list[tuple[Clip, TrackKind, etree._Element]] = []
        self.time_id_defs: list[tuple[str, etree._Element, str]] = []

    # -- top level -----------------------------------------------------------------------
    def read(self) -> LoadResult:
        root = self.source.root
        if root.tag != ROOT:
            self.v.error(
                root, f"not an EML project: the root element is <{root.tag}>, expected <eml>"
            )
            return LoadResult(self.project, self.v.problems)
        self.v.check_attributes(root, required=(), optional=("version",))
        version = self.v.integer(root, "version", SCHEMA_VERSION, low=1)
        if version is not None and version > SCHEMA_VERSION:
            self.v.error(
                root,
                f"written by a newer studio (EML version {version}; this one reads up to"
                f" {SCHEMA_VERSION})",
                "version",
            )
        children = list(root.iterchildren(etree.Element))
        by_tag = {tag: [c for c in children if c.tag == tag] for tag in ROOT_ELEMENTS}
        for c in children:
            if c.tag not in ROOT_ELEMENTS:
                self.v.unknown_element(c, ROOT, ROOT_ELEMENTS)
        for i, head in enumerate(by_tag["head"]):
            if i:
                self.v.error(head, "an EML project has one <head>")
            else:
                self._head(head)
        for el in by_tag["character"]:
            self._character(el)
        for el in by_tag["prop"]:
            self._prop(el)
        for el in by_tag["motion"]:
            self._motion_ref(el)
        for el in by_tag["registration"]:
            self._registration(el)
        for el in by_tag["timeline"]:
            self._timeline(el)
        self._loose([c for c in children if c.tag in LOOSE_ELEMENTS])
        self._assign_ids()
        for el in by_tag["relations"]:
            self._relations(el)
        for el in by_tag["markers"]:
            self._markers(el)
        self._check_time_ids()
        self._check_animations()
        self._schedule()
        places = {n: self.source.location(el, "src") for n, el in self.motion_elements.items()}
        return LoadResult(self.project, list(self.v.problems), places)

    def _errors(self) -> bool:
        return any(p.severity is Severity.ERROR for p in self.v.problems)

    def _claim_id(self, el: etree._Element, ident: str, attribute: str = "id") -> bool:
        if not is_valid_id(ident):
            self.v.error(el, f"'{ident}' is not a valid id (letters, digits, _ . -)", attribute)
            return False
        if ident in self.ids:
            first = self.ids[ident]
            self.v.error(
                el,
                f"id '{ident}' is already used by the <{first.tag}> at line {first.sourceline}",
                attribute,
            )
            return False
        self.ids[ident] = el
        return True

    # -- head, cast, props ---------------------------------------------------------------
    def _head(self, el: etree._Element) -> None:
        self.v.check_attributes(el, ())
        seen: set[str] = set()
        for child in el.iterchildren(etree.Element):
            if child.tag in ("title", "settings"):
                if child.tag in seen:
                    self.v.error(child, f"<head> has one <{child.tag}>")
                    continue
                seen.add(str(child.tag))
            if child.tag == "title":
                self.v.check_attributes(child, ())
                self.project.title = " ".join((child.text or "").split()) or self.project.title
            elif child.tag == "settings":
                self.v.check_attributes(child, (), ("frame-rate", "viseme-set"))
                rate = self.v.number(child, "frame-rate", 30.0, low=0.0, high=1000.0, low_open=True)
                vset = self.v.enum(child, "viseme-set", VisemeSet, VisemeSet.MINIMAL)
                self.project.settings = Settings(rate or 30.0, vset or VisemeSet.MINIMAL)
            elif child.tag == "meta":
                if self.v.check_attributes(child, ("name", "content")):
                    self.project.meta[child.get("name", "")] = child.get("content", "")
            else:
                self.v.unknown_element(child, "head", ("title", "settings", "meta"))

    def _character(self, el: etree._Element) -> None:
        self.v.check_attributes(
            el, ("id",), ("name", "loa", "scale", "position", "heading", "voice", "rate", "pitch")
        )
        ident = el.get("id")
        if ident is None or not self._claim_id(el, ident):
            return
        name = el.get("name") or ident.capitalize()
        loa = self.v.integer(el, "loa", 2, low=1, high=2)
        scale = self.v.number(el, "scale", 1.0, low=0.2, high=5.0)
        pos = self.v.vector(el, "position", 3, (0.0, 0.0, 0.0))
        heading = self.v.number(el, "heading", 0.0, low=-360.0, high=360.0)
        x, y, z = pos if pos is not None else (0.0, 0.0, 0.0)
        voice = el.get("voice", "en").strip() or "en"
        rate = self.v.integer(el, "rate", 175, low=80, high=450)
        pitch = self.v.integer(el, "pitch", 50, low=0, high=100)
        character = Character(
            ident,
            name,
            loa or 2,
            scale or 1.0,
            (x, y, z),
            heading or 0.0,
            voice,
            rate or 175,
            50 if pitch is None else pitch,
        )
        self.project.insert_character(
            len(self.project.characters), character, character_tracks(ident)
        )

    def _prop(self, el: etree._Element) -> None:
        self.v.check_attributes(el, ("id", "kind"), ("class", "name", "position", "heading"))
        ident = el.get("id")
        if ident is None or not self._claim_id(el, ident):
            return
        pclass = self.v.enum(el, "class", PropClass, PropClass.SMALL)
        pos = self.v.vector(el, "position", 3, (0.0, 0.0, 0.0))
        heading = self.v.number(el, "heading", 0.0, low=-360.0, high=360.0)
        x, y, z = pos if pos is not None else (0.0, 0.0, 0.0)
        self.project.props.append(
            Prop(
                ident,
                el.get("kind", ""),
                pclass or PropClass.SMALL,
                el.get("name", ""),
                (x, y, z),
                heading or 0.0,
            )
        )

    def _motion_ref(self, el: etree._Element) -> None:
        if not self.v.check_attributes(el, ("name", "src")):
            return
        name, src = el.get("name", ""), el.get("src", "")
        if not name.strip() or not src.strip():
            self.v.error(el, "a <motion> needs a name and the path of its motion file")
        elif name in self.motion_elements:
            self.v.error(el, f"the project already has a motion named '{name}'", "name")
        else:
            self.motion_elements[name] = el
            self.project.motions.append(MotionRef(name, src))

    def _check_animations(self) -> None:
        if self.known_animations is None:
            return
        known = self.known_animations | set(self.motion_elements)
        for _, clip in self.project.clips():
            if isinstance(clip.content, AnimationContent) and clip.content.animation not in known:
                el, _ = self.subjects[("clip", clip.id)]
                hint = difflib.get_close_matches(clip.content.animation, sorted(known), 3, 0.5)
                also = f" (did you mean {', '.join(hint)}?)" if hint else ""
                self.v.error(el, f"unknown animation '{clip.content.animation}'{also}", "name")

    def _registration(self, el: etree._Element) -> None:
        self.v.check_attributes(el, ("animation",))
        anim = el.get("animation", "")
        table = self.project.registration.setdefault(anim, {})
        for child in el.iterchildren(etree.Element):
            if child.tag != "joint":
                self.v.unknown_element(child, "registration", ("joint",))
                continue
            if not self.v.check_attributes(child, ("name", "value")):
                continue
            joint = child.get("name", "")
            value = self.v.integer(child, "value", low=0, high=2)
            if joint in table:
                self.v.error(child, f"joint '{joint}' is registered twice for '{anim}'", "name")
            elif value is not None:
                table[joint] = value

    # -- timeline ------------------------------------------------------------------------
    def _timeline(self, el: etree._Element) -> None:
        self.v.check_attributes(el, ())
        for child in el.iterchildren(etree.Element):
            if child.tag != "track":
                self.v.unknown_element(child, "timeline", ("track",))
                continue
            track = self._track_of(child)
            if track is not None:
                for item in child.iterchildren(etree.Element):
                    self._item(track, item)

    def _track_of(self, el: etree._Element) -> Track | None:
        self.v.check_attributes(el, ("kind",), ("character", "channel"))
        kind = self.v.enum(el, "kind", TrackKind)
        if kind is None:
            return None
        character = el.get("character")
        channel: BodyChannel | None = None
        if kind.is_scene:
            for name in ("character", "channel"):
                if el.get(name) is not None:
                    self.v.error(
                        el, f"a {kind.value} track belongs to the scene: no '{name}'", name
                    )
            return self.project.track(kind.value)
        if character is None:
            self.v.error(el, f"a {kind.value} track needs the attribute 'character'")
            return None
        if kind is TrackKind.BODY:
            channel = self.v.enum(el, "channel", BodyChannel)
            if el.get("channel") is None:
                self.v.error(el, "a body track needs the attribute 'channel'")
            if channel is None:
                return None
        elif el.get("channel") is not None:
            self.v.error(el, "only body tracks have a 'channel'", "channel")
        try:
            return self.project.track(track_id(kind, character, channel))
        except KeyError:
            known = ", ".join(c.id for c in self.project.characters) or "none declared"
            self.v.error(el, f"unknown character '{character}' (characters: {known})", "character")
            return None

    def _item(self, track: Track, el: etree._Element) -> None:
        result = self.clips.read(track, el)
        if result is None:
            return
        if isinstance(result, Clip):
            if result.id:
                if not self._claim_id(el, result.id):
                    return
            else:
                self.unnamed.append((result, track.kind, el))
            track.clips.append(result)
            self.subjects[("clip", result.id or f"#{id(result)}")] = (el, "time")
            if result.time_id:
                self.time_id_defs.append((result.time_id, el, "timeId"))
        else:
            self.subjects[("key", track.id, str(len(track.keys)))] = (el, "time")
            track.keys.append(result)
        for marker in self.clips.last_markers:
            self.subjects[("marker", marker.get("name", ""))] = (marker, "name")
            self.time_id_defs.append((marker.get("name", ""), marker, "name"))

    def _loose(self, elements: list[etree._Element]) -> None:
        if not elements:
            return
        if not self.project.characters:
            c = DEFAULT_CHARACTER
            character = Character(unique_id(c.id, self.ids), c.name, c.loa, c.scale)
            self.ids[character.id] = elements[0]
            self.project.insert_character(0, character, character_tracks(character.id))
        owner = self.project.characters[0].id
        for el in elements:
            kind = LOOSE_ELEMENTS[str(el.tag)]
            self._item(self.project.track(track_id(kind, owner, None)), el)

    def _assign_ids(self) -> None:
        taken = set(self.ids)
        for clip, kind, el in self.unnamed:
            placeholder = ("clip", f"#{id(clip)}")
            clip.id = next_id(ID_PREFIX.get(kind, "c"), taken)
            taken.add(clip.id)
            self.ids[clip.id] = el
            self.subjects[("clip", clip.id)] = self.subjects.pop(placeholder)

    def _relations(self, el: etree._Element) -> None:
        self.v.check_attributes(el, ())
        clip_ids = {c.id for _, c in self.project.clips()}
        for child in el.iterchildren(etree.Element):
            if child.tag != "relation":
                self.v.unknown_element(child, "relations", ("relation",))
                continue
            if not self.v.check_attributes(child, ("a", "b", "type")):
                continue
            rel = self.v.enum(child, "type", AllenRelation)
            ok = rel is not None
            for end in ("a", "b"):
                if child.get(end) not in clip_ids:
                    self.v.error(child, f"relation refers to unknown clip '{child.get(end)}'", end)
                    ok = False
            if ok and child.get("a") == child.get("b"):
                self.v.error(child, "a relation ties two different clips", "b")
                ok = False
            if ok and rel is not None:
                index = len(self.project.relations)
                self.project.relations.append(Relation(child.get("a", ""), child.get("b", ""), rel))
                self.subjects[("relation", str(index))] = (child, "type")

    def _markers(self, el: etree._Element) -> None:
        """`<markers>`: named points on the timeline, kept in time order."""
        self.v.check_attributes(el, ())
        seen = {m.id for m in self.project.markers}
        for child in el.iterchildren(etree.Element):
            if child.tag != "marker":
                self.v.unknown_element(child, "markers", ("marker",))
                continue
            if not self.v.check_attributes(child, ("id", "time", "name")):
                continue
            ident, name = child.get("id", ""), child.get("name", "")
            time_s = self.v.duration(child, "time")
            if not is_valid_id(ident):
                self.v.error(child, f"'{ident}' is not a valid id (letters, digits, _ . -)", "id")
            elif ident in seen:
                self.v.error(child, f"marker id '{ident}' is used twice", "id")
            elif not name.strip():
                self.v.error(child, "a marker needs a name", "name")
            elif time_s is not None:
                seen.add(ident)
                self.project.markers.append(Marker(ident, time_s, name))
        self.project.markers.sort(key=lambda m: m.time_s)

    def _check_time_ids(self) -> None:
        seen: dict[str, etree._Element] = {}
        for name, el, attribute in self.time_id_defs:
            if not _TIME_ID_RE.match(name):
                if attribute == "timeId":
                    self.v.error(
                        el, f"'{name}' is not a valid time id (letters, digits, _ .)", attribute
                    )
                continue
            if name in seen:
                first = seen[name]
                self.v.error(
                    el, f"time id '{name}' is already defined at line {first.sourceline}", attribute
                )
            else:
                seen[name] = el

    def _schedule(self) -> None:
        schedule = resolve(self.project)
        partial = self._errors()
        defined = {name for name, _, _ in self.time_id_defs}
        for p in schedule.problems + schedule.warnings:
            if partial and (p.unknown_ref in defined or p in schedule.warnings):
                continue  # defined by an element that had errors of its own

            el, _ = self.subjects.get(p.subject, (self.source.root, ""))
            severity = Severity.ERROR if p in schedule.problems else Severity.WARNING
            if severity is Severity.WARNING and p.subject[0] != "relation":
                continue  # estimates are the project's state, reported by `studio info`
            self.v.problems.append(
                self.source.problem(el, p.message, p.attribute or None, severity)
            )


def read_source(
    source: XmlSource,
    default_title: str = "Untitled",
    known_animations: frozenset[str] | None = None,
) -> LoadResult:
    """The project in `source`; `default_title` names it when its <head> has no <title>;
    animations not in `known_animations` (when given) nor imported by the project are errors.
    A file of an older EML version is upgraded first (studio.formats.eml.versions)."""
    upgrade(source.root)
    return EmlReader(source, default_title, known_animations).read()
