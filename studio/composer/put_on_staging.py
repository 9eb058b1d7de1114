"""Putting a held prop on a surface, as the allocator stages it: the set-down clip whose hand lets
go over the surface's top (put_on.stage_put_on), the walk before it where the surface is out of
reach, a surface placed where none stood yet, and what the composer says about it."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from studio.composer.plan import Item
from studio.composer.put_on import Floor, PutOn, stage_put_on
from studio.composer.semantics import Event, PropRef
from studio.composer.world import base_radius, entry_or_none, facing_heading
from studio.engine.humanoid import Skeleton
from studio.engine.prop_motion import SET_DOWN
from studio.engine.props import catalogue
from studio.model.content import AnimationContent
from studio.model.project import Prop

if TYPE_CHECKING:
    from studio.composer.allocate import Allocator


def put_on_items(al: Allocator, e: Event, agent: str, item: Item) -> list[Item]:
    """`item`, and the walk before it, as staged to put its prop on `e.surface`."""
    content = item.content
    assert isinstance(content, AnimationContent)
    surface = e.surface
    if surface is None or content.animation not in SET_DOWN:
        return [item]
    entry = catalogue().resolve(surface.kind).entry
    if content.prop is None or entry.top_surface() is None:
        al.place(surface, agent, abs(float(entry.site("x_front")[2])))
        if entry.top_surface() is None:
            al.interp.problems.append(
                f"'{e.clause.text}': nothing stays on a {surface.kind}; put on the floor"
            )
        return [item]
    staged = _stage(al, agent, surface, content.prop)
    item.content = AnimationContent(staged.animation, prop=content.prop)
    item.pass_s = al.library[staged.animation].duration_s
    items = [item]
    if staged.walk_passes:
        walk = al._walk_item(e, agent, staged.walk_passes)
        item.start_s = walk.end_s
        items.insert(0, walk)
        fig = al.world.figures[agent]
        fig.ground = fig.ground + fig.forward * walk.loops * al._stride()
    _report(al, e, agent, surface, content.prop, staged)
    return items


def _stage(al: Allocator, agent: str, surface: PropRef, held: str) -> PutOn:
    character = al.character(agent)
    placed = al.world.props.get(surface.id)
    held_prop = al.world.props.get(held)
    floor = [
        Floor(np.array(p.position), base_radius(p.kind))
        for p in al.world.props.values()
        if p.id != surface.id and p.position[1] < 1e-6
    ]
    staged = stage_put_on(
        ground_m=al._ground(agent),
        heading_deg=al.world.figures[agent].heading_deg,
        surface=catalogue().resolve(surface.kind).entry,
        surface_at=None if placed is None else np.array(placed.position),
        held=None if held_prop is None else entry_or_none(held_prop.kind),
        floor=floor,
        library=al.library,
        skeleton=Skeleton.standard(character.loa, character.scale),
    )
    if placed is None and staged.surface_at is not None:
        x, _, z = (round(float(v), 6) for v in staged.surface_at)
        toward = np.array(al._ground(agent), np.float64) - np.array([x, 0.0, z])
        heading = facing_heading(surface.kind, toward)  # its user side towards the character
        prop = Prop(
            surface.id, surface.kind, surface.prop_class, surface.name, (x, 0.0, z), heading
        )
        al.world.props[surface.id] = prop
        al.world.new_props.append(surface.id)
    return staged


def _report(
    al: Allocator, e: Event, agent: str, surface: PropRef, held: str, staged: PutOn
) -> None:
    walk = f"walks {staged.walk_passes} pass(es), " if staged.walk_passes else ""
    y = staged.release_m[1]
    al.notes.append(
        f"{agent} {walk}puts {held} on {surface.id} ({staged.animation}: the hand lets go"
        f" {y:.2f} m high)"
    )
    if not staged.over_top:
        al.interp.problems.append(
            f"'{e.clause.text}': {agent} cannot reach over {surface.id} from where"
            f" {agent} stands; {held} may land beside it"
        )
