"""The H-Anim 1.1 node types (Joint, Segment, Site, Displacer, Humanoid) as every VRML97 world
the studio writes references them: EXTERNPROTO declarations at the top of the world whose URL
lists name the browser's built-in node first (`urn:web3d:vrml97:node:Joint`) and the PROTO file
shipped beside the world second (`PROTO_FILE`, whose text is `PROTO_LIBRARY`).

Why not inline PROTOs: view3dscene (Castle Game Engine) took 80 s to build the 71 nested Joint
PROTO instances of each of two LOA2 humanoids; through the URN it uses its built-in H-Anim nodes
and opens the same world in about a second. Browsers without built-in H-Anim nodes fall back to
the file, as EXTERNPROTO resolution has it.
"""

from __future__ import annotations

PROTO_FILE = "hanim1.1.wrl"
"""The PROTO file every exported world names second: written beside the world."""
URN = "urn:web3d:vrml97:node:"

_FIELD = tuple[str, str, str, str]  # kind, type, name, default ("" for an eventIn)

_TRANSFORM_FIELDS: tuple[_FIELD, ...] = (
    ("exposedField", "SFVec3f", "center", "0 0 0"),
    ("exposedField", "MFNode", "children", "[]"),
)
_EVENTS: tuple[_FIELD, ...] = (
    ("eventIn", "MFNode", "addChildren", ""),
    ("eventIn", "MFNode", "removeChildren", ""),
)
_JOINT: tuple[_FIELD, ...] = (
    *_TRANSFORM_FIELDS,
    ("exposedField", "MFFloat", "llimit", "[]"),
    ("exposedField", "SFRotation", "limitOrientation", "0 0 1 0"),
    ("exposedField", "SFString", "name", '""'),
    ("exposedField", "SFRotation", "rotation", "0 0 1 0"),
    ("exposedField", "SFVec3f", "scale", "1 1 1"),
    ("exposedField", "SFRotation", "scaleOrientation", "0 0 1 0"),
    ("exposedField", "MFFloat", "stiffness", "[0 0 0]"),
    ("exposedField", "SFVec3f", "translation", "0 0 0"),
    ("exposedField", "MFFloat", "ulimit", "[]"),
    ("exposedField", "MFInt32", "skinCoordIndex", "[]"),
    ("exposedField", "MFFloat", "skinCoordWeight", "[]"),
    *_EVENTS,
)
_SEGMENT: tuple[_FIELD, ...] = (
    ("field", "SFVec3f", "bboxCenter", "0 0 0"),
    ("field", "SFVec3f", "bboxSize", "-1 -1 -1"),
    ("exposedField", "SFVec3f", "centerOfMass", "0 0 0"),
    ("exposedField", "MFNode", "children", "[]"),
    ("exposedField", "SFNode", "coord", "NULL"),
    ("exposedField", "MFNode", "displacers", "[]"),
    ("exposedField", "SFFloat", "mass", "0"),
    ("exposedField", "MFFloat", "momentsOfInertia", "[0 0 0 0 0 0 0 0 0]"),
    ("exposedField", "SFString", "name", '""'),
    *_EVENTS,
)
_SITE: tuple[_FIELD, ...] = (
    ("exposedField", "MFNode", "children", "[]"),
    ("exposedField", "SFString", "name", '""'),
    ("exposedField", "SFVec3f", "translation", "0 0 0"),
    ("exposedField", "SFRotation", "rotation", "0 0 1 0"),
    ("exposedField", "SFVec3f", "center", "0 0 0"),
    ("exposedField", "SFVec3f", "scale", "1 1 1"),
    ("exposedField", "SFRotation", "scaleOrientation", "0 0 1 0"),
    *_EVENTS,
)
_DISPLACER: tuple[_FIELD, ...] = (
    ("exposedField", "MFInt32", "coordIndex", "[]"),
    ("exposedField", "MFVec3f", "displacements", "[]"),
    ("exposedField", "SFString", "name", '""'),
)
_HUMANOID: tuple[_FIELD, ...] = (
    ("field", "SFVec3f", "bboxCenter", "0 0 0"),
    ("field", "SFVec3f", "bboxSize", "-1 -1 -1"),
    ("exposedField", "SFVec3f", "center", "0 0 0"),
    ("exposedField", "MFString", "info", "[]"),
    ("exposedField", "MFNode", "joints", "[]"),
    ("exposedField", "SFString", "name", '""'),
    ("exposedField", "SFRotation", "rotation", "0 0 1 0"),
    ("exposedField", "SFVec3f", "scale", "1 1 1"),
    ("exposedField", "SFRotation", "scaleOrientation", "0 0 1 0"),
    ("exposedField", "MFNode", "segments", "[]"),
    ("exposedField", "MFNode", "sites", "[]"),
    ("exposedField", "MFNode", "skeleton", "[]"),
    ("exposedField", "MFNode", "skin", "[]"),
    ("exposedField", "SFNode", "skinCoord", "NULL"),
    ("exposedField", "SFNode", "skinNormal", "NULL"),
    ("exposedField", "SFVec3f", "translation", "0 0 0"),
    ("exposedField", "SFString", "version", '"1.1"'),
    ("exposedField", "MFNode", "viewpoints", "[]"),
)

_TRANSFORM_BODY = """\
  Transform {
    center IS center
    children IS children
    rotation IS rotation
    scale IS scale
    scaleOrientation IS scaleOrientation
    translation IS translation
    addChildren IS addChildren
    removeChildren IS removeChildren
  }"""
_BODIES = {
    "Joint": _TRANSFORM_BODY,
    "Segment": """\
  Group {
    children IS children
    addChildren IS addChildren
    removeChildren IS removeChildren
    bboxCenter IS bboxCenter
    bboxSize IS bboxSize
  }""",
    "Site": _TRANSFORM_BODY,
    "Displacer": "  WorldInfo { }",
    "Humanoid": """\
  Transform {
    bboxCenter IS bboxCenter
    bboxSize IS bboxSize
    center IS center
    rotation IS rotation
    scale IS scale
    scaleOrientation IS scaleOrientation
    translation IS translation
    children [
      Group { children IS viewpoints }
      Group { children IS skeleton }
      Group { children IS skin }
    ]
  }""",
}
NODE_TYPES: dict[str, tuple[_FIELD, ...]] = {
    "Joint": _JOINT,
    "Segment": _SEGMENT,
    "Site": _SITE,
    "Displacer": _DISPLACER,
    "Humanoid": _HUMANOID,
}
"""Each H-Anim 1.1 node type and its interface, in the order the files declare them."""


def _interface(fields: tuple[_FIELD, ...], defaults: bool) -> str:
    lines = []
    for kind, kind_type, name, default in fields:
        value = f" {default}" if defaults and kind != "eventIn" else ""
        lines.append(f"  {kind} {kind_type} {name}{value}")
    return "\n".join(lines)


def _proto(name: str) -> str:
    return f"PROTO {name} [\n{_interface(NODE_TYPES[name], True)}\n] {{\n{_BODIES[name]}\n}}"


def _externproto(name: str) -> str:
    urls = f'"{URN}{name}" "{PROTO_FILE}#{name}"'
    return f"EXTERNPROTO {name} [\n{_interface(NODE_TYPES[name], False)}\n] [ {urls} ]"


PROTO_LIBRARY = "\n".join(
    [
        "#VRML V2.0 utf8",
        "# H-Anim 1.1 node types as VRML97 PROTOs, for browsers without built-in H-Anim nodes:",
        f"# the studio's worlds name this file ({PROTO_FILE}) in their EXTERNPROTO declarations.",
        *(_proto(name) for name in NODE_TYPES),
        "",
    ]
)
"""The text of `PROTO_FILE`."""

EXTERNPROTOS = "\n".join(
    [
        f"# H-Anim 1.1 node types: the browser's own ({URN}...) or the PROTOs in {PROTO_FILE}.",
        *(_externproto(name) for name in NODE_TYPES),
    ]
)
"""The declarations that open every world."""
