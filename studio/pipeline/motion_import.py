"""Importing motion nobody here wrote into the motion library: H-Anim VRML97 (`.wrl`,
`.wrl.gz`), X3D (`.x3d`) and BVH (`.bvh`, retargeted onto the H-Anim skeleton).

Each imported animation becomes a `Motion`. Its registration row is derived from the keys: a
joint whose rotation moves by more than `MOVING_DEG` registers 2 (it defines the motion), a
keyed joint that barely moves registers 1. Joints the LOA2 skeleton lacks are skipped with a
warning, as are tracks of other channels.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from studio.core.errors import Problem, Severity, SourceLocation, UsageError
from studio.core.ids import slug
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.motion import KeyInterpolation, LoopMode, Motion, RotationCurve, TranslationCurve
from studio.engine.retarget import retarget
from studio.formats import bvh, vrml97
from studio.formats.vrml_motion import (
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
    moved = retarget(motion)
    place = SourceLocation(str(path), 1, 1)
    result.warnings.extend(Problem(place, w, Severity.WARNING) for w in moved.warnings)
    frames = moved.rotations.shape[0]
    times = np.arange(frames, dtype=np.float64) * float(moved.frame_time_s)
    rotations = {
        j: RotationCurve(times, moved.rotations[:, i], KeyInterpolation.LINEAR)
        for i, j in enumerate(moved.joints)
    }
    duration = max(float(times[-1]), moved.frame_time_s)
    result.motions.append(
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
        )
    )


def import_motion_file(path: Path | str) -> ImportResult:
    """Every animation in the file, as library motions; InputError for a file it cannot use."""
    p = Path(path)
    result = ImportResult()
    lower = p.name.lower()
    prefix = re.sub(r"[_\-]?h-?anim\b", "", lower.split(".")[0]) or "motion"
    if lower.endswith(".bvh"):
        _from_bvh(p, result)
    elif lower.endswith(".x3d"):
        from studio.formats import x3d_motion

        x3d = x3d_motion.read(p)
        result.warnings.extend(x3d.warnings)
        joints = {j.name: j for j in x3d.joints}
        for anim in x3d.animations:
            result.warnings.extend(anim.warnings)
            m = _from_vrml(anim, joints, prefix, result.warnings)
            if m is not None:
                result.motions.append(m)
    elif lower.endswith((".wrl", ".wrl.gz", ".wrz")):
        scene = vrml97.read(p)
        result.warnings.extend(scene.warnings)
        joints = {j.name: j for j in humanoid_joints(scene)}
        for anim in extract_humanoid_motion(scene):
            result.warnings.extend(anim.warnings)
            m = _from_vrml(anim, joints, prefix, result.warnings)
            if m is not None:
                result.motions.append(m)
    else:
        raise UsageError(f"{p}: not a motion file the studio reads (.wrl, .wrl.gz, .x3d, .bvh)")
    return result
