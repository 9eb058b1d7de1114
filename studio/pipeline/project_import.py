"""Importing motion into a project, for `studio import` and File ▸ Import alike: the imported
motions named so that they clash with no other, the motion files to write beside the project
(`NAME.assets/`), and one Macro that lists them in the project and places each as a clip.
Nothing here changes the project or the disk; the caller writes the files, then does or pushes
the Macro (as it does the composer's)."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

from studio.core.atomic import atomic_write_bytes
from studio.core.errors import Problem
from studio.core.ids import next_id, slug, unique_id
from studio.core.time import TimeExpr
from studio.edit import AddCharacter, AddMotion, InsertClip, Macro
from studio.edit.base import Command
from studio.engine.motion import Motion
from studio.engine.motion_json import motion_to_json
from studio.engine.registration import channel_for, registration_row
from studio.model.content import ID_PREFIX, AnimationContent
from studio.model.kinds import TrackKind
from studio.model.project import Character, Clip, MotionRef, Project, track_id
from studio.model.schedule import Schedule, resolve
from studio.pipeline.motion_import import ImportResult


@dataclass(frozen=True)
class MotionImport:
    """What importing a motion file into a project does, before anything is done."""

    files: list[tuple[Path, bytes]]
    """Each motion file to write (`write_files`) before the macro is done."""
    motions: list[Motion]
    """The imported motions under their new names, for the library the project plays with."""
    macro: Macro
    """AddMotion for each, then the clips that place them (and a character, where needed)."""
    placed: list[str] = field(default_factory=list)
    """`NAME as CLIP on TRACK`, one per clip placed."""
    warnings: list[Problem] = field(default_factory=list)


def assets_dir(project_path: Path) -> Path:
    """The folder beside a project that holds its imported motions and audio (`NAME.assets`)."""
    return project_path.with_name(project_path.stem + ".assets")


def character_for(project: Project, name: str) -> tuple[str, list[Command]]:
    """The id of the character called `name` (by id or name), and the command that adds it
    where the project has none."""
    for c in project.characters:
        if name in (c.id, c.name):
            return c.id, []
    ident = unique_id(slug(name, "actor"), project.ids())
    return ident, [AddCharacter(Character(ident, name))]


def _track_end_s(project: Project, schedule: Schedule, track: str) -> float:
    """Where the track's last clip ends (project seconds; 0 for an empty or new track)."""
    try:
        clips = project.track(track).clips
    except KeyError:
        return 0.0
    ends = [schedule.clip_ranges[c.id].end_s for c in clips if c.id in schedule.clip_ranges]
    return max(ends, default=0.0)


def plan_import(
    imported: ImportResult,
    source: Path,
    project: Project,
    project_path: Path,
    known: set[str],
    character: str | None,
    start_s: float | None = None,
    schedule: Schedule | None = None,
) -> MotionImport:
    """The import of `imported` (read from `source`) into `project`, saved at `project_path`.

    `known` holds the names already taken (the library's and the project's). With a
    `character` (an id or a name; a new character where none has it) each motion becomes a clip
    on the body track its joints call for, the first at `start_s` (project seconds; None: after
    that track's last clip), each next one after the one before; with None, none is placed."""
    schedule = schedule or resolve(project)
    assets = assets_dir(project_path)
    taken, ids = set(known), project.ids()
    files: list[tuple[Path, bytes]] = []
    motions: list[Motion] = []
    commands: list[Command] = []
    for motion in imported.motions:
        name = unique_id(motion.name, taken)
        taken.add(name)
        renamed = dataclasses.replace(motion, name=name)
        files.append((assets / f"{name}.motion.json", _motion_file(renamed)))
        motions.append(renamed)
        commands.append(AddMotion(MotionRef(name, f"{assets.name}/{name}.motion.json")))
    placed: list[str] = []
    if character is not None and motions:
        char_id, cast = character_for(project, character)
        ids.add(char_id)
        clips, placed = _clips(project, schedule, motions, char_id, start_s, ids)
        commands += [*cast, *clips]
    macro = Macro(f"Import {source.name}", commands)
    return MotionImport(files, motions, macro, placed, list(imported.warnings))


def _clips(
    project: Project,
    schedule: Schedule,
    motions: list[Motion],
    char_id: str,
    start_s: float | None,
    ids: set[str],
) -> tuple[list[Command], list[str]]:
    """A clip per motion for `char_id`, one after another on each body track, with what each
    is (`NAME as CLIP on TRACK`); the ids they take are added to `ids`."""
    commands: list[Command] = []
    placed: list[str] = []
    ends: dict[str, float] = {}
    for motion in motions:
        channel = channel_for(registration_row(motion, project.registration.get(motion.name)))
        track = track_id(TrackKind.BODY, char_id, channel)
        at_s = ends.get(track, start_s)
        if at_s is None:
            at_s = _track_end_s(project, schedule, track)
        clip_id = next_id(ID_PREFIX[TrackKind.BODY], ids)
        ids.add(clip_id)
        start = TimeExpr.at(round(schedule.to_document_time(max(0.0, at_s)), 6))
        clip = Clip(clip_id, start, AnimationContent(motion.name), motion.duration_s)
        commands.append(InsertClip(track, clip))
        ends[track] = at_s + motion.duration_s
        placed.append(f"{motion.name} as {clip_id} on {track}")
    return commands, placed


def _motion_file(motion: Motion) -> bytes:
    return json.dumps(motion_to_json(motion), indent=1).encode()


def write_files(plan: MotionImport) -> None:
    """Write the plan's motion files, each all or nothing (OSError where one cannot be)."""
    for path, data in plan.files:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(path, data, keep_backup=False)
