"""`studio pose` and `studio add`: the animation engine from the command line (SPEC.md)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from studio.core.errors import InputError, UsageError
from studio.core.files import writing
from studio.core.time import MAX_CLOCK_VALUE_S, TimeExpr, format_number
from studio.edit import AddCharacter, InsertClip, Macro
from studio.edit.structure import MAX_FRAME_RATE
from studio.engine import quaternion as quat
from studio.engine.library import MotionLibrary, builtin_library
from studio.engine.prop_motion import prop_places
from studio.engine.registration import channel_for, registration_row
from studio.engine.relations_fix import RelationFix
from studio.formats import eml
from studio.formats.eml.reader import LoadResult
from studio.model.content import AnimationContent
from studio.model.kinds import TrackKind
from studio.model.project import Clip, Project, track_id
from studio.model.schedule import Schedule, resolve
from studio.pipeline.project_import import character_for
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.speech.project_speech import ProjectSpeech

Json = dict[str, Any]


def time_offset_argument(text: str) -> float:
    """argparse type of an option in seconds that may be negative (`--start`, `--at`): a
    finite number within the longest clock value EML takes; else argparse's exit 2."""
    try:
        x_s = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of seconds, not '{text}'") from None
    # float() takes 'nan', 'inf' and '1e999': none of them is a time.
    if not math.isfinite(x_s) or abs(x_s) > MAX_CLOCK_VALUE_S:
        raise argparse.ArgumentTypeError(
            f"must be a finite number of seconds (at most {format_number(MAX_CLOCK_VALUE_S)}),"
            f" not '{text}'"
        )
    return x_s


def frame_rate_argument(text: str) -> float:
    """argparse type of `--fps`: frames per second, above 0 and at most MAX_FRAME_RATE."""
    try:
        fps = float(text)
    except ValueError:
        fps = math.nan
    if not 0.0 < fps <= MAX_FRAME_RATE:  # also false for nan
        raise argparse.ArgumentTypeError(
            f"must be frames per second, above 0 and at most {MAX_FRAME_RATE:g}, not '{text}'"
        )
    return fps


def time_argument(text: str) -> float:
    """argparse type of a time in the project (`--time`): seconds, finite and 0 or more."""
    x_s = time_offset_argument(text)
    if x_s < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more seconds, not '{text}'")
    return x_s


def _round(values: np.ndarray) -> list[float]:
    return [round(float(v), 6) for v in values]


def pose_json(result: LoadResult, t: float, schedule: Schedule | None = None) -> Json:
    """The `studio pose --json` object: every joint of every character at time `t` (the
    HumanoidRoot in world coordinates, the others local to their parents), and every prop's
    world placement with the character holding it."""
    ev = evaluator_for(result, schedule)
    characters: Json = {}
    for cid in ev.plans:
        # Evaluator.pose puts the character's position, heading and turns on the root.
        pose = ev.pose(cid, t)
        axis_angle = quat.to_axis_angle(pose.rotations[0])
        joints: Json = {}
        for j, name in enumerate(pose.skeleton.names):
            joints[name] = {"rotation": _round(axis_angle[j])}
        joints[pose.skeleton.names[0]]["translation"] = _round(pose.root_translation[0])
        joints["face"] = ev.face(cid, t)
        characters[cid] = joints
    places = prop_places(ev, t)
    props: Json = {
        pid: {
            "translation": _round(place.transform.translation),
            "rotation": _round(quat.to_axis_angle(place.transform.rotation)),
            "held_by": place.held_by,
        }
        for pid, place in places.items()
    }
    return {"time": t, "characters": characters, "props": props}


def cmd_pose(args: argparse.Namespace) -> int:
    result, _, schedule = load_spoken(args.file)
    info = pose_json(result, float(args.time), schedule)
    if args.json:
        json.dump(info, sys.stdout, indent=1, allow_nan=False)
        sys.stdout.write("\n")
        return 0
    print(pose_text(info))
    return 0


def _vector_text(values: list[float]) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in values) + ")"


def pose_text(info: Json) -> str:
    """The plain `studio pose` rendering of `pose_json`'s object."""
    lines = [f"pose at {info['time']} s"]
    for cid, joints in info["characters"].items():
        root = joints["HumanoidRoot"]
        lines.append(f"  {cid}: HumanoidRoot at {_vector_text(root['translation'])} (world)")
        for name, value in joints.items():
            rot = value.get("rotation") if isinstance(value, dict) else None
            if rot is not None and abs(rot[3]) > 1e-3:
                lines.append(f"    {name:<22} {rot[3] * 180 / np.pi:7.1f} deg about {rot[:3]}")
        face = joints["face"]
        for group in ("viseme", "expression"):
            if face[group]:
                shown = ", ".join(f"{k} {v:.2f}" for k, v in face[group].items())
                lines.append(f"    {group}: {shown}")
    for pid, place in info["props"].items():
        holder = f", held by {place['held_by']}" if place["held_by"] else ""
        lines.append(f"  prop {pid}: at {_vector_text(place['translation'])}{holder}")
    return "\n".join(lines)


def _load_or_new(path: Path) -> tuple[LoadResult | None, Project]:
    if path.exists():
        result = eml.read(path)
        return result, result.project
    if not path.parent.is_dir():
        raise UsageError(f"cannot create {path}: the folder {path.parent} does not exist")
    return None, Project(title=path.stem)


def add_clip_commands(
    project: Project,
    result: LoadResult | None,
    character: str,
    animation: str,
    start_s: float | None,
    loops: int,
) -> tuple[Macro, str, str]:
    """The edit that adds `animation` for `character`: (macro, clip id, track id)."""
    library = result.library if result is not None else builtin_library()
    motion = library.get(animation)
    if motion is None:
        hint = library.closest(animation)
        also = f" (did you mean {', '.join(hint)}?)" if hint else ""
        raise UsageError(f"unknown animation '{animation}'{also}; see docs/motions.md")
    if loops < 1:
        raise UsageError(f"--loops must be 1 or more, not {loops}")
    char_id, commands = character_for(project, character)
    channel = channel_for(registration_row(motion, project.registration.get(animation)))
    track = track_id(TrackKind.BODY, char_id, channel)
    if start_s is None:
        start_s = _track_end(project, track)
    clip = Clip(
        project.new_clip_id(TrackKind.BODY),
        TimeExpr.at(start_s),
        AnimationContent(animation),
        motion.duration_s,
        loops,
    )
    commands.append(InsertClip(track, clip))
    return Macro(f"Add {animation} for {character}", commands), clip.id, track


def _track_end(project: Project, track: str) -> float:
    """Where a new clip goes when no start is given: after the track's last clip (doc time)."""
    try:
        clips = project.track(track).clips
    except KeyError:
        return 0.0
    schedule = resolve(project)
    ends = [schedule.clip_ranges[c.id].end_s for c in clips if c.id in schedule.clip_ranges]
    return schedule.to_document_time(max(ends)) if ends else 0.0


def cmd_add(args: argparse.Namespace) -> int:
    path = Path(args.file)
    result, project = _load_or_new(path)
    macro, clip_id, track = add_clip_commands(
        project, result, args.character, args.animation, args.start, args.loops
    )
    if not project.characters and not any(isinstance(c, AddCharacter) for c in macro.children):
        raise InputError.at(str(path), 1, 1, "no character to add the animation to")
    macro.do(project)
    with writing(path):
        eml.write(project, path)
    clip = project.clip(clip_id)
    print(
        f"{path}: added {args.animation} as {clip_id} on {track} at {clip.start}"
        f" ({format_number(clip.duration_s or 0)} s x {clip.loops})"
    )
    return 0


def cmd_import(args: argparse.Namespace) -> int:
    """Import every animation in MOTION into the project's library and place each as a clip."""
    from studio.pipeline.motion_import import import_motion_file
    from studio.pipeline.project_import import assets_dir, plan_import, write_files

    source = Path(args.motion)
    if not source.is_file():
        raise InputError.at(str(source), 1, 1, "no such file")
    out = Path(args.out)
    base = eml.read(args.into) if args.into else None
    project = base.project if base is not None else Project(title=out.stem)
    imported = import_motion_file(source)
    for w in imported.warnings:
        print(w.format(), file=sys.stderr)
    if not imported.motions:
        raise InputError.at(str(source), 1, 1, "no humanoid animation found in this file")
    known = set(builtin_library()) | {m.name for m in project.motions}
    plan = plan_import(imported, source, project, out, known, "Actor")
    with writing(assets_dir(out)):
        write_files(plan)
    plan.macro.do(project)
    with writing(out):
        eml.write(project, out)
    placed = "; ".join(plan.placed)
    print(f"{out}: imported {len(plan.placed)} animation(s) from {source.name}: {placed}")
    return 0


@dataclass(frozen=True)
class Spoken:
    """What `speak_into` did: the WAVs it wrote, and the edit that kept the relations."""

    written: list[Path]
    kept: RelationFix


def speak_into(
    project: Project,
    out: Path,
    speech: ProjectSpeech,
    schedule: Schedule,
    library: MotionLibrary | None = None,
) -> Spoken:
    """Keep every relation on the lines' real lengths, write each line's WAV beside `out`,
    point the clips at them and lip-sync every line (studio.speech.compose_speech, the path the
    window takes too). `schedule` is resolved with `speech`; `library` is the project's motions
    (default: the built-in ones). Relations that cannot be kept are added to
    `speech.warnings`, which the commands print."""
    from studio.speech.compose_speech import speak_in_place

    spoken = speak_in_place(project, speech, schedule, out, library)
    speech.warnings.extend(spoken.kept.problems)
    return Spoken(spoken.written, spoken.kept)


def cmd_speak(args: argparse.Namespace) -> int:
    """Synthesise every line, keep the relations, write the WAVs beside the project, lip-sync,
    save."""
    source = Path(args.file)
    out = Path(args.out) if args.out else source
    result, speech, schedule = load_spoken(args.file)
    project = result.project
    with writing(out):  # the WAVs go beside `out`
        spoken = speak_into(project, out, speech, schedule, result.library)
    with writing(out):
        eml.write(project, out)
    for w in speech.warnings:
        print(f"{source}: warning: {w}", file=sys.stderr)
    keys = sum(len(t.keys) for t in project.tracks if t.kind is TrackKind.VISEME)
    kept = f"; to keep the relations {spoken.kept.summary}" if spoken.kept.summary else ""
    print(
        f"{out}: spoke {len(speech.results)} line(s), wrote {len(spoken.written)} WAV file(s),"
        f" {keys} viseme keys{kept}"
    )
    return 0


def cmd_direct(args: argparse.Namespace) -> int:
    """Run the environment director: (re)write the camera, light and music tracks."""
    from studio.director.director import direct

    result, _, schedule = load_spoken(args.file)
    project = result.project
    macro = direct(project, schedule)
    macro.do(project)
    out = Path(args.out) if args.out else Path(args.file)
    with writing(out):
        eml.write(project, out)
    counts = {k: len(project.track(k.value).clips) for k in TrackKind if k.is_scene}
    print(
        f"{out}: directed {counts[TrackKind.CAMERA]} shots, {counts[TrackKind.LIGHT]} light cues,"
        f" {counts[TrackKind.MUSIC]} music clips"
    )
    return 0
