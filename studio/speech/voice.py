"""A recorded take as a line on a character's speech lane: copy, align, lip-sync, one edit.

`voice_commands` is what both `studio voice` and a WAV dropped on a speech lane call: it reads
the take (any rate, mono or stereo, WAV/FLAC/OGG), writes it as NAME.assets/CLIP.wav (mono,
16 bit, at the studio's rate), aligns the transcript to it (or recognises it, with none), and
returns one Macro that adds the character if needed, the speech clip pointing at the WAV, the
alignment (studio.speech.recorded) and the viseme keys, made by the same co-articulation path
as a synthesised line's (studio.face.lipsync). A take that cannot be aligned still becomes a
line: its words spread over its voiced part, with a warning saying so.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from studio.core.errors import UsageError
from studio.core.time import TimeExpr
from studio.edit.base import Macro
from studio.edit.cast import character_named
from studio.edit.clips import InsertClip
from studio.edit.structure import SetMeta
from studio.model.content import SpeechContent
from studio.model.kinds import TrackKind
from studio.model.markup import Markup, layout
from studio.model.project import Clip, Project, track_id
from studio.model.schedule import resolve
from studio.speech.alignment import (
    Alignment,
    AlignmentFailed,
    align_take,
    even_spread,
    recognise_take,
    voiced_span,
)
from studio.speech.audio_io import (
    ALIGN_RATE_HZ,
    STUDIO_RATE_HZ,
    Samples,
    read_audio,
    resample,
    to_int16,
)
from studio.speech.project_speech import assets_folder, recorded_results
from studio.speech.recorded import RecordedLine, meta_key, recorded_timing, to_meta
from studio.speech.synthesis import write_wav


@dataclass(frozen=True)
class VoiceLine:
    """What `voice_commands` made: the edit, the new clip, the WAV written, how it aligned."""

    macro: Macro
    clip_id: str
    wav: Path
    alignment: Alignment
    text: str
    warnings: tuple[str, ...]


def align_recording(samples: Samples, text: str | None) -> tuple[Alignment, str, list[str]]:
    """The alignment of 16 kHz `samples` to `text` (recognised when None), the text it is for,
    and warnings; the even-spread estimate where alignment fails."""
    if text is None or not text.strip():
        found = recognise_take(samples)
        said = " ".join(w.text for w in found.words)
        if not said:
            raise UsageError("no words were recognised in the take; give its text with --text")
        return found, said, ["no transcript: the words were recognised (check them)"]
    words = [w.text for w in layout(Markup.plain(text)).words]
    try:
        return align_take(samples, words), text, []
    except AlignmentFailed as e:
        guess = even_spread(words, samples.size / ALIGN_RATE_HZ, voiced_span(samples))
        note = (
            f"the take could not be aligned to its text ({e}); its words are spread evenly over"
            " the voiced part: drag them where they are heard"
        )
        return guess, text, [note]


def _lane_end_s(project: Project, speech_track: str) -> float:
    """Where the lane's last line ends (project seconds), 0 for an empty or new lane."""
    recorded, _ = recorded_results(project)
    schedule = resolve(project, {cid: r.timing for cid, r in recorded.items()})
    try:
        clips = project.track(speech_track).clips
    except KeyError:
        return 0.0
    ends = [r.end_s for c in clips if (r := schedule.clip_ranges.get(c.id)) is not None]
    return max(ends, default=0.0)


def voice_commands(
    project: Project,
    project_path: Path,
    character: str,
    take: Path,
    text: str | None = None,
    at_s: float | None = None,
) -> VoiceLine:
    """The edit that puts `take` on `character`'s speech lane at `at_s` (default: after the
    lane's last line). The WAV is written at once; nothing else changes until the Macro is
    done."""
    from studio.face.lipsync import lipsync_commands

    samples, rate = read_audio(take)
    char_id, commands = character_named(project, character)
    lane = track_id(TrackKind.SPEECH, char_id, None)
    start_s = _lane_end_s(project, lane) if at_s is None else at_s
    clip_id = project.new_clip_id(TrackKind.SPEECH)
    folder = assets_folder(project_path)
    folder.mkdir(parents=True, exist_ok=True)
    wav = folder / f"{clip_id}.wav"
    write_wav(wav, to_int16(resample(samples, rate, STUDIO_RATE_HZ)), STUDIO_RATE_HZ)
    found, said, warnings = align_recording(resample(samples, rate, ALIGN_RATE_HZ), text)
    content = SpeechContent(Markup.plain(said), f"{folder.name}/{wav.name}")
    line = RecordedLine(said, found.words, found.phonemes, found.duration_s, found.method)
    commands += [
        InsertClip(lane, Clip(clip_id, TimeExpr.at(start_s), content)),
        SetMeta(meta_key(clip_id), to_meta(line), "Recorded take"),
    ]
    placed = Macro("Add recorded line", commands)
    placed.do(project)  # the lip-sync is planned on the project with the line in it
    try:
        timing, notes = recorded_timing(project, project.clip(clip_id)) or (None, [])
        assert timing is not None
        schedule = resolve(project, {clip_id: timing})
        lipsync = lipsync_commands(
            project,
            clip_id,
            timing,
            schedule.clip_ranges[clip_id].start_s,
            origin_s=schedule.origin_s,
        )
    finally:
        placed.undo(project)
    macro = Macro(f"Recorded line for {character}", [placed, lipsync])
    return VoiceLine(macro, clip_id, wav, found, said, (*warnings, *notes))
