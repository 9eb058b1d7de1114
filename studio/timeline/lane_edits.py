"""The edits that gestures on the timeline's lanes make — drag keys, trim, move, drop
animations and music, paste — as commands, pure Python: the view pushes what these return
(studio.timeline.lanes lays the lanes out)."""

from __future__ import annotations

import dataclasses
import math

from studio.core.ids import next_id
from studio.core.time import TimeExpr
from studio.director.music import MusicPiece
from studio.edit import Command, InsertClip, Macro, MoveKey, ResizeClip, SetKey
from studio.edit.clips import CONTENT_RANGES, MAX_LOOPS, TrimClip
from studio.engine.library import MotionLibrary
from studio.engine.registration import (
    channel_for,
    registration_row,
)
from studio.engine.temporal import solve_move
from studio.model.content import ID_PREFIX, AnimationContent, GestureContent, MusicContent
from studio.model.kinds import TrackKind
from studio.model.project import (
    Clip,
    EmotionKey,
    Project,
    track_id,
)
from studio.model.schedule import Schedule
from studio.timeline.lanes import DEFAULT_MUSIC_S, MUSIC_FADE_S, Lane, character_name


def key_drag_command(
    project: Project, track_id: str, index: int, delta_s: float, weight: float | None
) -> Command | None:
    """Dragging key `index` of `track_id` by `delta_s` seconds and (unless None) to `weight`:
    MoveKey, a SetKey of the key with the new weight (an emotion key's intensity), both in one
    Macro, or None when neither changed."""
    key = project.track(track_id).keys[index]
    commands: list[Command] = []
    if weight is not None:
        weight = round(min(1.0, max(0.0, weight)), 3)
        if isinstance(key, EmotionKey):
            if abs(weight - key.intensity) > 1e-9:
                commands.append(SetKey(track_id, dataclasses.replace(key, intensity=weight)))
        elif abs(weight - key.weight) > 1e-9:
            commands.append(SetKey(track_id, dataclasses.replace(key, weight=weight)))
    delta_s = round(delta_s, 6)
    if abs(delta_s) > 1e-9:
        # After the SetKey (which replaces the key in place, at the same index).
        commands.append(MoveKey(track_id, index, delta_s))
    if not commands:
        return None
    if len(commands) == 1:
        return commands[0]
    return Macro(f"Move key {index} of {track_id}", commands)


MAX_SPEED = CONTENT_RANGES[(AnimationContent, "speed")][1]
MIN_CLIP_S = 1e-3
"""The shortest a trim or a pace drag leaves a clip."""


def _has_in_point(clip: Clip) -> bool:
    """Whether a start trim cuts into the clip's content (what the engine plays) or only
    starts it later (a shot, a light cue, music: static, or played by others)."""
    return isinstance(clip.content, AnimationContent | GestureContent)


def trim_command(
    project: Project,
    clip_id: str,
    part: str,
    delta_s: float,
    loops_mode: bool,
    pace: bool = False,
) -> tuple[Command | None, str]:
    """Dragging edge `part` ("start" or "end") by `delta_s`, as video and animation editors
    trim: the end cuts or extends the last pass (with `loops_mode`, or on a clip that loops, it
    snaps to whole passes); the start cuts into the clip (its in-point moves, the passes after
    it stay where they were) and back out to its first frame, no further; with `pace` the
    content is played faster or slower to fill the new length. The command (None: refused)
    and what to tell the user (why, when refused)."""
    clip = project.clip(clip_id)
    if clip.duration_s is None:
        return None, f"{clip.name} lasts as long as its words; it cannot be trimmed"
    if pace:
        return _pace_command(clip, clip.duration_s, part, delta_s)
    if part == "end":
        return _trim_end(clip, clip.duration_s, delta_s, loops_mode)
    return _trim_start(clip, clip.duration_s, delta_s)


def _trim_end(
    clip: Clip, pass_s: float, delta_s: float, loops_mode: bool
) -> tuple[Command | None, str]:
    length_s = pass_s * clip.loops - clip.offset_s
    if loops_mode or clip.loops > 1:
        loops = max(1, min(MAX_LOOPS, round((length_s + delta_s + clip.offset_s) / pass_s)))
        if loops == clip.loops:
            return None, (
                f"{clip.name} keeps its {clip.loops} passes: a loop's end snaps to whole passes"
                f" (drag it past half a pass, {pass_s / 2:.2f} s, to drop or add one)"
            )
        command = TrimClip(clip.id, 0.0, pass_s, loops, clip.offset_s)
        return command, f"{clip.name} now loops {loops} times"
    if length_s + delta_s < MIN_CLIP_S:
        return None, f"{clip.name} cannot be shorter than a millisecond"
    return TrimClip(
        clip.id, 0.0, round(length_s + delta_s + clip.offset_s, 6), 1, clip.offset_s
    ), ""


def _trim_start(clip: Clip, pass_s: float, delta_s: float) -> tuple[Command | None, str]:
    length_s = pass_s * clip.loops - clip.offset_s
    if length_s - delta_s < MIN_CLIP_S:
        return None, f"{clip.name} cannot be shorter than a millisecond"
    if not _has_in_point(clip):
        # Nothing to cut into: the clip starts later, each pass as much shorter.
        per_pass = round(pass_s - delta_s / clip.loops, 6)
        return ResizeClip(clip.id, per_pass, keep_end=True), ""
    offset_s, note = clip.offset_s + delta_s, ""
    if offset_s < 0.0:
        if clip.offset_s <= 0.0:
            more = "drag its end" if clip.loops > 1 else "Shift+drag its end"
            return None, (
                f"{clip.name} already starts at its first frame: its start cannot go earlier"
                f" ({more} to add passes, or Alt+drag to slow it down)"
            )
        delta_s, offset_s = -clip.offset_s, 0.0
        note = f"{clip.name} starts at its first frame: it cannot start earlier"
    dropped = math.floor(offset_s / pass_s + 1e-9)  # whole passes cut from the front
    offset_s = max(0.0, round(offset_s - dropped * pass_s, 6))
    command = TrimClip(clip.id, round(delta_s, 6), pass_s, clip.loops - dropped, offset_s)
    if not note and offset_s > 0.0:
        speed = clip.content.speed if isinstance(clip.content, AnimationContent) else 1.0
        note = f"{clip.name} now starts {offset_s * speed:.2f} s into its motion"
    return command, note


def _pace_command(
    clip: Clip, pass_s: float, part: str, delta_s: float
) -> tuple[Command | None, str]:
    """Alt+drag on an edge: the clip keeps what it plays and plays it faster or slower, the
    other edge staying where it is."""
    content = clip.content
    if not isinstance(content, AnimationContent):
        return None, f"{clip.name} has no pace to change: only a body animation's can be"
    length_s = pass_s * clip.loops - clip.offset_s
    new_s = length_s + delta_s if part == "end" else length_s - delta_s
    if new_s < MIN_CLIP_S:
        return None, f"{clip.name} cannot be shorter than a millisecond"
    scale = new_s / length_s
    speed = round(content.speed / scale, 6)
    if not 0.0 < speed <= MAX_SPEED:
        return None, f"{clip.name} cannot play more than {MAX_SPEED:g} times its natural pace"
    command = TrimClip(
        clip.id,
        0.0 if part == "end" else round(delta_s, 6),
        round(pass_s * scale, 6),
        clip.loops,
        round(clip.offset_s * scale, 6),
        speed,
    )
    return command, f"{clip.name} now plays at {speed * 100:.0f}% of its natural pace"


def pass_boundaries(
    project: Project, schedule: Schedule, clip_id: str, part: str, beyond: int = 0
) -> list[float]:
    """Where a clip's passes begin and end (project seconds), for a drag of edge `part`: for
    the end, every boundary after the first pass and `beyond` more past the clip's end; for the
    start, its first frame (when trimmed) and the boundaries inside it."""
    clip, span = project.clip(clip_id), schedule.clip_ranges.get(clip_id)
    if clip.duration_s is None or span is None:
        return []
    origin_s = span.start_s - clip.offset_s
    if part == "end":
        steps = range(1, clip.loops + beyond + 1)
    elif _has_in_point(clip):
        steps = range(0 if clip.offset_s > 0 else 1, clip.loops)
    else:
        return []
    return [origin_s + k * clip.duration_s for k in steps]


def move_command(
    project: Project, clip_ids: list[str], delta_s: float
) -> tuple[Command | None, list[str]]:
    """solve_move for each dragged clip (so related clips follow), as one command; each plan is
    tried on the project and taken back, so the next one sees where the last put things."""
    done: list[Command] = []
    moved: set[str] = set()
    problems: list[str] = []
    try:
        for cid in clip_ids:
            if cid in moved:
                continue
            edit = solve_move(project, cid, delta_s)
            problems += edit.problems
            moved |= edit.command.do(project).ids
            done.append(edit.command)
    except (ValueError, KeyError) as e:
        return None, [f"cannot move: {e}"]
    finally:
        for command in reversed(done):
            command.undo(project)
    if len(done) == 1:
        return done[0], problems
    return Macro(f"Move {len(clip_ids)} clips", done), problems


def drop_command(
    project: Project,
    schedule: Schedule,
    library: MotionLibrary,
    lane: Lane | None,
    name: str,
    time_s: float,
) -> tuple[InsertClip | None, str]:
    """Library animation `name` dropped on `lane` at `time_s` (project seconds): a clip for the
    lane's character on the body channel its joints call for, or None and why not."""
    motion = library.get(name)
    if motion is None:
        return None, f"There is no animation '{name}' in the library"
    if lane is None:
        return None, "Drop the animation on a lane"
    if lane.character_id is None or lane.kind not in (None, TrackKind.BODY):
        where = lane.label.strip()
        return (
            None,
            f"{name} is a body animation: drop it on a character's body lane, not on {where}",
        )
    channel = channel_for(registration_row(motion, project.registration.get(name)))
    track = track_id(TrackKind.BODY, lane.character_id, channel)
    start = TimeExpr.at(round(schedule.to_document_time(max(0.0, time_s)), 6))
    clip = Clip(
        project.new_clip_id(TrackKind.BODY), start, AnimationContent(name), motion.duration_s
    )
    who = character_name(project, lane.character_id)
    return InsertClip(track, clip), f"Added {name} for {who} on {channel.value} at {time_s:.2f} s"


def drop_music_command(
    project: Project, schedule: Schedule, lane: Lane | None, piece: MusicPiece, time_s: float
) -> tuple[InsertClip | None, str]:
    """Music `piece` dropped on `lane` at `time_s` (project seconds): a clip on the music track
    as long as the piece, or None and why not."""
    if lane is None or lane.kind is not TrackKind.MUSIC:
        where = f", not on {lane.label.strip()}" if lane is not None else ""
        return None, f"{piece.name} is music: drop it on the music lane{where}"
    start = TimeExpr.at(round(schedule.to_document_time(max(0.0, time_s)), 6))
    content = MusicContent(piece.name, piece.valence, piece.tempo_bpm, MUSIC_FADE_S)
    length = piece.duration_s if piece.duration_s else DEFAULT_MUSIC_S
    clip = Clip(project.new_clip_id(TrackKind.MUSIC), start, content, length)
    return (
        InsertClip(track_id(TrackKind.MUSIC, None, None), clip),
        f"Added the music {piece.name} at {time_s:.2f} s (Direct chooses the music again)",
    )


def paste_command(
    project: Project, schedule: Schedule, clips: list[tuple[str, Clip]], at_s: float
) -> Command | None:
    """Copies of `clips` (track id, clip) with new ids, the first at `at_s`."""
    starts = {
        c.id: schedule.clip_ranges[c.id].start_s for _, c in clips if c.id in schedule.clip_ranges
    }
    if not starts:
        return None
    first = min(starts.values())
    taken = set(project.ids())
    commands: list[Command] = []
    for tid, clip in clips:
        new_id = next_id(ID_PREFIX.get(project.track(tid).kind, "c"), taken)
        taken.add(new_id)
        t = at_s + starts.get(clip.id, first) - first
        start = TimeExpr.at(round(schedule.to_document_time(t), 6))
        commands.append(
            InsertClip(tid, dataclasses.replace(clip, id=new_id, start=start, time_id=None))
        )
    return Macro(f"Paste {len(commands)} clip(s)", commands)
