"""Lip-sync as one undoable edit: a line's phonemes -> viseme keys on its speaker's viseme track.

The keys are ordinary keys (the user may move, change or delete them afterwards). Lip-syncing a
line again replaces what was there: every key on the track whose time lies inside the line's
span is removed first (RemoveKey, highest index first), then the new keys are set (SetKey), all
in one Macro, so one undo takes a lip-sync away. Keys whose time refers to a time id are the
user's own anchoring and are left alone.
"""

from __future__ import annotations

from studio.core.time import TimeRange
from studio.edit.base import Command, Macro
from studio.edit.keys import RemoveKey, SetKey
from studio.face.coarticulation import DEFAULT_MODEL, CoarticulationModel
from studio.face.visemes import VisemeTable, viseme_table
from studio.model.content import SpeechContent
from studio.model.kinds import TrackKind, VisemeSet
from studio.model.project import Project, Track, VisemeKey, track_id
from studio.model.speech_timing import SpeechTiming


def speech_span(timing: SpeechTiming, start_s: float) -> TimeRange:
    """Where the line sits: from `start_s` for its duration (or to its last phoneme's end)."""
    ends = [p.end_s for p in timing.phonemes] + [w.end_s for w in timing.words]
    return TimeRange(start_s, max(timing.duration_s, *ends, 0.0))


def viseme_track_of(project: Project, speech_clip_id: str) -> Track:
    """The viseme track of the character who speaks clip `speech_clip_id`."""
    track, index = project.find_clip(speech_clip_id)
    if track.kind is not TrackKind.SPEECH or not isinstance(
        track.clips[index].content, SpeechContent
    ):
        raise ValueError(f"clip {speech_clip_id} is not a line of speech")
    return project.track(track_id(TrackKind.VISEME, track.character_id, None))


def _table_for(project: Project, viseme_set: VisemeSet | str | None) -> VisemeTable:
    table = viseme_table(project.settings.viseme_set if viseme_set is None else viseme_set)
    allowed = set(project.settings.viseme_set.visemes)
    if not set(table.visemes) - {"rest"} <= allowed:
        raise ValueError(
            f"the project uses the {project.settings.viseme_set.value} viseme set, "
            f"which has no room for the {table.name} set's visemes; change the setting first"
        )
    return table


def lipsync_commands(
    project: Project,
    speech_clip_id: str,
    timing: SpeechTiming,
    schedule_start_s: float,
    viseme_set: VisemeSet | str | None = None,
    model: CoarticulationModel = DEFAULT_MODEL,
    origin_s: float = 0.0,
    clear_until_s: float | None = None,
) -> Macro:
    """The edit that lip-syncs clip `speech_clip_id`, spoken with `timing` from
    `schedule_start_s` (project seconds, as the schedule's `clip_ranges` gives them).

    `origin_s` is the schedule's origin: keys are written in document time, which is project
    time plus the origin (0 unless something starts before 0). `viseme_set` defaults to the
    project's; it must fit the project's set, since the track only takes those visemes.
    The line's old keys go first: those within its span, or up to `clear_until_s` (project
    seconds; the start of the speaker's next line) when given, so a line spoken shorter than
    before leaves none of its old mouth shapes behind. Nothing changes until the returned
    Macro is done.
    """
    track = viseme_track_of(project, speech_clip_id)
    table = _table_for(project, viseme_set)
    start_doc_s = schedule_start_s + origin_s
    span = speech_span(timing, start_doc_s)
    if clear_until_s is not None and clear_until_s + origin_s > span.end_s:
        span = TimeRange(span.start_s, clear_until_s + origin_s - span.start_s)
    stale = [
        i
        for i, key in enumerate(track.keys)
        if isinstance(key, VisemeKey) and key.time.is_absolute and span.contains(key.time.offset_s)
    ]
    children: list[Command] = [RemoveKey(track.id, i) for i in reversed(stale)]
    new_keys = model.keys(timing, table, start_doc_s)
    children += [SetKey(track.id, key) for key in new_keys]
    return Macro(f"Lip-sync {speech_clip_id}", children)
