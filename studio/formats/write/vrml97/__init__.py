"""Writes a sampled world (studio.formats.vrml_export) as a readable VRML97 file.

Each character is an H-Anim 1.1 Humanoid whose Humanoid/Joint/Segment/Site/Displacer PROTOs are
declared at the top of the file; DEF names come from the H-Anim names (`hanim_l_knee`), nodes
are indented by two spaces and there is one ROUTE per line. The body parts drawn are sized from
the skeleton (`body_parts`, shared with the X3D export).

`write_vrml` puts the file together in order; the text primitives are in vrml_text, the PROTOs
in vrml_protos, and the nodes in vrml_humanoid, vrml_face, vrml_props and vrml_scene. Their
public names are importable from here too.
"""

from __future__ import annotations

from studio import __version__
from studio.formats.vrml_face import write_face_morphs
from studio.formats.vrml_humanoid import (
    BONE_RADIUS_M,
    HAND_SITES,
    SEGMENT_NAMES,
    body_parts,
    joint_def,
    write_body_animations,
    write_humanoid,
)
from studio.formats.vrml_props import primitive_parts, write_prop, write_prop_animations
from studio.formats.vrml_protos import PROTOS
from studio.formats.vrml_scene import SKY_COLOR, write_scene, write_scene_animations
from studio.formats.vrml_text import (
    PROP_COLOR,
    SKIN,
    Part,
    Writer,
    num,
    one_line,
    rotation_text,
    rows,
)
from studio.formats.vrml_world import Float, World

__all__ = [
    "BONE_RADIUS_M",
    "HAND_SITES",
    "PROP_COLOR",
    "PROTOS",
    "SEGMENT_NAMES",
    "SKIN",
    "SKY_COLOR",
    "Float",
    "Part",
    "Writer",
    "body_parts",
    "joint_def",
    "num",
    "primitive_parts",
    "rotation_text",
    "rows",
    "write_vrml",
]


def _animations(w: Writer, world: World) -> list[str]:
    """Every interpolator, driven by the master clock; returns their ROUTEs."""
    d, routes = world.duration_s, list[str]()
    for h in world.humanoids:
        write_body_animations(w, h, d, routes)
        write_face_morphs(w, h, d, routes)
    for p in world.props:
        write_prop_animations(w, p, d, routes)
    write_scene_animations(w, world, routes)
    return routes


def write_vrml(world: World) -> bytes:
    """The whole world in the VRML97 classic encoding."""
    w = Writer()
    w.lines += [
        "#VRML V2.0 utf8",
        f"# {one_line(world.title)}",
        f"# Exported by the studio (studio {__version__}): H-Anim 1.1 humanoids on one master clock.",
    ]
    w.lines += PROTOS.splitlines()
    write_scene(w, world)
    for h in world.humanoids:
        write_humanoid(w, h)
    for p in world.props:
        write_prop(w, p)
    routes = _animations(w, world)
    w.lines += routes
    w.lines.append("")
    return "\n".join(w.lines).encode("utf-8")
