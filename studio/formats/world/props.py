"""The props: each prop's catalogue geometry (a box when the catalogue does not know it) in its
primitives' colours, its place (position and heading) and its world-space path after a pick-up,
written as a Transform with Position/OrientationInterpolators. Sets (kitchen, garden) are props
like any other: their floors, walls and fixtures are catalogue boxes.
"""

from __future__ import annotations

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.prop_motion import prop_events, prop_transforms
from studio.engine.props import Primitive, catalogue
from studio.formats.vrml_text import (
    Part,
    Writer,
    num,
    rotation_text,
    write_interpolator,
    write_shape,
)
from studio.formats.vrml_world import Float, PropWorld, def_name, reduced
from studio.model.project import Prop

PLACEHOLDER = (Primitive("box", (0.3, 0.3, 0.3), (0.0, 0.15, 0.0)),)
"""What a prop the catalogue does not know is drawn as."""


def prop_world(ev: Evaluator, prop: Prop, times: Float, warnings: list[str]) -> PropWorld:
    """The prop's geometry, and its place keyed from its first event (still before it)."""
    if prop.kind in catalogue():
        primitives = catalogue().resolve(prop.kind).entry.geometry
    else:
        warnings.append(f"prop {prop.id}: no geometry for kind '{prop.kind}', drawn as a box")
        primitives = PLACEHOLDER
    events = [e.time_s for e in prop_events(ev) if e.prop_id == prop.id]
    still = np.array([0.0])
    moving = times[times >= min(events) - 1e-9] if events else still
    if events and moving[0] > 0.0:
        moving = np.concatenate([still, moving])
    places = [prop_transforms(ev, float(t))[prop.id] for t in moving]
    translation = np.array([p.translation for p in places])
    rotation = np.array([quat.normalize(p.rotation) for p in places])
    rotation *= np.where(rotation[:, 3:] < 0, -1.0, 1.0)
    return PropWorld(prop, primitives, reduced(moving, translation), reduced(moving, rotation, 5))


def primitive_parts(primitives: tuple[Primitive, ...]) -> list[Part]:
    """Catalogue primitives as parts (sizes are extents; a cylinder stands on Y)."""
    out = []
    for p in primitives:
        center = np.array(p.offset_m)
        still = np.array([0.0, 0.0, 1.0, 0.0])
        if p.shape == "cylinder":
            out.append(Part("cylinder", (p.size_m[0] / 2, p.size_m[1]), center, still))
        elif p.shape == "sphere":
            out.append(Part("sphere", (p.size_m[0] / 2,), center, still))
        else:
            out.append(Part("box", p.size_m, center, still))
    return out


def looks(
    prop_def: str, primitives: tuple[Primitive, ...]
) -> list[tuple[str, tuple[float, float, float] | None]]:
    """Per primitive, the appearance it is drawn with: its name and colour, one per distinct
    catalogue colour (`{prop_def}_look{k}`), the prop's default look (colour None) for the others."""
    colours = list(dict.fromkeys(p.color for p in primitives if p.color is not None))
    return [
        (f"{prop_def}_look", None)
        if p.color is None
        else (f"{prop_def}_look{colours.index(p.color)}", p.color)
        for p in primitives
    ]


def turned(p: PropWorld) -> bool:
    """Whether the prop's first place is turned at all (a heading of a tenth of a degree rounds
    its quaternion's w to 1 but not its axis part)."""
    return bool(np.any(p.rotation.first[:3] != 0.0))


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
        write_shape(w, part, look, color)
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
