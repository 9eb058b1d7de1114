"""The clips the composer plans, before they are placed in time: an `Item` per clip, a `Block`
per clause (its items, starting together or one after another), and a `Chain` of one
character's items that follow one another (turn, walk, turn, sit down).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from studio.composer.semantics import Event
from studio.core.time import TimeExpr
from studio.model.content import ClipContent, SpeechContent
from studio.model.project import Clip


@dataclass
class Item:
    """One clip to make: who, on which track, what, one pass's length and its loops.

    A `virtual` item makes no clip: it only holds time (a smile shows on the face for a while).
    """

    character: str
    track: str
    content: ClipContent
    pass_s: float | None
    loops: int = 1
    loopable: bool = False
    start_s: float = 0.0
    words: str = ""
    clip_id: str = ""
    virtual: bool = False
    optional: bool = False
    """A courtesy clip (a listener turning to the speaker): left out, rather than moving its
    clause, when it would fight another clip of its character for a joint."""

    @property
    def length_s(self) -> float:
        return (self.pass_s or 0.0) * self.loops

    @property
    def end_s(self) -> float:
        return self.start_s + self.length_s

    def clip(self) -> Clip:
        duration = None if isinstance(self.content, SpeechContent) else self.pass_s
        return Clip(
            self.clip_id, TimeExpr.at(round(self.start_s, 6)), self.content, duration, self.loops
        )


@dataclass
class Chain:
    """One character's items of a clause, each starting when the one before it ends."""

    items: list[Item] = field(default_factory=list)
    start_s: float = 0.0

    @property
    def end_s(self) -> float:
        return self.items[-1].end_s if self.items else self.start_s

    def add(self, item: Item) -> Item:
        item.start_s = self.end_s
        self.items.append(item)
        return item


@dataclass
class Block:
    """What one clause shows: its clips, all starting together, and its emotion."""

    event: Event
    items: list[Item] = field(default_factory=list)
    start_s: float = 0.0
    links: list[tuple[Item, Item]] = field(default_factory=list)
    """Clips of the block that follow one another (the walk to a table meets the put on it)."""
    action_s: float = 0.0
    """When (from the block's start) the clause's own action begins, after the approach."""

    @property
    def length_s(self) -> float:
        """Until its last clip ends (a walk to a table, then the put on it, are one block)."""
        return max((i.end_s - self.start_s for i in self.items), default=0.0)

    @property
    def end_s(self) -> float:
        return self.start_s + self.length_s

    def move(self, start_s: float) -> None:
        for i in self.items:
            i.start_s += start_s - self.start_s
        self.start_s = start_s

    def extend(self, length_s: float) -> bool:
        """Loop the loopable clips to last at least `length_s`; False if none can."""
        grown = False
        for i in self.items:
            if i.loopable and i.pass_s and i.length_s < length_s:
                i.loops = math.ceil(length_s / i.pass_s - 1e-9)
                grown = True
        return grown
