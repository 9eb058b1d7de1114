"""The motion file format (`*.motion.json`): one library animation as JSON, documented in
docs/motions.md. `motion_from_json` checks every value and names what is wrong.

    {"format": "studio-motion", "version": 1, "name": "wave", "category": "gesture",
     "description": "...", "duration_s": 1.5, "loop": "repeat", "bounded": true,
     "repeatable": true, "loa": 1, "ends_in": "standing", "starts_in": "standing",
     "registration": {"r_shoulder": 2, "r_elbow": 2, "r_wrist": 2},
     "rotations": {"r_elbow": {"times": [0, 0.75, 1.5], "euler_deg": [[0, 0, 0], ...],
                               "order": "XYZ", "interpolation": "smooth"}},
     "translation": {"times": [...], "values": [[x, y, z], ...]}}

A joint's keys are either `euler_deg` (degrees, intrinsic rotations in `order`, default XYZ)
or `axis_angle` (x, y, z, angle in radians: the VRML form importers write). `ends_in` and
`starts_in` (standing, seated, lying or kneeling; default standing) name the posture of the last
and first pose; they are written only when not standing.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from studio.core.errors import InputError, Problem, SourceLocation
from studio.engine import quaternion as quat
from studio.engine.motion import (
    KeyInterpolation,
    LoopMode,
    Motion,
    Posture,
    RotationCurve,
    TranslationCurve,
)

FORMAT = "studio-motion"
VERSION = 1


class _Checker:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, message: str) -> InputError:
        return InputError.at(self.source, 1, 1, f"{where}: {message}")

    def number(
        self, value: Any, where: str, low: float = -math.inf, high: float = math.inf
    ) -> float:
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
        ):
            raise self.fail(where, f"expected a number, not {value!r}")
        if not low <= value <= high:
            raise self.fail(where, f"{value} is out of range ({low} to {high})")
        return float(value)

    def rows(self, value: Any, where: str, width: int) -> np.ndarray:
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise self.fail(where, f"expected rows of {width} numbers") from None
        if arr.ndim != 2 or arr.shape[1] != width or not np.all(np.isfinite(arr)):
            raise self.fail(where, f"expected rows of {width} finite numbers")
        return arr

    def times(self, value: Any, where: str, duration_s: float, count: int) -> np.ndarray:
        t = self.rows([[x] for x in value] if isinstance(value, list) else None, where, 1)[:, 0]
        if len(t) != count or len(t) == 0:
            raise self.fail(where, f"{len(t)} times for {count} keys")
        if np.any(np.diff(t) < 0):
            raise self.fail(where, "key times must not go backwards")
        # Times and durations are written to microseconds: allow that much rounding.
        if t[0] < -1e-6 or t[-1] > duration_s + 1e-6:
            raise self.fail(where, f"key times must lie within 0 to {duration_s} s")
        return t


def _rotation_curve(c: _Checker, joint: str, spec: Any, duration_s: float) -> RotationCurve:
    where = f"rotations.{joint}"
    if not isinstance(spec, Mapping):
        raise c.fail(where, "expected an object with times and euler_deg or axis_angle")
    if "euler_deg" in spec:
        order = spec.get("order", "XYZ")
        if not isinstance(order, str) or sorted(order) != ["X", "Y", "Z"]:
            raise c.fail(f"{where}.order", f"expected an axis order such as XYZ, not {order!r}")
        angles = c.rows(spec["euler_deg"], f"{where}.euler_deg", 3)
        q = quat.from_euler(angles, order, degrees=True)
    elif "axis_angle" in spec:
        rows = c.rows(spec["axis_angle"], f"{where}.axis_angle", 4)
        q = quat.from_axis_angle(rows[:, :3], rows[:, 3])
    else:
        raise c.fail(where, "needs euler_deg or axis_angle keys")
    times = c.times(spec.get("times"), f"{where}.times", duration_s, len(q))
    try:
        interp = KeyInterpolation(spec.get("interpolation", "smooth"))
    except ValueError:
        raise c.fail(f"{where}.interpolation", "expected smooth or linear") from None
    return RotationCurve(times, q, interp)


def motion_from_json(data: Mapping[str, Any], source: str) -> Motion:
    """A Motion from its JSON object; InputError names `source` and the offending key."""
    c = _Checker(source)
    if data.get("format") != FORMAT:
        raise c.fail("format", f'not a studio motion file (expected "format": "{FORMAT}")')
    if data.get("version", VERSION) != VERSION:
        raise c.fail(
            "version", f"version {data.get('version')} is not readable (this reads {VERSION})"
        )
    name = data.get("name")
    if not isinstance(name, str) or not name:
        raise c.fail("name", "a motion needs a name")
    duration = c.number(data.get("duration_s"), "duration_s", 1e-3, 3600.0)
    try:
        loop = LoopMode(data.get("loop", "repeat"))
    except ValueError:
        raise c.fail("loop", "expected cycle, repeat or once") from None
    rotations = {
        str(j): _rotation_curve(c, str(j), spec, duration)
        for j, spec in dict(data.get("rotations", {})).items()
    }
    registration: dict[str, int] = {}
    for joint, value in dict(data.get("registration", {})).items():
        if value not in (0, 1, 2) or isinstance(value, bool):
            raise c.fail(f"registration.{joint}", f"expected 0, 1 or 2, not {value!r}")
        registration[str(joint)] = int(value)
    for joint in rotations:
        registration.setdefault(joint, 1)
    ends_in, starts_in = _posture(c, data, "ends_in"), _posture(c, data, "starts_in")
    translation = None
    if data.get("translation") is not None:
        spec = data["translation"]
        values = c.rows(spec.get("values"), "translation.values", 3)
        times = c.times(spec.get("times"), "translation.times", duration, len(values))
        translation = TranslationCurve(times, values)
    return Motion(
        name=name,
        duration_s=duration,
        rotations=rotations,
        registration=registration,
        translation=translation,
        loop=loop,
        bounded=bool(data.get("bounded", True)),
        repeatable=bool(data.get("repeatable", True)),
        category=str(data.get("category", "general")),
        description=str(data.get("description", "")),
        loa=int(c.number(data.get("loa", 1), "loa", 1, 2)),
        source=source,
        extra={k: v for k, v in data.items() if k.startswith("x_")},
        ends_in=ends_in,
        starts_in=starts_in,
    )


def _posture(c: _Checker, data: Mapping[str, Any], key: str) -> Posture:
    try:
        return Posture(data.get(key, Posture.STANDING.value))
    except ValueError:
        names = ", ".join(p.value for p in Posture)
        raise c.fail(key, f"expected one of {names}, not {data.get(key)!r}") from None


def motion_to_json(motion: Motion) -> dict[str, Any]:
    """The JSON object of a motion, keys as axis-angle rows (exact, as importers write)."""
    rotations: dict[str, Any] = {}
    for joint, curve in motion.rotations.items():
        aa = quat.to_axis_angle(curve.rotations)
        rotations[joint] = {
            "times": [round(float(t), 6) for t in curve.times_s],
            "axis_angle": [[round(float(x), 7) for x in row] for row in aa],
            "interpolation": curve.interpolation.value,
        }
    out: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "name": motion.name,
        "category": motion.category,
        "description": motion.description,
        "duration_s": round(motion.duration_s, 6),
        "loop": motion.loop.value,
        "bounded": motion.bounded,
        "repeatable": motion.repeatable,
        "loa": motion.loa,
        "registration": dict(motion.registration),
        "rotations": rotations,
    }
    for key, posture in (("ends_in", motion.ends_in), ("starts_in", motion.starts_in)):
        if posture is not Posture.STANDING:
            out[key] = posture.value
    if motion.translation is not None:
        out["translation"] = {
            "times": [round(float(t), 6) for t in motion.translation.times_s],
            "values": [[round(float(x), 6) for x in row] for row in motion.translation.values],
        }
    return out


def checked_motion(motion: Motion, place: SourceLocation) -> Motion:
    """`motion` when its motion file would read back (`motion_from_json` of `motion_to_json`,
    the very checks `studio validate` applies), else InputError at `place` (the file and line
    it was imported from) naming what is wrong. Every importer's motion goes through here, so
    nothing an importer accepts can make a project that does not validate."""
    try:
        motion_from_json(motion_to_json(motion), motion.source)
    except InputError as e:
        raise InputError(
            [Problem(place, f"{motion.name}: {p.message}") for p in e.problems]
        ) from None
    return motion


def read_motion_text(text: str, source: str) -> Motion:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError.at(source, e.lineno, e.colno, f"not valid JSON: {e.msg}") from None
    if not isinstance(data, dict):
        raise InputError.at(source, 1, 1, "a motion file holds one JSON object")
    return motion_from_json(data, source)
