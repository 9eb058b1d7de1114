"""Text composed with its speech spoken: the one path `studio compose` and the window's composer
box take (lines timed as synthesised, relations kept on the real lengths, every line
lip-synced), and the lip-sync that `studio speak` and Speech ▸ Lip-sync share.

The composer sits above this layer, so its `compose` is passed in. Each plan is worked out on
a copy of the project and returned as one Macro: the window pushes it as one undo step, the
command line does it.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from studio.edit.base import Command, Macro
from studio.edit.keys import RemoveKey
from studio.engine.library import MotionLibrary
from studio.engine.relations_fix import RelationFix, enforce_relations
from studio.model.content import SpeechContent
from studio.model.markup import Markup
from studio.model.project import Character, Project, VisemeKey
from studio.model.schedule import Schedule, resolve
from studio.speech.project_speech import (
    ProjectSpeech,
    audio_commands,
    speak_project,
    timings_of,
    voice_of,
)
from studio.speech.synthesis import synthesize_markup

SpeechLength = Callable[[Markup, Character], float]


class Composition(Protocol):
    """What studio.composer's `compose` returns, as far as this module reads it."""

    @property
    def macro(self) -> Macro: ...
    @property
    def empty(self) -> bool: ...


class ComposeFn(Protocol):
    def __call__(
        self,
        text: str,
        project: Project,
        at_s: float | None = None,
        narrate: bool = False,
        *,
        speech_length: SpeechLength | None = None,
    ) -> Any: ...


def synthesised_length(markup: Markup, character: Character) -> float:
    """A line's real length, synthesised through the cache (so speaking it later reuses it)."""
    return synthesize_markup(markup, voice_of(character)).timing.duration_s


@dataclass
class SpokenEdit:
    """The edit that speaks a project's lines, with what it wrote and could not keep."""

    edit: Macro
    kept: RelationFix
    warnings: list[str] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)
    lines: int = 0


@dataclass
class SpokenComposition:
    composition: Any  # studio.composer's Composition: understood, problems, clips
    edit: Macro
    spoken: SpokenEdit | None = None

    @property
    def warnings(self) -> list[str]:
        return self.spoken.warnings if self.spoken is not None else []


def compose_spoken(
    text: str,
    project: Project,
    compose: ComposeFn,
    *,
    at_s: float | None = None,
    narrate: bool = False,
    speech: bool = True,
    library: MotionLibrary | None = None,
    audio_path: Path | None = None,
) -> SpokenComposition:
    """The edit that composes `text` into `project` from `at_s` (None: after its end) and,
    with `speech`, times every line as synthesised and lip-syncs it; `audio_path` is the
    project file beside which the lines' WAVs are written (None: none are). `project` is not
    changed."""
    work = copy.deepcopy(project)
    composition = compose(
        text,
        work,
        at_s=at_s,
        narrate=narrate,
        speech_length=synthesised_length if speech else None,
    )
    macro: Macro = composition.macro
    if composition.empty:
        return SpokenComposition(composition, Macro(macro.label, []))
    macro.do(work)
    if not speech:
        return SpokenComposition(composition, macro)
    spoken = _speak_steps(work, library, audio_path, None)
    return SpokenComposition(
        composition, Macro(macro.label, [macro, *spoken.edit.children]), spoken
    )


def lipsync_edit(
    project: Project,
    library: MotionLibrary | None = None,
    audio_path: Path | None = None,
    clip_ids: Collection[str] | None = None,
) -> SpokenEdit:
    """The edit that speaks every line (or those of `clip_ids`), keeps the relations on their
    real lengths and lip-syncs them; `project` is not changed."""
    return _speak_steps(copy.deepcopy(project), library, audio_path, clip_ids)


def speak_in_place(
    project: Project,
    speech: ProjectSpeech,
    schedule: Schedule,
    audio_path: Path | None,
    library: MotionLibrary | None = None,
) -> SpokenEdit:
    """`studio speak`: keep the relations, write the WAVs beside `audio_path`, lip-sync, all done
    on `project`, with `speech` and the `schedule` resolved with it."""
    return _spoken(project, speech, schedule, library, audio_path, None)


def _speak_steps(
    work: Project,
    library: MotionLibrary | None,
    audio_path: Path | None,
    clip_ids: Collection[str] | None,
) -> SpokenEdit:
    speech = speak_project(work)
    return _spoken(
        work, speech, resolve(work, timings_of(work, speech)), library, audio_path, clip_ids
    )


def _spoken(
    work: Project,
    speech: ProjectSpeech,
    schedule: Schedule,
    library: MotionLibrary | None,
    audio_path: Path | None,
    clip_ids: Collection[str] | None,
) -> SpokenEdit:
    """Each step is done on `work` as it is planned, as the next one is planned on its result;
    composing without speech laid lines out on estimated lengths, so the clips tied to them are
    moved and resized first (studio.engine.relations_fix)."""
    from studio.face.lipsync import lipsync_commands

    steps: list[Command] = []
    warnings = list(speech.warnings)
    kept = enforce_relations(work, schedule, library)
    warnings.extend(kept.problems)
    if kept.children:
        steps.append(_done(kept, work))
        steps += _clear_moved_lines(work, schedule, kept.moved)
        schedule = resolve(work, timings_of(work, speech))
    written: list[Path] = []
    if audio_path is not None:
        commands, written = audio_commands(work, speech, audio_path)
        steps.append(_done(Macro("Attach speech audio", commands), work))
    # Each lip-sync is planned on the project as the previous one left it: it removes keys by
    # index, and those shift as other lines' keys come and go.
    lines = 0
    for clip_id, synth in speech.results.items():
        span = schedule.clip_ranges.get(clip_id)
        if clip_ids is not None and clip_id not in clip_ids:
            continue
        if span is not None and synth.timing.phonemes:
            lines += 1
            until = _next_line_start(work, schedule, clip_id)
            sync = lipsync_commands(
                work,
                clip_id,
                synth.timing,
                span.start_s,
                origin_s=schedule.origin_s,
                clear_until_s=until,
            )
            steps.append(_done(sync, work))
    label = f"Lip-sync {lines} line{'s' if lines != 1 else ''}"
    return SpokenEdit(Macro(label, steps), kept, warnings, written, lines)


def _done(command: Command, project: Project) -> Command:
    command.do(project)
    return command


def _next_line_start(project: Project, schedule: Schedule, clip_id: str) -> float:
    """Where the speaker's next line starts (project seconds), or the end of time: the old
    keys of a line reach at most that far."""
    track, _ = project.find_clip(clip_id)
    start = schedule.clip_ranges[clip_id].start_s
    later = [
        r.start_s
        for c in track.clips
        if (r := schedule.clip_ranges.get(c.id)) is not None and r.start_s > start + 1e-9
    ]
    return min(later, default=float("inf"))


def _clear_moved_lines(project: Project, before: Schedule, moved: Sequence[str]) -> list[Command]:
    """Removes the viseme keys a moved line leaves where it was: the lip-sync that follows
    clears only the span each line has now (keys anchored to time ids stay, as there). Done
    line by line, as one line's removals shift the indices of the next one's keys."""
    from studio.face.lipsync import viseme_track_of

    removals: list[Command] = []
    for clip_id in moved:
        span = before.clip_ranges.get(clip_id)
        if span is None or not isinstance(project.clip(clip_id).content, SpeechContent):
            continue
        track, was = viseme_track_of(project, clip_id), span.shifted(before.origin_s)
        stale = [
            i
            for i, key in enumerate(track.keys)
            if isinstance(key, VisemeKey)
            and key.time.is_absolute
            and was.contains(key.time.offset_s)
        ]
        clear = Macro("Clear moved lip-sync", [RemoveKey(track.id, i) for i in reversed(stale)])
        removals.append(_done(clear, project))
    return removals
