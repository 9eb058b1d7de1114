"""The props: each prop's catalogue geometry (a box when the catalogue does not know it) in its
primitives' colours, its place (position and heading) and its world-space path after a pick-up,
keyed on the frame grid. Sets (kitchen, garden) are props
like any other: their floors, walls and fixtures are catalogue boxes.
"""

from __future__ import annotations

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.prop_motion import prop_events, prop_transforms
from studio.engine.props import Primitive, catalogue
from studio.formats.world.records import Float, PropWorld, reduced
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
