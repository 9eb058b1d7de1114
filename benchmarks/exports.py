"""Exporting a 10-minute, three-character project with speech (issue 7): goal under 2 s, and
within 3x of merely serialising the same bytes (formatting the sampled world as VRML97 text
and writing it). Prints one JSON object.

    python -m benchmarks.exports
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from studio.core.atomic import atomic_write_bytes
from studio.core.time import TimeExpr
from studio.edit import AddCharacter, InsertClip, Macro
from studio.edit.base import Command
from studio.formats import eml
from studio.formats.world import build_world
from studio.formats.write.vrml97 import vrml_bytes
from studio.model.content import AnimationContent, SpeechContent
from studio.model.markup import Markup
from studio.model.project import Character, Clip, Project
from studio.pipeline.spoken import evaluator_for, load_spoken

DURATION_S = 600.0
LINES = ("Hello there, how are you today?", "I am fine, thank you.", "Let us walk to the door.")


def project() -> Project:
    """Three characters; every 20 s each waves, nods or walks, and says a line."""
    p = Project(title="Ten minutes")
    commands: list[Command] = []
    for n, cid in enumerate(("ann", "bob", "cat")):
        commands.append(AddCharacter(Character(cid, cid.title(), position=(1.2 * n, 0.0, 0.0))))
        for k, t in enumerate(range(n * 5, int(DURATION_S) - 10, 20)):
            anim, track = [("wave", "right_arm"), ("nod", "head"), ("walk", "lower_body")][
                (k + n) % 3
            ]
            clip = Clip(f"{cid}_b{k}", TimeExpr.at(t), AnimationContent(anim), 2.4)
            commands.append(InsertClip(f"{cid}/{track}", clip))
            line = SpeechContent(Markup.plain(LINES[(k + n) % 3]))
            commands.append(
                InsertClip(f"{cid}/speech", Clip(f"{cid}_s{k}", TimeExpr.at(t + 1), line))
            )
    Macro("bench", commands).do(p)
    return p


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.eml"
        eml.write(project(), path)
        result, _, schedule = load_spoken(str(path))
        out = Path(tmp) / "bench.wrl"
        start = time.perf_counter()
        ev = evaluator_for(result, schedule)
        world = build_world(ev, path, out)
        data = vrml_bytes(world)
        atomic_write_bytes(out, data, keep_backup=False)
        export_s = time.perf_counter() - start
        # The baseline: only turning the sampled world into those bytes and writing them.
        start = time.perf_counter()
        atomic_write_bytes(out, vrml_bytes(world), keep_backup=False)
        serialise_s = time.perf_counter() - start
    ratio = export_s / max(serialise_s, 1e-9)
    report = {
        "benchmark": "export a 10-minute, three-character project with speech (VRML97)",
        "duration_s": DURATION_S,
        "bytes": len(data),
        "export_s": round(export_s, 3),
        "serialise_s": round(serialise_s, 4),
        "ratio_to_serialising": round(ratio, 1),
        "goal_s": 2.0,
        "meets_goal": export_s < 2.0,
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
