"""A small prop the story picks up for the first time while a character stands at a table: it
is put on the table's top where the `take` motion's hand closes (its handle there, turned to the
hand), so the hand meets it without a jump (studio.engine.reach)."""

from __future__ import annotations

import numpy as np

from studio.composer.semantics import PropRef
from studio.composer.world import World, entry_or_none, norm_deg
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary
from studio.engine.props import heading_deg_of, rest_transform
from studio.engine.reach import figure_frame, take_placement
from studio.model.kinds import PropClass
from studio.model.project import Prop

TOP_TOLERANCE_M = 0.05
"""How far a table's top may be from the height `take` reaches for a cup to be put there."""


def put_within_reach(
    world: World,
    library: MotionLibrary,
    skeleton: Skeleton,
    ref: PropRef,
    agent: str,
    notes: list[str],
) -> bool:
    """Place `ref` on the top of the big prop under `take`'s hand; False (nothing placed) if
    the prop is placed already, is not small, or no top lies there."""
    entry = entry_or_none(ref.kind)
    if ref.id in world.props or entry is None or ref.prop_class is not PropClass.SMALL:
        return False
    fig = world.figures[agent]
    ground = np.array([fig.ground[0], 0.0, fig.ground[1]])
    placed = figure_frame(skeleton, ground, fig.heading_deg).compose(
        take_placement(library, skeleton, entry)
    )
    base = np.asarray(placed.translation, np.float64)
    for prop in world.props.values():
        top_entry = entry_or_none(prop.kind)
        top = top_entry.top_surface() if top_entry is not None else None
        if top is None or prop.prop_class is not PropClass.BIG:
            continue
        local = rest_transform(prop).inverse().apply(base)
        if abs(local[1] - top.height_m) < TOP_TOLERANCE_M and top.covers(local, -0.02):
            x, y, z = (round(float(v), 6) for v in base)
            heading = norm_deg(heading_deg_of(placed.rotation))
            world.props[ref.id] = Prop(
                ref.id, ref.kind, ref.prop_class, ref.name, (x, y, z), heading
            )
            world.new_props.append(ref.id)
            notes.append(f"{ref.id} stands on {prop.id}, within {agent}'s reach")
            return True
    return False
