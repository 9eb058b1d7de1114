"""Speaking a whole project: each speech clip with its character's voice, through the cache.

`speak_project` synthesises every speech clip (unchanged lines come from the cache), or with
`cached_only` lists the lines the engine would have to speak, for `speak_lines` to speak on a
worker thread;
`timings_of` gives the SpeechTimings the schedule resolves word markers with; `audio_commands`
writes each clip's WAV into the project's assets folder and returns the edits that point the
clips at them. Recorded lines (studio.speech.recorded) are never synthesised: their results
carry the take's alignment and no samples, so their own WAV stays as it is.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np
import numpy.typing as npt

from studio.core.atomic import atomic_write_bytes
from studio.edit.base import Command
from studio.edit.clips import SetContentField
from studio.model.content import SpeechContent
from studio.model.markup import Markup, layout
from studio.model.project import Character, Project
from studio.model.speech_timing import SpeechTiming
from studio.speech.recorded import recorded_timing
from studio.speech.synthesis import (
    SpeechCache,
    SynthResult,
    VoiceSettings,
    cached_markup,
    synthesize_markup,
    write_wav,
)

_NO_SAMPLES: npt.NDArray[np.int16] = np.zeros(0, dtype=np.int16)


def voice_of(character: Character) -> VoiceSettings:
    return VoiceSettings(character.voice, int(character.rate_wpm), int(character.pitch))


@dataclass
class ProjectSpeech:
    results: dict[str, SynthResult] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    pending: dict[str, SpeechLine] = field(default_factory=dict)
    """Lines not spoken yet (`speak_project(..., cached_only=True)`), by clip id."""

    def timings(self) -> dict[str, SpeechTiming]:
        return {cid: r.timing for cid, r in self.results.items()}


@dataclass(frozen=True)
class SpeechLine:
    """One speech clip's words and voice: all a worker thread needs to speak it."""

    markup: Markup
    settings: VoiceSettings

    @property
    def characters(self) -> int:
        return len(layout(self.markup).text)


def speech_lines(project: Project) -> dict[str, SpeechLine]:
    """Every synthesised speech clip's line, by clip id, in cast and track order (recorded
    lines, studio.speech.recorded, are not for the synthesiser)."""
    lines = {}
    for character in project.characters:
        settings = voice_of(character)
        for track in project.tracks_of(character.id):
            for clip in track.clips:
                if (
                    isinstance(clip.content, SpeechContent)
                    and recorded_timing(project, clip) is None
                ):
                    lines[clip.id] = SpeechLine(clip.content.markup, settings)
    return lines


def recorded_results(project: Project) -> tuple[dict[str, SynthResult], list[str]]:
    """The recorded lines' timings as results with no samples (their WAV is the take, which
    `audio_commands` leaves alone), by clip id, and warnings about them."""
    results: dict[str, SynthResult] = {}
    warnings: list[str] = []
    for _, clip in project.clips():
        found = recorded_timing(project, clip)
        if found is not None:
            timing, notes = found
            results[clip.id] = SynthResult(timing, _NO_SAMPLES, 0, ())
            warnings.extend(notes)
    return results, warnings


def speak_project(
    project: Project, cache: SpeechCache | None = None, cached_only: bool = False
) -> ProjectSpeech:
    """Synthesise every speech clip of `project` (from the cache where the line is unchanged).

    With `cached_only`, lines that would need the engine are not spoken but listed in
    `pending` (speak them with `speak_lines`, elsewhere, then ask again)."""
    out = ProjectSpeech()
    recorded, out.warnings = recorded_results(project)
    store: SpeechCache | Literal["default"] = cache or "default"
    for clip_id, line in speech_lines(project).items():
        if cached_only:
            result = cached_markup(line.markup, line.settings, cache=store)
            if result is None:
                out.pending[clip_id] = line
                continue
        else:
            result = synthesize_markup(line.markup, line.settings, cache=store)
        out.results[clip_id] = result
        out.warnings.extend(f"{clip_id}: {w}" for w in result.warnings)
    # In clip order, as before: the exports and lip-sync walk `results` in order.
    if recorded:
        merged = {**out.results, **recorded}
        order = [clip.id for _, clip in project.clips()]
        out.results = {cid: merged[cid] for cid in order if cid in merged}
    out.warnings = list(dict.fromkeys(out.warnings))
    return out


def speak_lines(
    lines: Mapping[str, SpeechLine],
    cache: SpeechCache | None = None,
    cancelled: Callable[[], bool] = lambda: False,
) -> int:
    """Speak `lines` into the cache (safe on a worker thread); how many were spoken before
    `cancelled()` turned true."""
    done = 0
    for line in lines.values():
        if cancelled():
            break
        synthesize_markup(line.markup, line.settings, cache=cache or "default")
        done += 1
    return done


def timings_of(project: Project, speech: ProjectSpeech) -> dict[str, SpeechTiming]:
    """The timings by clip id, each naming the audio file its clip points at."""
    found = {}
    for _, clip in project.clips():
        result = speech.results.get(clip.id)
        if result is not None and isinstance(clip.content, SpeechContent):
            found[clip.id] = replace(result.timing, audio=clip.content.audio)
    return found


def assets_folder(project_path: Path) -> Path:
    return project_path.with_name(project_path.stem + ".assets")


def audio_commands(
    project: Project, speech: ProjectSpeech, project_path: Path
) -> tuple[list[Command], list[Path]]:
    """Write each clip's WAV into NAME.assets/ and the edits that set the clips' `audio`."""
    folder = assets_folder(project_path)
    commands: list[Command] = []
    written: list[Path] = []
    for _, clip in project.clips():
        result = speech.results.get(clip.id)
        if result is None or result.sample_rate == 0 or not len(result.samples):
            continue
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / f"{clip.id}.wav"
        write_wav(path, result.samples, result.sample_rate)
        written.append(path)
        relative = f"{folder.name}/{path.name}"
        assert isinstance(clip.content, SpeechContent)
        if clip.content.audio != relative:
            commands.append(SetContentField(clip.id, "audio", relative))
    return commands, written


def write_timing_sidecar(path: Path, timings: Mapping[str, SpeechTiming]) -> None:
    """The timings as JSON beside the audio, for tools that read them (Papagayo-style)."""
    import json

    data = {
        cid: {
            "words": [[w.text, w.start_s, w.end_s] for w in t.words],
            "phonemes": [[p.text, p.start_s, p.end_s] for p in t.phonemes],
            "marks": dict(t.marks),
            "duration_s": t.duration_s,
            "source": t.source,
        }
        for cid, t in timings.items()
    }
    atomic_write_bytes(path, json.dumps(data, indent=1).encode(), keep_backup=False)
