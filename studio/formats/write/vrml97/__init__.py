"""Writes a sampled world (studio.formats.world) as a readable VRML97 file: `vrml_bytes`.

Each character is an H-Anim 1.1 Humanoid whose Humanoid/Joint/Segment/Site/Displacer node types
are declared at the top of the file as EXTERNPROTOs (the browser's built-in node, else the PROTO
file written beside the world); DEF names come from the H-Anim names (`hanim_l_knee`), nodes
are indented by two spaces and there is one ROUTE per line. The text primitives are in `text`,
the PROTOs in `protos`, and the nodes in `humanoid`, `face`, `props` and `scene`.
"""

from __future__ import annotations

from studio import __version__
from studio.formats.world.records import World
from studio.formats.write.vrml97.face import write_face_morphs
from studio.formats.write.vrml97.humanoid import write_body_animations, write_humanoid
from studio.formats.write.vrml97.props import write_prop, write_prop_animations
from studio.formats.write.vrml97.protos import EXTERNPROTOS
from studio.formats.write.vrml97.scene import write_scene, write_scene_animations
from studio.formats.write.vrml97.text import Writer, one_line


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


def vrml_bytes(world: World) -> bytes:
    """The whole world in the VRML97 classic encoding."""
    w = Writer()
    w.lines += [
        "#VRML V2.0 utf8",
        f"# {one_line(world.title)}",
        f"# Exported by the studio (studio {__version__}): H-Anim 1.1 humanoids on one master clock.",
    ]
    w.lines += EXTERNPROTOS.splitlines()
    write_scene(w, world)
    for h in world.humanoids:
        write_humanoid(w, h)
    for p in world.props:
        write_prop(w, p)
    routes = _animations(w, world)
    w.lines += routes
    w.lines.append("")
    return "\n".join(w.lines).encode("utf-8")
