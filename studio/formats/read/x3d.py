"""H-Anim keyframe motion and skeletons from X3D files in the XML encoding.

The XML becomes the VRML importer's node graph (DEF/USE, containerField children, ROUTEs), so
humanoid_motion's code follows the ROUTEs, repairs keys and walks the skeleton; joint names are
turned into the studio's H-Anim 1.1 names. A ProtoDeclare's interpolators that are connected
(IS) to `<joint>_rotation_changed` / `<joint>_translation_changed` outputs count as driving
those joints, as LOA1_WalkAnimation.x3d is written.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path

from lxml import etree

from studio.core.errors import InputError, Problem, Severity, SourceLocation
from studio.core.files import read_input_bytes
from studio.formats.read.humanoid_motion import (
    JOINT_TYPES,
    JointInfo,
    VrmlAnimation,
    extract_humanoid_motion,
    humanoid_joints,
)
from studio.formats.read.vrml97.nodes import FieldValue, Route, VrmlNode, VrmlScene
from studio.formats.read.vrml97.reader import MAX_NESTING
from studio.formats.xml_source import MAX_FILE_BYTES, XmlSource, index_elements

_SKIPPED = frozenset(
    {"head", "meta", "component", "unit", "field", "fieldValue", "ProtoInterface", "IS"}
    | {"connect", "ExternProtoDeclare", "IMPORT", "EXPORT", "ROUTE"}
)
"""Elements that are not scene nodes (ROUTE and IS are read where they stand)."""
_NUMERIC_FIELDS = frozenset(
    {"key", "keyValue", "center", "translation", "rotation", "scale", "scaleOrientation"}
    | {"cycleInterval", "startTime", "stopTime", "llimit", "ulimit", "limitOrientation"}
    | {"stiffness"}
)
_SEPARATORS = re.compile(r"[\s,]+")
_QUOTED = r"""(?:"[^"]*"|'[^']*')"""
_PLAIN_DOCTYPE = re.compile(
    rf"<!DOCTYPE\s+[\w.:-]+(?:\s+(?:SYSTEM|PUBLIC\s+{_QUOTED})\s+{_QUOTED})?\s*>"
)
"""A DOCTYPE naming an external DTD (never loaded) and declaring nothing itself."""
_PROTO_OUTPUT = re.compile(r"(.+?)_(rotation|translation)_changed")
_INTERPOLATOR_SUFFIX = re.compile(
    r"_?(?:animator|(?:rot|pos|rotation|position|translation)?_?interp(?:olator)?)$",
    re.IGNORECASE,
)


@dataclass
class X3dMotionFile:
    """What an X3D file holds for the studio: motion, skeleton, and doubts about the file."""

    name: str
    animations: list[VrmlAnimation] = field(default_factory=list)
    joints: list[JointInfo] = field(default_factory=list)
    warnings: list[Problem] = field(default_factory=list)
    """Doubts about the file's structure; each animation carries its own key repairs."""

    def all_warnings(self) -> list[Problem]:
        """The file's and every animation's warnings, in file order."""
        problems = [*self.warnings, *(w for a in self.animations for w in a.warnings)]
        return sorted(problems, key=lambda p: p.location)


@cache
def _name_table() -> dict[str, str]:
    """H-Anim 1.1 and HAnim 2.0 joint names -> the studio's H-Anim 1.1 name."""
    text = resources.files("studio.data").joinpath("hanim_skeleton.json").read_text("utf-8")
    table: dict[str, str] = {}
    for joint in json.loads(text)["joints"]:
        table[joint["name"]] = joint["name"]
        table.setdefault(joint["name_2_0"], joint["name"])
    return table


@cache
def _lower_name_table() -> dict[str, str]:
    return {name.lower(): known for name, known in _name_table().items()}


def parse_xml(data: bytes, name: str) -> XmlSource:
    """Parse X3D's XML safely: a plain external DOCTYPE is allowed but never loaded, and
    nothing declared in the file itself (no internal subset, so no entities) is accepted."""
    if len(data) > MAX_FILE_BYTES:
        raise InputError.at(name, 1, 1, f"file is over the {MAX_FILE_BYTES >> 20} MB limit")
    # collect_ids stays on: with it off, libxml2 2.14 reads the DOCTYPE's DTD from disk even
    # though load_dtd is False.
    parser = etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False
    )
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        line, column = e.position if e.position else (1, 1)
        message = re.sub(r", line \d+, column \d+$", "", e.msg or "malformed XML")
        if data.lstrip().startswith(b"#"):
            message = "the file starts with '#', as VRML97 and ClassicVRML files do"
        raise InputError.at(name, max(line, 1), max(column, 1), f"not XML: {message}") from None
    docinfo = root.getroottree().docinfo
    try:
        text = data.decode(docinfo.encoding or "utf-8", errors="replace")
    except LookupError:
        text = data.decode("utf-8", errors="replace")
    line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
    source = XmlSource(name, text, root, line_starts, index_elements(text, root))
    if docinfo.internalDTD is not None:  # lxml gives one for every DOCTYPE
        offset = max(text.find("<!DOCTYPE"), 0)
        if not _PLAIN_DOCTYPE.match(text, offset) or docinfo.externalDTD is not None:
            place = source.location_of_offset(offset)
            message = "only a plain external DOCTYPE is allowed (no internal subset, no DTD read)"
            raise InputError([Problem(place, message)])
    return source


def _read_bytes(path: Path, name: str) -> bytes:
    return read_input_bytes(path, MAX_FILE_BYTES)


def read(path: Path | str) -> X3dMotionFile:
    """Read an .x3d file; InputError (with FILE:LINE:COL) when it is not XML or not X3D."""
    return parse_bytes(_read_bytes(Path(path), str(path)), str(path))


def parse_bytes(data: bytes, name: str) -> X3dMotionFile:
    """Read X3D `data` (named `name` in messages); a file without humanoid motion gives []."""
    source = parse_xml(data, name)
    root = source.root
    if _local(root) != "X3D":
        message = f"not an X3D file: the root element is <{_local(root)}>, not <X3D>"
        raise InputError([source.problem(root, message)])
    scene_element = next((c for c in _elements(root) if _local(c) == "Scene"), None)
    if scene_element is None:
        problem = source.problem(root, "the X3D file has no <Scene>", severity=Severity.WARNING)
        return X3dMotionFile(name, warnings=[problem])
    builder = _SceneBuilder(source)
    scene = builder.build(scene_element)
    animations = extract_humanoid_motion(scene)
    for animation in animations:
        animation.name = builder.proto_of_sensor.get(animation.location, animation.name)
    return X3dMotionFile(name, animations, humanoid_joints(scene), builder.warnings)


def _local(element: etree._Element) -> str:
    return etree.QName(element).localname


def _elements(parent: etree._Element) -> list[etree._Element]:
    return [child for child in parent if isinstance(child.tag, str)]


@dataclass
class _Scope:
    """A DEF name space: the Scene, or one ProtoBody."""

    proto_name: str = ""
    proto_defaults: dict[str, etree._Element] = field(default_factory=dict)
    defs: dict[str, VrmlNode] = field(default_factory=dict)
    route_elements: list[etree._Element] = field(default_factory=list)
    routes: list[Route] = field(default_factory=list)
    route_places: dict[tuple[int, str, int, str], SourceLocation] = field(default_factory=dict)


class _SceneBuilder:
    """Turns the elements under <Scene> into VrmlNodes and Routes, with warnings."""

    def __init__(self, source: XmlSource) -> None:
        self.source = source
        self.warnings: list[Problem] = []
        self.proto_of_sensor: dict[SourceLocation, str] = {}
        self._warned_joints: set[str] = set()
        self._prefixes = _def_prefixes(source.root)
        self._scopes: list[_Scope] = [_Scope()]
        self._proto_nodes: list[VrmlNode] = []
        self._depth = 0

    def warn(self, element: etree._Element, message: str, attribute: str | None = None) -> None:
        self.warnings.append(self.source.problem(element, message, attribute, Severity.WARNING))

    def build(self, scene_element: etree._Element) -> VrmlScene:
        scene = VrmlScene(self.source.name)
        top = self._children(scene_element, VrmlNode("Scene"), self._scopes[0])
        # Every top-level node, whatever its containerField (Jin's humanoid says 'skeleton').
        scene.nodes = [n for value in top.values() for n in _nodes(value)] + self._proto_nodes
        for scope in self._scopes:
            for element in scope.route_elements:
                self._route(element, scope)
            scene.routes.extend(scope.routes)
        scene.defs = self._scopes[0].defs
        return scene

    def _children(
        self, element: etree._Element, node: VrmlNode, scope: _Scope
    ) -> dict[str, FieldValue]:
        for child in _elements(element):
            kind = _local(child)
            if kind == "ROUTE":
                scope.route_elements.append(child)
            elif kind == "IS":
                self._connect(child, node, scope)
            elif kind == "ProtoDeclare":
                self._proto(child)
            elif kind not in _SKIPPED:
                built = self._node(child, scope)
                if built is not None:
                    slot = node.fields.setdefault(child.get("containerField") or "children", [])
                    if isinstance(slot, list):
                        slot.append(built)
        return node.fields

    def _node(self, element: etree._Element, scope: _Scope) -> VrmlNode | None:
        use = element.get("USE")
        if use is not None:
            found = scope.defs.get(use)
            if found is None:
                self.warn(element, f"USE '{use}' names no earlier DEF; it is ignored", "USE")
            return found
        kind = _local(element)
        node = VrmlNode(kind, def_name=element.get("DEF"), location=self.source.location(element))
        self._enter(element)
        self._fields(element, node)
        if kind in JOINT_TYPES:
            node.fields["name"] = self._joint_name(element)
        if kind == "TimeSensor" and scope.proto_name:
            self.proto_of_sensor[node.location] = scope.proto_name
        if node.def_name:
            self._define(element, node.def_name, node, scope)
        self._children(element, node, scope)
        self._depth -= 1
        return node

    def _enter(self, element: etree._Element) -> None:
        """One level deeper (a node or a ProtoDeclare), refused beyond MAX_NESTING."""
        if self._depth >= MAX_NESTING:
            message = f"nodes and prototypes are nested more than {MAX_NESTING} deep here"
            raise InputError([self.source.problem(element, message)])
        self._depth += 1

    def _define(self, element: etree._Element, name: str, node: VrmlNode, scope: _Scope) -> None:
        earlier = scope.defs.get(name)
        if earlier is not None:
            first = earlier.location
            self.warn(
                element,
                f"DEF '{name}' is already used at line {first.line}:{first.column}; "
                "this later node shadows it for USE and ROUTE",
                "DEF",
            )
        scope.defs[name] = node

    def _fields(self, element: etree._Element, node: VrmlNode) -> None:
        for key, value in element.attrib.items():
            attribute, text = str(key), str(value)
            if attribute in ("DEF", "USE", "containerField") or attribute.startswith("{"):
                continue
            node.fields[attribute] = self._value(element, attribute, text)
            if attribute in _NUMERIC_FIELDS:
                node.field_locations[attribute] = self.source.location(element, attribute)

    def _value(self, element: etree._Element, attribute: str, text: str) -> FieldValue:
        """A field's value as the VRML97 reader's nodes keep it: numbers as a tuple, booleans, else text."""
        if attribute not in _NUMERIC_FIELDS:
            return text == "true" if text in ("true", "false") else text
        try:
            numbers = tuple(float(t) for t in _SEPARATORS.split(text.strip()) if t)
        except ValueError:
            numbers = (math.nan,)
        if all(math.isfinite(n) for n in numbers):
            return numbers
        shown = text if len(text) <= 40 else text[:40] + "..."
        self.warn(element, f"{attribute}='{shown}' is not all numbers; it is ignored", attribute)
        return ()

    def _joint_name(self, element: etree._Element) -> str:
        """The studio's name for a joint: its `name`, else its DEF without the figure's prefix."""
        name = (element.get("name") or "").strip().removeprefix("hanim_")
        if name:
            return self._canonical(name, element, "name")
        def_name = element.get("DEF") or ""
        for prefix in self._prefixes:
            if def_name.startswith(prefix) and len(def_name) > len(prefix):
                return self._canonical(def_name[len(prefix) :], element, "DEF")
        rest = def_name.partition("_")[2]
        return self._canonical(rest if rest in _name_table() else def_name, element, "DEF")

    def _canonical(self, name: str, element: etree._Element, attribute: str) -> str:
        known = _name_table().get(name)
        if known is not None:
            return known
        if name not in self._warned_joints:
            self._warned_joints.add(name)
            message = f"joint '{name}' is not in the studio's H-Anim skeleton; it keeps its name"
            self.warn(element, message, attribute)
        return name

    def _route(self, element: etree._Element, scope: _Scope) -> None:
        ends: list[VrmlNode] = []
        for attribute in ("fromNode", "toNode"):
            name = element.get(attribute) or ""
            node = scope.defs.get(name)
            if node is None:
                self.warn(element, f"ROUTE {attribute} '{name}' names no DEF; ignored", attribute)
                return
            ends.append(node)
        route = Route(
            ends[0],
            element.get("fromField") or "",
            ends[1],
            element.get("toField") or "",
            self.source.location(element),
        )
        key = (id(route.from_node), route.from_field, id(route.to_node), route.to_field)
        place = scope.route_places.setdefault(key, route.location)
        if place is not route.location:
            self.warn(element, f"repeats the ROUTE at line {place.line}:{place.column}; ignored")
            return
        scope.routes.append(route)

    def _proto(self, element: etree._Element) -> None:
        scope = _Scope(proto_name=element.get("name") or "")
        for part in _elements(element):
            if _local(part) == "ProtoInterface":
                for declaration in _elements(part):
                    if declaration.get("value") is not None:
                        scope.proto_defaults[declaration.get("name") or ""] = declaration
        self._scopes.append(scope)
        body = next((p for p in _elements(element) if _local(p) == "ProtoBody"), None)
        if body is not None:
            self._enter(element)
            nodes = self._children(body, VrmlNode("ProtoBody"), scope).get("children")
            self._depth -= 1
            self._proto_nodes.extend(_nodes(nodes))

    def _connect(self, is_element: etree._Element, node: VrmlNode, scope: _Scope) -> None:
        """`<IS><connect nodeField protoField/>`: the PROTO's default, or a proto output."""
        for connect in _elements(is_element):
            node_field = connect.get("nodeField") or ""
            proto_field = connect.get("protoField") or ""
            node.is_links[node_field] = proto_field
            declaration = scope.proto_defaults.get(proto_field)
            if declaration is not None and node_field not in node.fields:
                value = declaration.get("value") or ""
                node.fields[node_field] = self._value(declaration, node_field, value)
            output = _PROTO_OUTPUT.fullmatch(proto_field)
            if node_field == "value_changed" and output is not None:
                joint = self._proto_joint(output.group(1), node, connect)
                target = VrmlNode(
                    "HAnimJoint", {"name": joint}, f"{scope.proto_name}.{proto_field}"
                )
                place = self.source.location(connect)
                scope.routes.append(
                    Route(node, "value_changed", target, f"set_{output.group(2)}", place)
                )

    def _proto_joint(self, stem: str, interpolator: VrmlNode, connect: etree._Element) -> str:
        """The joint a proto output names, else the one its interpolator's DEF names."""
        if stem in _name_table():
            return _name_table()[stem]
        guess = _INTERPOLATOR_SUFFIX.sub("", interpolator.def_name or "").lower()
        by_lower = _lower_name_table()
        if guess in by_lower:
            self.warn(
                connect,
                f"'{stem}' is no H-Anim joint name; the interpolator "
                f"{interpolator.def_name} is taken to drive {by_lower[guess]}",
                "protoField",
            )
            return by_lower[guess]
        return self._canonical(stem, connect, "protoField")


def _nodes(value: FieldValue) -> list[VrmlNode]:
    return [v for v in value if isinstance(v, VrmlNode)] if isinstance(value, list) else []


def _def_prefixes(root: etree._Element) -> list[str]:
    """DEF prefixes the file puts before joint names ("Joe_", "hanim_"), longest first."""
    prefixes = {"hanim_"}
    for joint in root.iter("{*}HAnimJoint"):
        def_name, name = joint.get("DEF") or "", (joint.get("name") or "").strip()
        if name and def_name.endswith(name) and def_name != name:
            prefixes.add(def_name[: -len(name)])
    return sorted(prefixes, key=len, reverse=True)
