"""Reading a recorded take: WAV through the standard library, FLAC/OGG and the rest through
soundfile (libsndfile); down-mixing to mono and resampling with numpy.

The studio keeps every line of speech as a mono 16-bit WAV at `STUDIO_RATE_HZ` (eSpeak NG's own
rate, so recorded and synthesised lines play and export alike); the aligner hears the take at
`ALIGN_RATE_HZ`, the rate PocketSphinx's US-English acoustic model was trained on.
"""

from __future__ import annotations

import functools
import wave
from pathlib import Path

import numpy as np
import numpy.typing as npt

from studio.core.errors import UsageError
from studio.model.project import Project

STUDIO_RATE_HZ = 22050
ALIGN_RATE_HZ = 16000
_FIR_TAPS = 63

Samples = npt.NDArray[np.float32]
"""Mono samples, -1..1."""


def _read_wav(path: Path) -> tuple[npt.NDArray[np.float32], int]:
    """Integer PCM WAV (8, 16, 24 or 32 bit) as float frames x channels."""
    with wave.open(str(path), "rb") as w:
        width, channels, rate = w.getsampwidth(), w.getnchannels(), w.getframerate()
        raw = w.readframes(w.getnframes())
    if width == 1:
        data = (np.frombuffer(raw, np.uint8).astype(np.float32) - 128.0) / 128.0
    elif width == 3:
        b = np.frombuffer(raw, np.uint8).reshape(-1, 3).astype(np.int32)
        ints = b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)
        ints = np.where(ints >= 1 << 23, ints - (1 << 24), ints)
        data = ints.astype(np.float32) / float(1 << 23)
    else:
        kind = {2: "<i2", 4: "<i4"}[width]
        data = np.frombuffer(raw, kind).astype(np.float32) / float(1 << (8 * width - 1))
    return data.reshape(-1, channels), rate


def _read_other(path: Path) -> tuple[npt.NDArray[np.float32], int]:
    try:
        import soundfile  # type: ignore[import-untyped]
    except ImportError as exc:  # pragma: no cover - soundfile is a dependency
        raise UsageError(f"{path}: only WAV can be read here (soundfile is missing)") from exc
    try:
        data, rate = soundfile.read(str(path), dtype="float32", always_2d=True)
    except (RuntimeError, soundfile.LibsndfileError) as exc:
        raise UsageError(f"{path}: not a sound file the studio can read ({exc})") from None
    return np.asarray(data, np.float32), int(rate)


def read_audio(path: Path | str) -> tuple[Samples, int]:
    """A sound file's samples down-mixed to mono (-1..1) and its rate in Hz.

    WAV (integer PCM) is read by the standard library; anything else libsndfile knows (FLAC,
    OGG Vorbis, AIFF, float WAV ...) by soundfile. An unreadable file is a UsageError."""
    source = Path(path)
    if not source.is_file():
        raise UsageError(f"{source}: no such sound file")
    try:
        frames, rate = _read_wav(source)
    except (wave.Error, EOFError, KeyError):
        frames, rate = _read_other(source)  # not integer PCM WAV: FLAC, OGG, float WAV ...
    if frames.size == 0 or rate <= 0:
        raise UsageError(f"{source}: the sound file holds no audio")
    return frames.mean(axis=1).astype(np.float32), rate


def _lowpass(samples: Samples, cutoff: float) -> Samples:
    """A windowed-sinc low-pass at `cutoff` (a fraction of the sample rate, < 0.5)."""
    n = np.arange(_FIR_TAPS) - (_FIR_TAPS - 1) / 2
    taps = 2 * cutoff * np.sinc(2 * cutoff * n) * np.hamming(_FIR_TAPS)
    taps /= taps.sum()
    return np.convolve(samples, taps.astype(np.float32), mode="same").astype(np.float32)


def resample(samples: Samples, from_hz: int, to_hz: int) -> Samples:
    """`samples` at `to_hz`: low-passed below the new Nyquist when going down (so no aliasing),
    then interpolated linearly."""
    if from_hz == to_hz or samples.size == 0:
        return samples.astype(np.float32)
    source = _lowpass(samples, 0.45 * to_hz / from_hz) if to_hz < from_hz else samples
    count = round(samples.size * to_hz / from_hz)
    at = np.arange(count, dtype=np.float64) * (from_hz / to_hz)
    return np.interp(at, np.arange(source.size), source).astype(np.float32)


def to_int16(samples: Samples) -> npt.NDArray[np.int16]:
    """-1..1 floats as 16-bit PCM (clipped)."""
    return np.clip(np.round(samples * 32767.0), -32768, 32767).astype(np.int16)


def from_int16(samples: npt.NDArray[np.int16]) -> Samples:
    return (samples.astype(np.float32) / 32768.0).astype(np.float32)


@functools.lru_cache(maxsize=64)
def _take_samples(path: Path, mtime_ns: int) -> tuple[npt.NDArray[np.int16], int]:
    samples, rate = read_audio(path)
    return to_int16(samples), rate


def recorded_audio(
    project: Project, project_path: Path | None, clip_id: str
) -> tuple[npt.NDArray[np.int16], int] | None:
    """A speech clip's own audio file (a recorded take) as 16-bit samples and its rate, read
    once per file version; None if the clip has none or it cannot be read."""
    try:
        content = project.clip(clip_id).content
    except KeyError:
        return None
    audio = getattr(content, "audio", None)
    if not audio or project_path is None:
        return None
    path = (project_path.parent / audio).resolve()
    try:
        return _take_samples(path, path.stat().st_mtime_ns)
    except (OSError, UsageError):
        return None
