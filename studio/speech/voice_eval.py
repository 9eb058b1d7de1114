"""How well a take's alignment matches the truth: word-boundary error and viseme-frame agreement,
and test takes whose truth is known (eSpeak NG lines, its own phoneme events as the truth, with
noise and room reverb added). Used by the tests and benchmarks/voice.py.

A word boundary is where a spoken word starts, and where the last one ends: the aligner marks
the closure of a stop before a pause as silence, eSpeak counts it into the word, so word ends
inside a line say more about that convention than about the alignment. Viseme agreement is the
share of 10 ms frames (100 fps) whose viseme is the same in both; a phoneme with no viseme of its
own (the minimal set's consonants) shows the one before it, as co-articulation carries it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from studio.face.visemes import VisemeTable
from studio.model.markup import Markup
from studio.model.speech_timing import SILENCE, SpeechTiming, TimedUnit
from studio.speech.audio_io import ALIGN_RATE_HZ, Samples, from_int16, resample
from studio.speech.synthesis import VoiceSettings, synthesize_markup

FRAME_RATE_FPS = 100.0


def word_boundaries(
    truth: Sequence[TimedUnit], found: Sequence[TimedUnit]
) -> list[tuple[float, float]]:
    """(truth, found) pairs: the start of every word the truth speaks, and the end of the last."""
    if len(truth) != len(found):
        raise ValueError(f"{len(truth)} words against {len(found)}")
    spoken = [i for i, w in enumerate(truth) if w.end_s > w.start_s]
    pairs = [(truth[i].start_s, found[i].start_s) for i in spoken]
    if spoken:
        pairs.append((truth[spoken[-1]].end_s, found[spoken[-1]].end_s))
    return pairs


def boundary_error_s(truth: Sequence[TimedUnit], found: Sequence[TimedUnit]) -> float:
    """Mean absolute difference of the word boundaries, in seconds (words paired in order)."""
    pairs = np.array(word_boundaries(truth, found))
    return float(np.mean(np.abs(pairs[:, 0] - pairs[:, 1]))) if pairs.size else 0.0


def viseme_frames(
    phonemes: Sequence[TimedUnit], table: VisemeTable, duration_s: float
) -> list[str]:
    """The viseme shown in each 10 ms frame of `duration_s`."""
    count = int(duration_s * FRAME_RATE_FPS)
    out = ["rest"] * count
    shown = "rest"
    for p in phonemes:
        viseme = "rest" if p.text == SILENCE else table.viseme_of(p.text)
        shown = viseme if viseme is not None else shown
        first = round(p.start_s * FRAME_RATE_FPS)
        last = min(count, round(p.end_s * FRAME_RATE_FPS))
        for f in range(max(first, 0), last):
            out[f] = shown
    return out


def viseme_agreement(
    truth: Sequence[TimedUnit], found: Sequence[TimedUnit], table: VisemeTable, duration_s: float
) -> float:
    """The share (0..1) of frames showing the same viseme."""
    a = viseme_frames(truth, table, duration_s)
    b = viseme_frames(found, table, duration_s)
    return sum(x == y for x, y in zip(a, b, strict=True)) / max(len(a), 1)


def add_noise(samples: Samples, snr_db: float, seed: int = 0) -> Samples:
    """White noise at `snr_db` below the speech's mean power."""
    rng = np.random.default_rng(seed)
    power = float(np.mean(samples.astype(np.float64) ** 2))
    level = float(np.sqrt(power / 10 ** (snr_db / 10)))
    noise = rng.standard_normal(samples.size).astype(np.float32) * np.float32(level)
    out: Samples = samples + noise
    return out


def add_reverb(samples: Samples, rate_hz: int, rt60_s: float, seed: int = 0) -> Samples:
    """A room: the direct sound plus exponentially decaying diffuse echoes (60 dB down after
    `rt60_s`), mixed at equal energy, by FFT convolution."""
    rng = np.random.default_rng(seed)
    length = int(rt60_s * rate_hz)
    t = np.arange(length) / rate_hz
    tail = rng.standard_normal(length) * 10 ** (-3 * t / rt60_s)
    tail[: int(0.005 * rate_hz)] = 0.0  # the first echo comes 5 ms after the direct sound
    tail *= 1.0 / np.sqrt(np.sum(tail**2))
    response = tail
    response[0] = 1.0
    n = samples.size + length
    size = 1 << (n - 1).bit_length()
    wet = np.fft.irfft(np.fft.rfft(samples, size) * np.fft.rfft(response, size), size)[
        : samples.size
    ]
    peak = float(np.max(np.abs(wet))) or 1.0
    return (wet * min(1.0, 0.9 / peak)).astype(np.float32)


@dataclass(frozen=True)
class KnownTake:
    """A take at 16 kHz and its truth (eSpeak's own timing)."""

    label: str
    samples: Samples
    truth: SpeechTiming
    words: tuple[str, ...]


def synthesised_take(
    text: str,
    settings: VoiceSettings,
    label: str = "",
    snr_db: float | None = None,
    rt60_s: float | None = None,
) -> KnownTake:
    """An eSpeak NG line as a test take, with noise and reverb when asked."""
    spoken = synthesize_markup(Markup.plain(text), settings, cache=None)
    if not len(spoken.samples):
        raise RuntimeError("no speech engine: eSpeak NG is needed for test takes")
    samples = resample(from_int16(spoken.samples), spoken.sample_rate, ALIGN_RATE_HZ)
    if rt60_s is not None:
        samples = add_reverb(samples, ALIGN_RATE_HZ, rt60_s)
    if snr_db is not None:
        samples = add_noise(samples, snr_db)
    words = tuple(w.text for w in spoken.timing.words)
    return KnownTake(label or text, samples, spoken.timing, words)
