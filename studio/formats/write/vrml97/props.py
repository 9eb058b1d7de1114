"""The props in VRML97: a Transform at the prop's first place holding its parts in the
preview's colours (studio.formats.world.looks), and the
Position/OrientationInterpolators of its path after a pick-up."""

from __future__ import annotations

from studio.formats.world.looks import looks, primitive_parts, prop_colour, turned
from studio.formats.world.records import PropWorld, def_name
from studio.formats.write.vrml97.text import (
    Writer,
    num,
    rotation_text,
    write_interpolator,
    write_shape,
)


def write_prop(w: Writer, p: PropWorld) -> None:
    """The prop as a DEF Transform at its first place, holding its parts."""
    pd = f"prop_{def_name(p.prop.id)}"
    w.open(f"DEF {pd} Transform {{")
    w.line(f"translation {num(p.translation.first)}")
    if turned(p):
        w.line(f"rotation {rotation_text(p.rotation.first)}")
    w.open("children [")
    for part, (look, color) in zip(
        primitive_parts(p.primitives), looks(pd, p.primitives), strict=True
    ):
        write_shape(w, part, look, color or prop_colour(p.prop.kind))
    w.close("]")
    w.close()


def write_prop_animations(w: Writer, p: PropWorld, d: float, routes: list[str]) -> None:
    """Interpolators of the prop's moving translation and rotation, on the master clock."""
    pd = f"prop_{def_name(p.prop.id)}"
    if p.translation.animated:
        write_interpolator(
            w,
            "Position",
            f"{pd}_translation",
            p.translation,
            d,
            routes,
            f"{pd}.set_translation",
        )
    if p.rotation.animated:
        write_interpolator(
            w, "Orientation", f"{pd}_rotation", p.rotation, d, routes, f"{pd}.set_rotation"
        )
