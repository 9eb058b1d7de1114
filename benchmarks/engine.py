"""Benchmark of the animation engine (issue 3): prints figures against a baseline measured in
the same run, a plain per-joint, per-frame Python implementation of the same evaluation.

    .venv/bin/python -m benchmarks.engine

1. One frame of three LOA2 characters with four overlapping clips each (goal: < 1 ms median).
2. Sampling a 60 s clip at 60 fps for an LOA2 skeleton (goal: < 50 ms), also with forward
   kinematics.
3. One frame of 1, 3, 10, 30 and 100 LOA2 characters with four clips each, batched across the
   cast (`Evaluator.poses`, issue 19; goals: 30 in <= 1.5 ms, 100 in <= 4 ms, >= 7x the plain
   Python loop) against the per-character evaluation and the plain loop, same run.
"""

from __future__ import annotations

import json
import math

import numpy as np

from benchmarks.timing import median_ms
from studio.core.time import TimeExpr
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary
from studio.engine.motion import Motion
from studio.engine.motion_json import motion_from_json
from studio.model.content import AnimationContent
from studio.model.kinds import BodyChannel
from studio.model.project import Character, Clip, Project, character_tracks

GROUPS = {
    "legs": (
        BodyChannel.LOWER_BODY,
        [
            "l_hip",
            "l_knee",
            "l_ankle",
            "r_hip",
            "r_knee",
            "r_ankle",
            "sacroiliac",
            "l_midtarsal",
            "r_midtarsal",
        ],
    ),
    "arm": (BodyChannel.RIGHT_ARM, ["r_shoulder", "r_elbow", "r_wrist", "r_index1", "r_index2"]),
    "head": (BodyChannel.HEAD, ["skullbase", "vc4", "vc2"]),
    "torso": (BodyChannel.UPPER_BODY, ["vl5", "vl3", "vt10", "vt6", "l_shoulder", "l_elbow"]),
}


def _motion(name: str, joints: list[str], keys: int = 9) -> Motion:
    rng = np.random.default_rng(abs(hash(name)) % 2**32)
    times = np.linspace(0.0, 1.2, keys).tolist()
    rotations = {
        j: {"times": times, "euler_deg": rng.uniform(-40, 40, (keys, 3)).round(3).tolist()}
        for j in joints
    }
    return motion_from_json(
        {
            "format": "studio-motion",
            "name": name,
            "duration_s": 1.2,
            "loop": "repeat",
            "registration": dict.fromkeys(joints, 2),
            "rotations": rotations,
        },
        name,
    )


LIBRARY = MotionLibrary(_motion(n, js) for n, (_, js) in GROUPS.items())


def _project(characters: int = 3) -> Project:
    p = Project()
    for i in range(characters):
        cid = f"c{i}"
        p.insert_character(i, Character(cid, cid), character_tracks(cid))
        for k, (name, (channel, _)) in enumerate(GROUPS.items()):
            clip = Clip(f"{cid}_{name}", TimeExpr.at(0.1 * k), AnimationContent(name), 1.2, 50)
            p.track(f"{cid}/{channel.value}").clips.append(clip)
    return p


# -- the baseline: the same evaluation, one joint and one frame at a time, in plain Python ---
def _slerp_py(a: list[float], b: list[float], u: float) -> list[float]:
    dot = sum(x * y for x, y in zip(a, b, strict=True))
    if dot < 0:
        b, dot = [-x for x in b], -dot
    if dot > 0.9995:
        out = [x + (y - x) * u for x, y in zip(a, b, strict=True)]
    else:
        th = math.acos(dot)
        s0, s1 = math.sin((1 - u) * th) / math.sin(th), math.sin(u * th) / math.sin(th)
        out = [s0 * x + s1 * y for x, y in zip(a, b, strict=True)]
    n = math.sqrt(sum(x * x for x in out))
    return [x / n for x in out]


def _baseline_frame(ev: Evaluator, t: float) -> dict[str, list[list[float]]]:
    poses = {}
    for cid, plan in ev.plans.items():
        joints = [[0.0, 0.0, 0.0, 1.0] for _ in plan.skeleton.names]
        for p in sorted(plan.clips, key=lambda c: float(max(c.rank))):
            mt = min(((t - p.start_s) % p.pass_s) * p.speed, p.motion.duration_s)
            w = float(p.influence(np.array([t]))[0])
            for m, j in zip(p.motion_columns, p.columns, strict=True):
                curve = list(p.motion.rotations.values())[int(m)]
                times = curve.times_s.tolist()
                k = max(
                    0,
                    min(
                        len(times) - 2,
                        next((i for i, x in enumerate(times) if x > mt), len(times)) - 1,
                    ),
                )
                u = (mt - times[k]) / (times[k + 1] - times[k])
                q = _slerp_py(curve.rotations[k].tolist(), curve.rotations[k + 1].tolist(), u)
                joints[int(j)] = _slerp_py(joints[int(j)], q, w)
        poses[cid] = joints
    return poses


def _baseline_fk(skeleton: Skeleton, rotations: np.ndarray) -> None:
    for f in range(rotations.shape[0]):
        world: list[np.ndarray] = []
        for j, parent in enumerate(skeleton.parents):
            local = rotations[f, j]
            world.append(local if parent < 0 else quat.multiply(world[parent], local))


CAST_SIZES = (1, 3, 10, 30, 100)


def _cast_frames(t: float) -> dict[str, dict[str, float]]:
    """One frame of casts of growing size: batched, per character, and the plain loop."""
    rows = {}
    for size in CAST_SIZES:
        ev = Evaluator(_project(size), LIBRARY)
        batched_ms = median_ms(lambda ev=ev: ev.poses(t), 200)
        each_ms = median_ms(lambda ev=ev: [ev.pose(c, t) for c in ev.plans], 20 if size < 30 else 5)
        loop_ms = median_ms(lambda ev=ev: _baseline_frame(ev, t), 10 if size < 30 else 3)
        rows[str(size)] = {
            "batched_ms": round(batched_ms, 3),
            "per_character_ms": round(each_ms, 3),
            "baseline_python_loop_ms": round(loop_ms, 3),
            "speedup_vs_loop": round(loop_ms / batched_ms, 1),
        }
    return rows


def main() -> None:
    ev = Evaluator(_project(), LIBRARY)
    t = 12.345

    def vectorised_frame() -> None:
        for cid in ev.plans:
            ev.pose(cid, t)

    frame_ms = median_ms(vectorised_frame, 200)
    frame_base_ms = median_ms(lambda: _baseline_frame(ev, t), 20)

    times = np.arange(0, 60.0, 1 / 60)
    single = Project()
    single.insert_character(0, Character("solo", "Solo"), character_tracks("solo"))
    legs = GROUPS["legs"][0].value
    single.track(f"solo/{legs}").clips.append(
        Clip("long", TimeExpr.at(0.0), AnimationContent("legs"), 1.2, 50)
    )
    solo = Evaluator(single, LIBRARY)
    skeleton = solo.plans["solo"].skeleton

    minute_ms = median_ms(lambda: solo.pose("solo", times), 10)

    def sample_minute_fk() -> None:
        pose = solo.pose("solo", times)
        skeleton.global_transforms(pose.rotations, pose.root_translation)

    minute_fk_ms = median_ms(sample_minute_fk, 10)
    few = times[:120]

    def baseline_sample() -> None:
        rot = np.array([_baseline_frame(solo, float(x))["solo"] for x in few])
        _baseline_fk(skeleton, rot)

    base_120_ms = median_ms(baseline_sample, 3)
    minute_base_ms = base_120_ms * len(times) / len(few)
    report = {
        "frame_3_characters_4_clips_ms": round(frame_ms, 3),
        "frame_baseline_python_loop_ms": round(frame_base_ms, 3),
        "frame_speedup": round(frame_base_ms / frame_ms, 1),
        "sample_60s_clip_at_60fps_ms": round(minute_ms, 2),
        "sample_60s_clip_at_60fps_with_fk_ms": round(minute_fk_ms, 2),
        "sample_baseline_python_loop_with_fk_ms": round(minute_base_ms, 1),
        "sample_baseline_note": "the Python loop is timed on 120 frames and scaled to 3600",
        "sample_speedup_with_fk": round(minute_base_ms / minute_fk_ms, 1),
        "cast_frame_4_clips_each": _cast_frames(t),
        "goals": {
            "frame_ms": 1.0,
            "sample_ms": 50.0,
            "cast_30_frame_ms": 1.5,
            "cast_100_frame_ms": 4.0,
            "cast_speedup_vs_loop": 7.0,
        },
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
