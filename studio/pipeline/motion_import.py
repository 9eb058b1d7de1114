"""Importing motion nobody here wrote into the motion library through the table `IMPORTERS`:
H-Anim VRML97, X3D and BVH (retargeted onto the H-Anim skeleton).

Each imported animation becomes a `Motion`. Its registration row is derived from the keys: a
joint whose rotation moves by more than `MOVING_DEG` registers 2 (it defines the motion), a
keyed joint that barely moves registers 1. Joints the LOA2 skeleton lacks are skipped with a
warning, as are tracks of other channels and interpolators without keys.

Every motion an importer makes goes through `ImportResult.add`, and `import_motion_file` checks
each with `motion_json.checked_motion` (the motion-file reader's own checks: finite numbers, key
times within the clip, a duration of 1 ms to an hour), so what is imported always validates;
what cannot be is an InputError at the animation's place in the file.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from studio.core.errors import InputError, Problem, Severity, SourceLocation, UsageError
from studio.core.ids import slug
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.motion import KeyInterpolation, LoopMode, Motion, RotationCurve, TranslationCurve
from studio.engine.motion_json import checked_motion
from studio.engine.retarget import retarget
from studio.formats.read import bvh, vrml97
from studio.formats.read.humanoid_motion import (
    JointInfo,
    VrmlAnimation,
    extract_humanoid_motion,
    humanoid_joints,
)

MOVING_DEG = 5.0
"""A keyed joint that turns more than this during the motion registers 2, else 1."""


@dataclass
class ImportResult:
    motions: list[Motion] = field(default_factory=list)
    warnings: list[Problem] = field(default_factory=list)
    places: list[SourceLocation] = field(default_factory=list)
    """Where each motion comes from in its file (its TimeSensor; 1:1 for a BVH file)."""

    def add(self, motion: Motion, place: SourceLocation) -> None:
        """Add an imported motion; `place` is where errors about it point."""
        self.motions.append(motion)
        self.places.append(place)


def _registration(rotations: dict[str, RotationCurve]) -> dict[str, int]:
    row = {}
    for joint, curve in rotations.items():
        first = curve.rotations[:1]
        turned = quat.to_axis_angle(quat.multiply(quat.inverse(first), curve.rotations))[:, 3]
        row[joint] = 2 if np.degrees(turned.max(initial=0.0)) > MOVING_DEG else 1
    return row


def _name(prefix: str, part: str) -> str:
    base = slug(f"{prefix}_{part}" if part else prefix, "motion")
    return re.sub(r"_+", "_", base)


def _from_vrml(
    anim: VrmlAnimation, joints: dict[str, JointInfo], prefix: str, warnings: list[Problem]
) -> Motion | None:
    skeleton = Skeleton.standard(2)
    duration = anim.cycle_interval_s
    rotations: dict[str, RotationCurve] = {}
    translation = None
    skipped: set[str] = set()
    for track in anim.tracks:
        if len(track.times) == 0:
            warnings.append(
                Problem(
                    track.location,
                    f"{track.interpolator or anim.name}: no keys; it moves nothing and is skipped",
                    Severity.WARNING,
                )
            )
            continue
        times = np.asarray(track.times, np.float64) * duration
        if track.channel == "rotation":
            if not skeleton.has(track.joint):
                skipped.add(track.joint)
                continue
            values = np.asarray(track.values, np.float64)
            q = quat.from_axis_angle(values[:, :3], values[:, 3])
            rotations[skeleton.names[skeleton.index(track.joint)]] = RotationCurve(
                times, q, KeyInterpolation.LINEAR
            )
        elif track.channel == "translation" and track.joint in ("HumanoidRoot", "humanoid_root"):
            rest = joints[track.joint].translation if track.joint in joints else track.values[0]
            translation = TranslationCurve(times, np.asarray(track.values, np.float64) - rest)
    for joint in sorted(skipped):
        warnings.append(
            Problem(
                anim.location,
                f"{anim.name}: joint '{joint}' is not an H-Anim LOA2 joint; its keys are skipped",
                Severity.WARNING,
            )
        )
    if not rotations:
        return None
    return Motion(
        name=_name(prefix, anim.name),
        duration_s=max(duration, 1e-3),
        rotations=rotations,
        registration=_registration(rotations),
        translation=translation,
        loop=LoopMode.CYCLE if anim.loop else LoopMode.ONCE,
        bounded=not anim.loop,
        category="imported",
        description=f"{anim.name} from {prefix}",
        loa=2
        if any(skeleton.regions[skeleton.index(j)].endswith("hand") for j in rotations)
        else 1,
        source=str(anim.location.file),
    )


def _from_bvh(path: Path, result: ImportResult) -> None:
    motion = bvh.read(path)
    result.warnings.extend(motion.warnings)
    place = SourceLocation(str(path), 1, 1)
    try:
        moved = retarget(motion)
    except UsageError as e:  # a skeleton it cannot map: about the file, so at its start
        raise InputError([Problem(place, str(e))]) from None
    result.warnings.extend(Problem(place, w, Severity.WARNING) for w in moved.warnings)
    frames = moved.rotations.shape[0]
    times = np.arange(frames, dtype=np.float64) * float(moved.frame_time_s)
    rotations = {
        j: RotationCurve(times, moved.rotations[:, i], KeyInterpolation.LINEAR)
        for i, j in enumerate(moved.joints)
    }
    duration = max(float(times[-1]), moved.frame_time_s)
    result.add(
        Motion(
            name=_name(path.name.split(".")[0], ""),
            duration_s=duration,
            rotations=rotations,
            registration=_registration(rotations),
            translation=TranslationCurve(times, moved.root_translation),
            loop=LoopMode.ONCE,
            category="imported",
            description=f"motion capture from {path.name}",
            loa=2,
            source=str(path),
        ),
        place,
    )


def _from_x3d(path: Path, prefix: str, result: ImportResult) -> None:
    from studio.formats.read import x3d

    scene = x3d.read(path)
    result.warnings.extend(scene.warnings)
    _from_animations(scene.animations, {j.name: j for j in scene.joints}, prefix, result)


def _from_vrml97(path: Path, prefix: str, result: ImportResult) -> None:
    scene = vrml97.read(path)
    result.warnings.extend(scene.warnings)
    joints = {j.name: j for j in humanoid_joints(scene)}
    _from_animations(extract_humanoid_motion(scene), joints, prefix, result)


def _from_animations(
    animations: list[VrmlAnimation], joints: dict[str, JointInfo], prefix: str, result: ImportResult
) -> None:
    for anim in animations:
        result.warnings.extend(anim.warnings)
        m = _from_vrml(anim, joints, prefix, result.warnings)
        if m is not None:
            result.add(m, anim.location)


@dataclass(frozen=True)
class Importer:
    """One motion format: the file names it reads, what it is called, and its reader (which
    adds the file's motions and warnings to the result; InputError for a file it cannot use)."""

    suffixes: tuple[str, ...]
    label: str
    read: Callable[[Path, str, ImportResult], None]

    @property
    def title(self) -> str:
        """How help and dialogs name it: `H-Anim VRML97 (.wrl, .wrl.gz, .wrz)`."""
        return f"{self.label} ({', '.join(self.suffixes)})"


IMPORTERS: tuple[Importer, ...] = (
    Importer((".wrl", ".wrl.gz", ".wrz"), "H-Anim VRML97", _from_vrml97),
    Importer((".x3d",), "X3D", _from_x3d),
    Importer((".bvh",), "BVH", lambda path, _prefix, result: _from_bvh(path, result)),
)
"""Every motion format `studio import` and File ▸ Import read."""

MOTION_SUFFIXES = tuple(s for i in IMPORTERS for s in i.suffixes)


def importers_text() -> str:
    """`H-Anim VRML97 (.wrl, .wrl.gz, .wrz), X3D (.x3d) or BVH (.bvh)`, for help and errors."""
    titles = [i.title for i in IMPORTERS]
    return ", ".join(titles[:-1]) + " or " + titles[-1]


def importer_for(path: Path | str) -> Importer | None:
    """The importer of a file, by its name's ending (any case); None when none reads it."""
    lower = Path(path).name.lower()
    return next((i for i in IMPORTERS if lower.endswith(i.suffixes)), None)


def import_motion_file(path: Path | str) -> ImportResult:
    """Every animation in the file, as library motions; InputError for a file it cannot use."""
    p = Path(path)
    importer = importer_for(p)
    if importer is None:
        raise UsageError(f"{p}: not a motion file the studio reads ({importers_text()})")
    result = ImportResult()
    prefix = re.sub(r"[_\-]?h-?anim\b", "", p.name.lower().split(".")[0]) or "motion"
    importer.read(p, prefix, result)
    whole_file = SourceLocation(str(p), 1, 1)
    places = [*result.places, *[whole_file] * (len(result.motions) - len(result.places))]
    result.motions = [checked_motion(m, at) for m, at in zip(result.motions, places, strict=False)]
    return result
