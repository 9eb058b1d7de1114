"""Benchmark of the environment director: a 10-minute, three-character project whose faces
change emotion every second, directed in full, against a baseline measured in the same run.

    .venv/bin/python -m benchmarks.director

The baseline is the naive director: at each 10 Hz sample it re-evaluates every character's
face from scratch (studio.engine.face_keys.face_weights, which rebuilds the curves per call)
and recomputes the priorities, with no caching or vectorisation. It is timed on the first
minute and scaled to ten (it grows linearly with the samples). Goal: directing < 100 ms.
"""

from __future__ import annotations

import json
import time

import numpy as np

from benchmarks.timing import median_ms
from studio.core.time import TimeExpr
from studio.director import direct, plan
from studio.director.emotion import FACE_EMOTIONS
from studio.director.rules import default_rules
from studio.engine.face_keys import face_weights
from studio.model.kinds import Expression
from studio.model.project import Character, ExpressionKey, Project, character_tracks
from studio.model.schedule import Schedule, resolve

DURATION_S = 600
CAST = ("ann", "ben", "cat")


def _project() -> Project:
    p = Project(title="Benchmark")
    rng = np.random.default_rng(7)
    expressions = list(Expression)
    for i, cid in enumerate(CAST):
        p.insert_character(
            i, Character(cid, cid, position=(1.5 * i, 0.0, 0.0)), character_tracks(cid)
        )
        keys = p.track(f"{cid}/expression").keys
        for t in range(DURATION_S + 1):
            x = expressions[int(rng.integers(len(expressions)))]
            keys.append(ExpressionKey(TimeExpr.at(float(t)), x, round(float(rng.uniform()), 3)))
    return p


def _naive(project: Project, schedule: Schedule, seconds: float) -> list[int]:
    """Per sample: every face from scratch, priorities, argmax with hysteresis."""
    rules = default_rules()
    w, timing = rules.priority, rules.timing
    focus, start, out = 0, 0.0, []
    for k in range(int(seconds * timing["sample_hz"]) + 1):
        t = k / timing["sample_hz"]
        priority = []
        for cid in CAST:
            faces = face_weights(project, schedule, cid, t)["expression"]
            level = max(
                (v * share for x, v in faces.items() for _, share in FACE_EMOTIONS[Expression(x)]),
                default=0.0,
            )
            priority.append(w["character"] + w["emotion"] * level)
        best = int(np.argmax(priority))
        if (
            t - start >= timing["min_shot_s"]
            and priority[best] >= priority[focus] + timing["switch_margin"]
        ):
            focus, start = best, t
        out.append(focus)
    return out


def main() -> None:
    project = _project()
    schedule = resolve(project)
    result = plan(project, schedule)
    plan_ms = median_ms(lambda: plan(project, schedule), 5)
    direct_ms = median_ms(lambda: direct(project, schedule), 5)
    macro = direct(project, schedule)
    t0 = time.perf_counter()
    macro.do(project)
    apply_ms = (time.perf_counter() - t0) * 1000.0
    t0 = time.perf_counter()
    _naive(project, schedule, 60.0)
    baseline_ms = (time.perf_counter() - t0) * 1000.0 * DURATION_S / 60.0
    report = {
        "project": {
            "duration_s": DURATION_S,
            "characters": len(CAST),
            "expression_keys": 3 * (DURATION_S + 1),
        },
        "plan_ms": round(plan_ms, 2),
        "direct_ms": round(direct_ms, 2),
        "goal_ms": 100,
        "meets_goal": direct_ms < 100,
        "baseline_naive_ms": round(baseline_ms, 1),
        "baseline_note": "per-sample re-evaluation via face_weights, timed on 60 s and scaled to 600 s",
        "speedup": round(baseline_ms / direct_ms, 1),
        "apply_macro_ms": round(apply_ms, 1),
        "apply_note": "Macro.do: the edit layer's per-insert id and time checks (not the director)",
        "clips": {
            "camera": len(result.shots),
            "light": len(result.lights),
            "music": len(result.music),
        },
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
