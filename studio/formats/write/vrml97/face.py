"""The face in VRML97: two IndexedFaceSets under skullbase at their rest points, coloured per
point (skin, lips, eyes through the display curve of studio.formats.world.looks), and the
CoordinateInterpolators that morph them."""

from __future__ import annotations

from studio.formats.world import looks
from studio.formats.world.records import Curve, HumanoidWorld
from studio.formats.write.vrml97.text import Writer, num, rows, write_appearance


def write_face(w: Writer, h: HumanoidWorld) -> None:
    """The face's IndexedFaceSets at their rest points, in skullbase's segment."""
    face = h.face
    w.open("Transform {")
    w.line(f"translation {num(face.origin_m)}")
    w.line(f"scale {num([face.scale] * 3)}")
    w.open("children [")
    for part in face.parts:
        w.open(f"DEF {h.prefix}face_{part.name} Shape {{")
        write_appearance(w, f"{h.prefix}skin")
        w.open("geometry IndexedFaceSet {")
        w.line("creaseAngle 1.2")
        w.open(f"coord DEF {h.prefix}face_{part.name}_points Coordinate {{")
        w.block("point", rows(part.points.first.reshape(-1, 3)))
        w.close()
        if len(part.colors):
            w.open("color Color {")
            w.block("color", rows(looks.shown_all(part.colors)))
            w.close()
        w.block("coordIndex", (f"{a} {b} {c} -1," for a, b, c in part.triangles.tolist()))
        w.close()
        w.close()
    w.close("]")
    w.close()


def write_face_morphs(w: Writer, h: HumanoidWorld, d: float, routes: list[str]) -> None:
    """A CoordinateInterpolator per face part that moves, routed to its points."""
    for part in h.face.parts:
        if part.points.animated:
            name = f"{h.prefix}face_{part.name}"
            _coordinate_morph(w, name, part.points, d, routes)


def _coordinate_morph(w: Writer, name: str, curve: Curve, d: float, routes: list[str]) -> None:
    w.open(f"DEF {name}_morph CoordinateInterpolator {{")
    w.block("key", (f"{t / d:.5f}," for t in curve.times.tolist()))
    w.block("keyValue", rows(curve.values.reshape(-1, 3)))
    w.close()
    routes.append(f"ROUTE Clock.fraction_changed TO {name}_morph.set_fraction")
    routes.append(f"ROUTE {name}_morph.value_changed TO {name}_points.set_point")
