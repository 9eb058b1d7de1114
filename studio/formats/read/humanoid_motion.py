"""H-Anim keyframe motion and skeletons from a parsed VRML97 world.

Motion follows the ROUTEs: TimeSensor.fraction_changed -> interpolator.set_fraction, then
interpolator.value_changed -> Joint.set_rotation / set_translation. Times stay fractions of the
sensor's cycle (0..1); rotation values are the file's axis-angle (x y z angle_rad), translations
metres. Doubtful keys are repaired and reported as warnings on the animation, never raised.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import numpy.typing as npt

from studio.core.errors import Problem, Severity, SourceLocation
from studio.formats.read.vrml97.nodes import NOWHERE, Route, VrmlNode, VrmlScene

Channel = Literal["rotation", "translation"]
FloatArray = npt.NDArray[np.float64]

JOINT_TYPES = frozenset({"Joint", "HAnimJoint"})
HUMANOID_TYPES = frozenset({"Humanoid", "HAnimHumanoid"})
_REFERENCE_LISTS = ("joints", "segments", "sites", "viewpoints")
"""Humanoid fields that USE nodes placed in the body; walked after it, only for strays."""
_INTERPOLATOR_CHANNELS: dict[str, Channel] = {
    "OrientationInterpolator": "rotation",
    "PositionInterpolator": "translation",
}
_TARGET_CHANNELS: dict[str, Channel] = {
    "set_rotation": "rotation",
    "rotation": "rotation",
    "set_translation": "translation",
    "translation": "translation",
}
_WIDTH: dict[Channel, int] = {"rotation": 4, "translation": 3}
_IDENTITY_ROTATION = (0.0, 0.0, 1.0, 0.0)
_SENSOR_SUFFIX = re.compile(r"[_\- ]?(?:time(?:r|sensor)?|clock|sensor)$", re.IGNORECASE)


@dataclass
class JointTrack:
    """The keys one interpolator gives one joint channel."""

    joint: str
    channel: Channel
    times: FloatArray
    """(N,) fractions of the cycle, 0..1, non-decreasing."""
    values: FloatArray
    """(N, 4) axis-angle (x, y, z, angle_rad) for rotation; (N, 3) metres for translation."""
    interpolator: str = ""
    location: SourceLocation = NOWHERE


@dataclass
class VrmlAnimation:
    """One TimeSensor's motion: the tracks its fraction drives."""

    name: str
    """A display name: the DEF name without "hanim_" and a "_Time" suffix ("Walk")."""
    cycle_interval_s: float
    loop: bool
    tracks: list[JointTrack] = field(default_factory=list)
    def_name: str = ""
    location: SourceLocation = NOWHERE
    warnings: list[Problem] = field(default_factory=list)

    def joints(self) -> list[str]:
        return sorted({t.joint for t in self.tracks})


@dataclass
class JointInfo:
    """One Joint of the skeleton, as the file gives it (metres, radians)."""

    name: str
    center: FloatArray
    parent: str | None
    def_name: str | None = None
    translation: FloatArray = field(default_factory=lambda: np.zeros(3))
    rotation: FloatArray = field(default_factory=lambda: np.array(_IDENTITY_ROTATION))
    llimit: tuple[float, ...] = ()
    ulimit: tuple[float, ...] = ()
    limit_orientation: FloatArray = field(default_factory=lambda: np.array(_IDENTITY_ROTATION))
    stiffness: tuple[float, ...] = ()
    location: SourceLocation = NOWHERE


def joint_name(node: VrmlNode) -> str:
    """The H-Anim name: the `name` field without a nonstandard "hanim_", else the DEF name's."""
    name = (node.string("name") or "").strip().removeprefix("hanim_")
    return name or (node.def_name or "").removeprefix("hanim_")


def display_name(def_name: str) -> str:
    """A TimeSensor's display name: Walk_Time -> Walk, hanim_wave_time -> wave."""
    core = _SENSOR_SUFFIX.sub("", def_name.removeprefix("hanim_")).strip("_- ")
    return core.replace("_", " ") if core else def_name


def extract_humanoid_motion(scene: VrmlScene) -> list[VrmlAnimation]:
    """One animation per TimeSensor that drives at least one Joint, in file order."""
    outgoing: dict[int, list[Route]] = defaultdict(list)
    for route in scene.routes:
        outgoing[id(route.from_node)].append(route)
    animations = []
    for sensor in scene.iter_nodes():
        if sensor.type_name == "TimeSensor" and sensor.def_name:
            animation = _animation(sensor, sensor.def_name, outgoing)
            if animation.tracks or animation.warnings:
                animations.append(animation)
    return animations


def _animation(sensor: VrmlNode, def_name: str, outgoing: dict[int, list[Route]]) -> VrmlAnimation:
    interval = sensor.numbers("cycleInterval")
    loop = sensor.get("loop", False)
    animation = VrmlAnimation(
        display_name(def_name),
        interval[0] if interval else 1.0,
        loop is True,
        def_name=def_name,
        location=sensor.location,
    )
    for route in outgoing[id(sensor)]:
        interpolator = route.to_node
        channel = _INTERPOLATOR_CHANNELS.get(interpolator.type_name)
        if channel is None or route.from_field != "fraction_changed":
            continue
        keys: tuple[FloatArray, FloatArray] | None = None
        for target in outgoing[id(interpolator)]:
            track_channel = _joint_channel(target, channel, animation.warnings)
            if track_channel is None:
                continue
            if keys is None:
                keys = _keys(interpolator, _WIDTH[channel], animation.warnings)
            times, values = keys  # each track owns its arrays, even when joints share keys
            animation.tracks.append(
                JointTrack(
                    joint_name(target.to_node),
                    track_channel,
                    times.copy(),
                    values.copy(),
                    interpolator.def_name or interpolator.type_name,
                    interpolator.location,
                )
            )
    return animation


def _joint_channel(route: Route, channel: Channel, warnings: list[Problem]) -> Channel | None:
    """The channel `route` drives on a Joint, or None when it is not value -> Joint channel."""
    if route.from_field != "value_changed" or route.to_node.type_name not in JOINT_TYPES:
        return None
    target = _TARGET_CHANNELS.get(route.to_field)
    if target is None:
        return None
    if target != channel:
        message = (
            f"ROUTE sends a {route.from_node.type_name}'s value ({channel}) to "
            f"{route.to_node.def_name}.{route.to_field}; the route is not used"
        )
        warnings.append(Problem(route.location, message, Severity.WARNING))
        return None
    return target


def _keys(
    interpolator: VrmlNode, width: int, warnings: list[Problem]
) -> tuple[FloatArray, FloatArray]:
    """Checked `key` / `keyValue` arrays: complete tuples, equal lengths, sorted, valid axes."""
    name = interpolator.def_name or interpolator.type_name
    key_place = interpolator.field_locations.get("key", interpolator.location)
    value_place = interpolator.field_locations.get("keyValue", interpolator.location)

    def warn(place: SourceLocation, message: str) -> None:
        warnings.append(Problem(place, f"{name}: {message}", Severity.WARNING))

    key = interpolator.numbers("key")
    flat = interpolator.numbers("keyValue")
    whole = len(flat) // width
    if len(flat) % width:
        warn(
            value_place,
            f"keyValue has {len(flat)} numbers, not a multiple of {width}; "
            f"the last {len(flat) % width} are ignored",
        )
    if len(key) != whole:
        used = min(len(key), whole)
        warn(
            value_place,
            f"{len(key)} keys but {whole} keyValues; only the first {used} pairs are used",
        )
    count = min(len(key), whole)
    times = np.array(key[:count], dtype=np.float64)
    values = np.array(flat[: count * width], dtype=np.float64).reshape(count, width)
    if width == 4:
        _repair_axes(values, lambda message: warn(value_place, message))
    if count > 1 and bool(np.any(np.diff(times) < 0)):
        first = int(np.argmax(np.diff(times) < 0)) + 1
        warn(
            key_place,
            f"keys out of order (key {first} is {times[first]:g} after {times[first - 1]:g}); "
            "the keys are sorted",
        )
        order = np.argsort(times, kind="stable")
        times, values = times[order], values[order]
    return times, values


def _repair_axes(values: FloatArray, warn: Callable[[str], None]) -> None:
    """Replace rotations with a zero-length axis by the identity, in place, with one warning."""
    zero = np.flatnonzero(np.linalg.norm(values[:, :3], axis=1) == 0.0)
    if zero.size == 0:
        return
    shown = ", ".join(str(int(i)) for i in zero[:8]) + (", ..." if zero.size > 8 else "")
    warn(
        f"{zero.size} keyValue rotation(s) (index {shown}) have a zero-length axis; "
        "the identity rotation is used for them"
    )
    values[zero] = _IDENTITY_ROTATION


def humanoid_joints(scene: VrmlScene) -> list[JointInfo]:
    """Every Joint once, parents before children, following the children nesting."""
    joints: list[JointInfo] = []
    seen: set[int] = set()
    strays: list[VrmlNode] = []
    for node in scene.nodes:
        _walk_joints(node, None, joints, seen, strays)
    for node in strays:
        _walk_joints(node, None, joints, seen, [])
    return joints


def _walk_joints(
    node: VrmlNode,
    parent: str | None,
    joints: list[JointInfo],
    seen: set[int],
    strays: list[VrmlNode],
) -> None:
    if id(node) in seen:
        return
    seen.add(id(node))
    if node.type_name in JOINT_TYPES:
        info = _joint_info(node, parent)
        joints.append(info)
        parent = info.name
    humanoid = node.type_name in HUMANOID_TYPES
    for name, value in node.fields.items():
        children = [value] if isinstance(value, VrmlNode) else value
        if not isinstance(children, list):
            continue
        for child in children:
            if not isinstance(child, VrmlNode):
                continue
            if humanoid and name in _REFERENCE_LISTS:
                strays.append(child)
            else:
                _walk_joints(child, parent, joints, seen, strays)


def _joint_info(node: VrmlNode, parent: str | None) -> JointInfo:
    return JointInfo(
        joint_name(node),
        _vector(node, "center", (0.0, 0.0, 0.0)),
        parent,
        def_name=node.def_name,
        translation=_vector(node, "translation", (0.0, 0.0, 0.0)),
        rotation=_vector(node, "rotation", _IDENTITY_ROTATION),
        llimit=tuple(node.numbers("llimit")),
        ulimit=tuple(node.numbers("ulimit")),
        limit_orientation=_vector(node, "limitOrientation", _IDENTITY_ROTATION),
        stiffness=tuple(node.numbers("stiffness")),
        location=node.location,
    )


def _vector(node: VrmlNode, name: str, default: tuple[float, ...]) -> FloatArray:
    numbers = node.numbers(name)
    return np.array(numbers if len(numbers) == len(default) else default, dtype=np.float64)
