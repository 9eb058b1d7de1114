"""The peers' lip-sync files on a character's lanes, and Rhubarb files from the studio's lines.

`import_lipsync` reads a .pgo, Rhubarb .tsv/.json/.xml or MOHO .dat file: its mouth cues become
a phoneme timing (studio.formats.lipsync.mouths) and viseme keys through the same
co-articulation model as speech (in the project's viseme set). A Papagayo project also has
words, so it becomes a speech line, kept as a recorded line (studio.speech.recorded) with its
sound file when that is beside it; the others fill the viseme lane only. `rhubarb_export`
writes a speaker's lines as Rhubarb TSV or JSON, next to the MOHO .dat export.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from studio.core.errors import InputError
from studio.core.time import TimeExpr, TimeRange
from studio.edit.base import Command, Macro
from studio.edit.cast import character_named
from studio.edit.clips import InsertClip
from studio.edit.keys import RemoveKey, SetKey
from studio.edit.structure import SetMeta
from studio.face.coarticulation import DEFAULT_MODEL
from studio.face.visemes import viseme_table
from studio.formats.lipsync import moho, papagayo, rhubarb
from studio.formats.lipsync.mouths import Cue, rhubarb_cues, timing_of
from studio.model.content import SpeechContent
from studio.model.kinds import TrackKind
from studio.model.markup import Markup
from studio.model.project import Clip, Project, VisemeKey, track_id
from studio.model.schedule import Schedule
from studio.model.speech_timing import SpeechTiming
from studio.speech.project_speech import ProjectSpeech
from studio.speech.recorded import RecordedLine, meta_key, to_meta


@dataclass(frozen=True)
class Placed:
    macro: Macro
    cues: int
    warnings: tuple[str, ...]


def viseme_commands(
    project: Project, lane: str, timing: SpeechTiming, start_s: float
) -> list[Command]:
    """Replace the keys of viseme track `lane` within the timing's span by the co-articulated
    keys of its phonemes (document seconds from `start_s`)."""
    table = viseme_table(project.settings.viseme_set)
    span = TimeRange(start_s, timing.duration_s)
    try:
        keys = project.track(lane).keys
    except KeyError:
        keys = []  # the character is being added with this edit
    stale = [
        i
        for i, k in enumerate(keys)
        if isinstance(k, VisemeKey) and k.time.is_absolute and span.contains(k.time.offset_s)
    ]
    out: list[Command] = [RemoveKey(lane, i) for i in reversed(stale)]
    return out + [SetKey(lane, k) for k in DEFAULT_MODEL.keys(timing, table, start_s)]


def read_cues(path: Path, fps: float = 24.0) -> tuple[list[Cue], papagayo.PapagayoProject | None]:
    """The cues of any of the peers' files (and the Papagayo project, for a .pgo)."""
    if not path.is_file():
        raise InputError.at(str(path), 1, 1, "no such file")
    suffix = path.suffix.lower()
    if suffix == ".pgo":
        project = papagayo.read(path)
        if not project.voices:
            raise InputError.at(str(path), 1, 1, "the Papagayo project has no voice")
        return project.cues(0), project
    if suffix == ".dat":
        return moho.read(path, fps), None
    return rhubarb.read(path), None


def import_lipsync(
    project: Project, path: Path, character: str, at_s: float | None = None, fps: float = 24.0
) -> Placed:
    """The edit that puts the lip-sync file `path` on `character`'s lanes from `at_s` (0)."""
    cues, pgo = read_cues(path, fps)
    start_s = at_s or 0.0
    char_id, commands = character_named(project, character)
    words = tuple(pgo.voices[0].words) if pgo is not None else ()
    timing, warnings = timing_of(cues, words, f"imported {path.suffix.lstrip('.')}")
    if pgo is not None:
        commands += _papagayo_line(project, path, pgo, char_id, timing, start_s)
    lane = track_id(TrackKind.VISEME, char_id, None)
    commands += viseme_commands(project, lane, timing, start_s)
    return Placed(Macro(f"Import lip-sync {path.name}", commands), len(cues), tuple(warnings))


def _papagayo_line(
    project: Project,
    path: Path,
    pgo: papagayo.PapagayoProject,
    char_id: str,
    timing: SpeechTiming,
    start_s: float,
) -> list[Command]:
    sound = (path.parent / pgo.sound) if pgo.sound else None
    audio = str(sound) if sound is not None and sound.is_file() else None
    text = pgo.voices[0].text or " ".join(w.text for w in timing.words)
    clip_id = project.new_clip_id(TrackKind.SPEECH)
    line = RecordedLine(text, timing.words, timing.phonemes, timing.duration_s, "papagayo", "pgo")
    lane = track_id(TrackKind.SPEECH, char_id, None)
    clip = Clip(clip_id, TimeExpr.at(start_s), SpeechContent(Markup.plain(text), audio))
    return [InsertClip(lane, clip), SetMeta(meta_key(clip_id), to_meta(line), "Papagayo line")]


def rhubarb_export(
    project: Project,
    speech: ProjectSpeech,
    schedule: Schedule,
    character: str | None = None,
    as_json: bool = False,
) -> bytes:
    """One speaker's lines (the first speaker's by default) as Rhubarb TSV, or JSON."""
    from studio.model.speech_timing import TimedUnit

    phonemes: list[TimedUnit] = []
    end_s = 0.0
    for track, clip in project.clips():
        if not isinstance(clip.content, SpeechContent) or clip.id not in speech.results:
            continue
        character = character or track.character_id
        span = schedule.clip_ranges.get(clip.id)
        if track.character_id != character or span is None:
            continue
        t = speech.results[clip.id].timing
        phonemes += [
            TimedUnit(p.text, span.start_s + p.start_s, span.start_s + p.end_s) for p in t.phonemes
        ]
        end_s = max(end_s, span.start_s + t.duration_s)
    cues = rhubarb_cues(phonemes, end_s)
    return rhubarb.json_bytes(cues, end_s) if as_json else rhubarb.tsv(cues, end_s)
