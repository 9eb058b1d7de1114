"""A project's sound track as one mono signal: every speech clip's voice and every music clip's
piece, placed where the schedule puts them, looped and faded as the studio's playback plays
them (studio.ui.playback), for `studio render --video` to put under the pictures.

A synthesised line sounds as the synthesiser just spoke it (the samples its lips move to); a
recorded line (studio.speech.recorded) as its take, the clip's `audio` file. Music is its
piece's file from the built-in library. A clip sounds from its start to its end, each loop pass
from the pass's start (a file shorter than a pass leaves silence, a longer one is cut), from its
in-point (`offset_s`) on; music ramps in and out over its `fade_s`. Where voices and music add
up past full scale the whole track is turned down until its loudest sample fits, so nothing
clips.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import UsageError
from studio.core.time import TimeRange
from studio.model.content import MusicContent, SpeechContent
from studio.model.project import Clip, Project
from studio.model.schedule import Schedule
from studio.speech.audio_io import STUDIO_RATE_HZ, from_int16, read_audio, resample, to_int16
from studio.speech.project_speech import ProjectSpeech
from studio.speech.synthesis import write_wav

Samples = NDArray[np.float32]


@dataclass(frozen=True)
class Soundtrack:
    """Mono samples (-1..1) at `rate_hz`, from 0 s to the end of the video."""

    samples: Samples
    rate_hz: int
    sounding: list[str] = field(default_factory=list)
    """The ids of the clips heard in it, in the project's clip order."""
    warnings: list[str] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        return self.samples.size / self.rate_hz

    def write_wav(self, path: Path) -> None:
        """The track as a mono 16-bit WAV file (written atomically)."""
        write_wav(path, to_int16(self.samples), self.rate_hz)


@functools.cache
def _music_library_file(piece: str) -> Path | None:
    from studio.director.music import MusicLibrary

    try:
        path = Path(MusicLibrary.builtin().piece(piece).file)  # writes the piece once, cached
    except (KeyError, ValueError, OSError, LookupError):
        return None
    return path if path.is_file() else None


def _read(path: Path, rate_hz: int) -> Samples:
    samples, rate = read_audio(path)
    return resample(samples, rate, rate_hz)


def _clip_sound(
    clip: Clip, speech: ProjectSpeech, folder: Path, rate_hz: int
) -> tuple[Samples | None, str]:
    """The clip's audio at `rate_hz` (None: it has none) and, if none, why not."""
    content = clip.content
    if isinstance(content, SpeechContent):
        result = speech.results.get(clip.id)
        if result is not None and result.sample_rate > 0 and result.samples.size:
            return resample(from_int16(result.samples), result.sample_rate, rate_hz), ""
        if content.audio is None:
            return None, f"speech {clip.id}: no audio (no speech engine, no take): left silent"
        path = folder / content.audio
    elif isinstance(content, MusicContent):
        found = _music_library_file(content.piece)
        if found is None:
            return None, f"music {clip.id}: no piece '{content.piece}' in the library: left silent"
        path = found
    else:
        return None, ""
    try:
        return _read(path, rate_hz), ""
    except UsageError as e:
        return None, f"{clip.id}: {e}: left silent"


def _placed(clip: Clip, sound: Samples, span: TimeRange, rate_hz: int) -> tuple[int, Samples]:
    """(first sample, samples) of the clip as it sounds over its span: each pass from the
    file's start, from the in-point on, music faded in and out."""
    count = max(0, round(span.duration_s * rate_hz))
    loops = max(clip.loops, 1)
    offset_s = float(getattr(clip, "offset_s", 0.0))  # the in-point, where the model has one
    pass_s = clip.duration_s or (span.duration_s + offset_s) / loops
    pass_n = max(1, round(pass_s * rate_hz))
    at = (round(offset_s * rate_hz) + np.arange(count)) % pass_n
    if sound.size == 0:
        heard = np.zeros(count, np.float64)
    else:
        heard = np.where(at < sound.size, sound[np.minimum(at, sound.size - 1)], 0.0)
    content = clip.content
    if isinstance(content, MusicContent) and content.fade_s > 0 and count:
        fade_n = content.fade_s * rate_hz
        i = np.arange(count, dtype=np.float64)
        heard = heard * np.clip(np.minimum((i + 0.5) / fade_n, (count - i - 0.5) / fade_n), 0, 1)
    return round(span.start_s * rate_hz), heard.astype(np.float32)


def mix_soundtrack(
    project: Project,
    speech: ProjectSpeech,
    schedule: Schedule,
    project_file: Path,
    duration_s: float,
    rate_hz: int = STUDIO_RATE_HZ,
) -> Soundtrack:
    """The project's speech and music mixed from 0 s to `duration_s` (the video's length)."""
    total = np.zeros(max(0, round(duration_s * rate_hz)), np.float64)
    sounding: list[str] = []
    warnings: list[str] = []
    folder = Path(project_file).parent
    for _track, clip in project.clips():
        span = schedule.clip_ranges.get(clip.id)
        if span is None:
            continue
        sound, why = _clip_sound(clip, speech, folder, rate_hz)
        if sound is None:
            if why:
                warnings.append(why)
            continue
        first, heard = _placed(clip, sound, span, rate_hz)
        start, end = max(first, 0), min(first + heard.size, total.size)
        if end > start:
            total[start:end] += heard[start - first : end - first]
            sounding.append(clip.id)
    peak = float(np.abs(total).max(initial=0.0))
    if peak > 1.0:  # voices over music can add past full scale: turn the whole track down
        total /= peak
    return Soundtrack(total.astype(np.float32), rate_hz, sounding, warnings)


def project_soundtrack(project_file: Path, duration_s: float) -> Soundtrack:
    """The sound track of the project saved in `project_file` (loaded and spoken afresh)."""
    from studio.pipeline.spoken import load_spoken

    result, speech, schedule = load_spoken(project_file)
    return mix_soundtrack(result.project, speech, schedule, project_file, duration_s)
