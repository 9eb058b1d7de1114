"""The motion library in output order, and `main`, which builds, checks and writes every motion."""

from __future__ import annotations

import sys
from collections.abc import Callable

from .feelings import cry, laugh, shrug, sigh
from .gestures import clap, knock, point, scratch_head, wave
from .head import look_around, nod, shake_head
from .kneel import kneel_down
from .locomotion import jump, kick, run, walk
from .manipulation import drink, give, hammer, pick_up, pull, push, put_down, put_on, throw
from .postures import bow, lie_down, sit_down, sleep, stand, stand_up
from .receive import receive
from .rig import OUT, ROOT
from .spec import Spec
from .take import take
from .together import hug, kiss, look
from .turning import turn
from .write import build, check, dump

ALL: list[Callable[[], Spec]] = [
    walk,
    run,
    jump,
    wave,
    sit_down,
    stand_up,
    kick,
    knock,
    hammer,
    point,
    nod,
    shake_head,
    scratch_head,
    pick_up,
    put_down,
    put_on,
    give,
    push,
    pull,
    throw,
    bow,
    clap,
    drink,
    lie_down,
    sleep,
    look_around,
    stand,
    receive,
    turn,
    shrug,
    laugh,
    cry,
    sigh,
    hug,
    kiss,
    look,
    kneel_down,
    take,
]


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    failed = False
    for make in ALL:
        spec = make()
        doc = build(spec)
        problems = check(doc)
        for p in problems:
            print(f"{spec.name}: {p}", file=sys.stderr)
        failed = failed or bool(problems)
        (OUT / f"{spec.name}.motion.json").write_text(dump(doc), encoding="utf-8")
    print(f"wrote {len(ALL)} motions to {OUT.relative_to(ROOT)}")
    return 1 if failed else 0
