"""The edits that gestures on the timeline's lanes make — drag keys, trim, move, drop
animations and music, paste — as commands, pure Python: the view pushes what these return
(studio.timeline.lanes lays the lanes out)."""

from __future__ import annotations

import dataclasses

from studio.core.ids import next_id
from studio.core.time import TimeExpr
from studio.director.music import MusicPiece
from studio.edit import Command, InsertClip, Macro, MoveKey, ResizeClip, SetClipField, SetKey
from studio.engine.library import MotionLibrary
from studio.engine.registration import (
    channel_for,
    registration_row,
)
from studio.engine.temporal import solve_move
from studio.model.content import ID_PREFIX, AnimationContent, MusicContent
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


def trim_command(
    project: Project, clip_id: str, part: str, delta_s: float, loops_mode: bool
) -> tuple[Command | None, str]:
    """Dragging an edge by `delta_s`: trim one pass (ResizeClip), or with `loops_mode` (or a
    clip that already loops) dragging the end changes the loop count."""
    clip = project.clip(clip_id)
    if clip.duration_s is None:
        return None, f"{clip.name} lasts as long as its words; it cannot be trimmed"
    if part == "end" and (loops_mode or clip.loops > 1):
        loops = max(1, round((clip.duration_s * clip.loops + delta_s) / clip.duration_s))
        if loops == clip.loops:
            return None, ""
        return SetClipField(clip_id, "loops", loops), f"{clip.name} now loops {loops} times"
    sign = 1.0 if part == "end" else -1.0
    per_pass = clip.duration_s + sign * delta_s / clip.loops
    if per_pass <= 1e-3:
        return None, f"{clip.name} cannot be shorter than a millisecond"
    return ResizeClip(clip_id, round(per_pass, 6), keep_end=part == "start"), ""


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
