"""The data of a parsed VRML97 world: nodes, PROTO and interface declarations, ROUTEs, and the
built-in node and field type names."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import TypeAlias

from studio.core.errors import Problem, SourceLocation

# fmt: off
BUILTIN_NODE_TYPES = frozenset(
    {
        "Anchor", "Appearance", "AudioClip", "Background", "Billboard", "Box", "Collision", "Color",
        "ColorInterpolator", "Cone", "Coordinate", "CoordinateInterpolator", "Cylinder",
        "CylinderSensor", "DirectionalLight", "ElevationGrid", "Extrusion", "Fog", "FontStyle",
        "Group", "ImageTexture", "IndexedFaceSet", "IndexedLineSet", "Inline", "LOD", "Material",
        "MovieTexture", "NavigationInfo", "Normal", "NormalInterpolator", "OrientationInterpolator",
        "PixelTexture", "PlaneSensor", "PointLight", "PointSet", "PositionInterpolator",
        "ProximitySensor", "ScalarInterpolator", "Script", "Shape", "Sound", "Sphere", "SphereSensor",
        "SpotLight", "Switch", "Text", "TextureCoordinate", "TextureTransform", "TimeSensor",
        "TouchSensor", "Transform", "Viewpoint", "VisibilitySensor", "WorldInfo",
    }
)
FIELD_TYPES = frozenset(
    {
        "SFBool", "SFColor", "SFFloat", "SFImage", "SFInt32", "SFNode", "SFRotation", "SFString",
        "SFTime", "SFVec2f", "SFVec3f", "MFColor", "MFFloat", "MFInt32", "MFNode", "MFRotation",
        "MFString", "MFTime", "MFVec2f", "MFVec3f",
    }
)
# fmt: on
DECLARATION_KINDS = ("eventIn", "eventOut", "field", "exposedField")
NOWHERE = SourceLocation("")
"""The place of a node made in code rather than read from a file."""


@dataclass(eq=False)
class VrmlNode:
    """One node; identity is the node (a USE gives the same object as its DEF)."""

    type_name: str
    fields: dict[str, FieldValue] = field(default_factory=dict)
    def_name: str | None = None
    location: SourceLocation = NOWHERE
    field_locations: dict[str, SourceLocation] = field(default_factory=dict)
    is_links: dict[str, str] = field(default_factory=dict)
    """Inside a PROTO body: this node's field -> the PROTO interface field it `IS`."""
    proto: ProtoDecl | None = None
    """The PROTO or EXTERNPROTO declaration when this node is an instance of one."""
    script_interface: list[InterfaceDecl] = field(default_factory=list)
    """A Script node's own eventIn / eventOut / field declarations."""

    def get(self, name: str, default: FieldValue = None) -> FieldValue:
        """The field's value as given, else the Script's or PROTO's declared default."""
        if name in self.fields:
            return self.fields[name]
        for decl in self.script_interface:
            if decl.name == name and decl.kind in ("field", "exposedField"):
                return decl.default
        if self.proto is not None:
            decl_ = self.proto.declaration(name)
            if decl_ is not None and decl_.kind in ("field", "exposedField"):
                return decl_.default
        return default

    def nodes(self, name: str) -> list[VrmlNode]:
        """The nodes in an SFNode or MFNode field (given or default), as a list."""
        value = self.get(name)
        if isinstance(value, VrmlNode):
            return [value]
        if isinstance(value, list):
            return [v for v in value if isinstance(v, VrmlNode)]
        return []

    def numbers(self, name: str) -> list[float]:
        """The numbers of a field (given or default) as a flat list; [] when it holds none."""
        value = self.get(name)
        if isinstance(value, float):
            return [value]
        if isinstance(value, tuple | list):
            return [v for v in value if isinstance(v, float)]
        return []

    def string(self, name: str) -> str | None:
        value = self.get(name)
        if isinstance(value, list) and value and isinstance(value[0], str):
            return value[0]
        return value if isinstance(value, str) else None

    def child_nodes(self) -> Iterator[VrmlNode]:
        """Every node held directly in this node's fields (and a Script's field defaults)."""
        values = [*self.fields.values(), *(d.default for d in self.script_interface)]
        for value in values:
            if isinstance(value, VrmlNode):
                yield value
            elif isinstance(value, list):
                yield from (v for v in value if isinstance(v, VrmlNode))


ScalarValue: TypeAlias = float | bool | str | VrmlNode | None
FieldValue: TypeAlias = ScalarValue | tuple[float, ...] | list[ScalarValue]


@dataclass
class InterfaceDecl:
    """`eventIn|eventOut|field|exposedField TYPE name [default | IS name]`."""

    kind: str
    type_name: str
    name: str
    default: FieldValue = None
    location: SourceLocation = NOWHERE
    is_link: str | None = None


@dataclass(eq=False)
class ProtoDecl:
    """A PROTO (interface and body, with its own DEFs and ROUTEs) or an EXTERNPROTO (urls)."""

    name: str
    interface: list[InterfaceDecl]
    location: SourceLocation
    body: list[VrmlNode] = field(default_factory=list)
    external: bool = False
    urls: list[str] = field(default_factory=list)
    routes: list[Route] = field(default_factory=list)
    defs: dict[str, VrmlNode] = field(default_factory=dict)
    protos: dict[str, ProtoDecl] = field(default_factory=dict)

    def declaration(self, name: str) -> InterfaceDecl | None:
        return next((d for d in self.interface if d.name == name), None)

    def accepts(self, event: str, incoming: bool) -> bool:
        """Whether a ROUTE may send `event` to (incoming) or take it from an instance."""
        wanted = ("eventIn",) if incoming else ("eventOut",)
        affix = event.removeprefix("set_") if incoming else event.removesuffix("_changed")
        for d in self.interface:
            if d.kind == "exposedField" and d.name in (event, affix):
                return True
            if d.kind in wanted and d.name == event:
                return True
        return False


@dataclass
class Route:
    from_node: VrmlNode
    from_field: str
    to_node: VrmlNode
    to_field: str
    location: SourceLocation


@dataclass
class VrmlScene:
    name: str
    nodes: list[VrmlNode] = field(default_factory=list)
    protos: dict[str, ProtoDecl] = field(default_factory=dict)
    routes: list[Route] = field(default_factory=list)
    defs: dict[str, VrmlNode] = field(default_factory=dict)
    warnings: list[Problem] = field(default_factory=list)

    def iter_nodes(self) -> Iterator[VrmlNode]:
        """Every node of the scene graph once, depth first in file order (not PROTO bodies)."""
        seen: set[int] = set()
        stack = list(reversed(self.nodes))
        while stack:
            node = stack.pop()
            if id(node) in seen:
                continue
            seen.add(id(node))
            yield node
            stack.extend(reversed(list(node.child_nodes())))

    def find(self, type_name: str) -> list[VrmlNode]:
        return [n for n in self.iter_nodes() if n.type_name == type_name]
