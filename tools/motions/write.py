"""Building a motion document (with its solved root), checking it against joint limits and the
floor as the engine plays it, and dumping it as JSON.
"""

from __future__ import annotations

import json
import re
from typing import Any

import numpy as np

from studio.engine.limits import check_limits
from studio.engine.motion_json import motion_from_json

from .curves import key_times
from .rig import CHECK_RATE_HZ, SK, Float
from .spec import Spec


def played(doc: dict[str, Any], times: Float) -> tuple[list[str], Float, Float]:
    """Joint names, Euler XYZ (F, N, 3) and translation of a motion as the engine samples it."""
    motion = motion_from_json(doc, doc["name"])
    rotations, translation = motion.sample(times)
    from studio.engine.limits import to_euler

    return list(motion.joints), to_euler(rotations, "XYZ"), translation


def build(spec: Spec) -> dict[str, Any]:
    doc = spec.to_json(None)
    if spec.root is not None:
        tt = key_times(spec.duration_s, CHECK_RATE_HZ)
        motion = motion_from_json(doc, spec.name)
        doc = spec.to_json((tt, spec.root(motion)))
    return doc


def check(doc: dict[str, Any]) -> list[str]:
    motion = motion_from_json(doc, doc["name"])
    times = np.arange(0.0, motion.duration_s + 1e-9, 1.0 / CHECK_RATE_HZ)
    rotations, translation = motion.sample(times)
    problems = [str(v) for v in check_limits(motion.joints, rotations)[:5]]
    local = SK.rest_rotations((len(times),))
    local[:, [SK.index(j) for j in motion.joints]] = rotations
    low = SK.global_transforms(local, translation).joint_positions[..., 1].min()
    if low < -0.02:
        problems.append(f"a joint goes {-low:.3f} m through the floor")
    return problems


def dump(doc: dict[str, Any]) -> str:
    text = json.dumps(doc, indent=1, ensure_ascii=False)
    # Rows of numbers on one line each: readable diffs without one number per line.
    return (
        re.sub(r"\[\s*([-0-9.e,\s]+?)\s*\]", lambda m: "[" + re.sub(r"\s+", " ", m[1]) + "]", text)
        + "\n"
    )
