"""Where the words and phonemes of a recorded take are: forced alignment with PocketSphinx.

`align_take` aligns a transcript to 16 kHz audio with PocketSphinx's US-English acoustic model
and pronouncing dictionary (shipped in the `pocketsphinx` wheel: nothing is downloaded): a
first pass finds the words in a grammar of exactly the transcript (pauses optional), a second
the phonemes inside them. Words the dictionary lacks get the CMU dictionary's pronunciation, or
a letter-to-sound guess (studio.speech.fallback). With no transcript, `recognise_take` finds
the phonemes with PocketSphinx's phone language model and the words with its word model.
Where alignment fails (noise, the wrong transcript), `even_spread` gives an estimate: the words
laid over the voiced part of the take in proportion to their dictionary durations.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from studio.core.errors import StudioError
from studio.model.speech_timing import ARPABET, SILENCE, TimedUnit
from studio.speech.audio_io import ALIGN_RATE_HZ, Samples, to_int16
from studio.speech.fallback import phoneme_duration_s, pronounce

FRAMES_PER_S = 100.0
"""PocketSphinx's frame rate: its segment times count 10 ms frames."""
_BEAM = 1e-100
"""Wide beams: the default ones lose the grammar's only path on fast or synthetic speech, and
1e-80 still loses it over a minute-long take (much wider underflows inside PocketSphinx)."""
_VOICED_DB = -35.0
"""Frames quieter than this (below the take's loudest) are silence for the estimate."""
_ARPABET = frozenset(ARPABET)
DITHER_DB = -60.0
"""The level of the dither added before aligning, relative to the take's power."""
CLOSURE_S = 0.08
"""Pauses up to this long inside a line are taken for a stop's closure (`_close_gaps`)."""


class AlignmentFailed(StudioError):
    """The transcript could not be found in the audio."""


@dataclass(frozen=True)
class Alignment:
    """A take's words (one per transcript word, as written) and phonemes, in seconds."""

    words: tuple[TimedUnit, ...]
    phonemes: tuple[TimedUnit, ...]
    duration_s: float
    method: str
    """"forced" (aligned), "recognised" (no transcript) or "even" (the estimate)."""
    warnings: tuple[str, ...] = ()


def token_of(word: str) -> str | None:
    """The dictionary spelling of a written word ("Anna," -> "anna"), None if it says nothing."""
    token = re.sub(r"[^\w']+", "", word.lower()).strip("'_")
    return token or None


def phones_of(token: str) -> list[str]:
    """ARPAbet (no stress) for a token: the CMU dictionary, else the letter-to-sound guess."""
    return [p.rstrip("012") for p in pronounce(token) if p.rstrip("012") in _ARPABET]


class _Sphinx:
    """PocketSphinx decoders, made once per process (loading the model takes half a second);
    a lock keeps one decode at a time, since a decoder holds its search state."""

    _lock = threading.Lock()
    _aligner: Any = None
    _phones: Any = None
    _words: Any = None

    @classmethod
    def decoder(cls, kind: str) -> Any:
        from pocketsphinx import Decoder, get_model_path  # type: ignore[import-untyped]

        if kind == "align" and cls._aligner is None:
            cls._aligner = Decoder(
                samprate=ALIGN_RATE_HZ, bestpath=False, loglevel="FATAL",
                beam=_BEAM, wbeam=_BEAM * 1e20, pbeam=_BEAM,
            )  # fmt: skip
        if kind == "phones" and cls._phones is None:
            cls._phones = Decoder(
                samprate=ALIGN_RATE_HZ, loglevel="FATAL", lm=None,
                allphone=get_model_path("en-us/en-us-phone.lm.bin"), lw=2.0, beam=1e-20,
                pbeam=1e-20,
            )  # fmt: skip
        if kind == "words" and cls._words is None:
            cls._words = Decoder(samprate=ALIGN_RATE_HZ, loglevel="FATAL")
        return {"align": cls._aligner, "phones": cls._phones, "words": cls._words}[kind]


def _decode(decoder: Any, audio: bytes) -> None:
    decoder.start_utt()
    decoder.process_raw(audio, full_utt=True)
    decoder.end_utt()


def _known(decoder: Any, token: str) -> str:
    if decoder.lookup_word(token) is None:
        phones = phones_of(token) or ["AH"]
        decoder.add_word(token, " ".join(phones), True)
    return token


WordSegment = tuple[str, int, int, list[tuple[str, int, int]]]
"""A word, its first frame, its frame count, and its phones (name, first frame, count)."""


def _sphinx_align(audio: bytes, tokens: list[str]) -> list[WordSegment]:
    """PocketSphinx's word segments with their phones, copied out of the decoder (its
    alignment's segments point into memory the decoder frees)."""
    with _Sphinx._lock:
        d = _Sphinx.decoder("align")
        d.set_align_text(" ".join(_known(d, t) for t in tokens))
        try:
            _decode(d, audio)
            d.set_alignment()
            _decode(d, audio)
            alignment = d.get_alignment()
            found = [
                (w.name, w.start, w.duration, [(p.name, p.start, p.duration) for p in w])
                for w in alignment
            ]
        except RuntimeError as exc:
            raise AlignmentFailed(f"the transcript does not fit the audio ({exc})") from None
    return found


def _seconds(frame: int) -> float:
    return frame / FRAMES_PER_S


def _phone_name(name: str) -> str:
    return name if name in _ARPABET else SILENCE


def _dithered(samples: Samples) -> Samples:
    """The take with white noise `DITHER_DB` below its power: digital silence (exact zeros, as
    synthesised or gated audio has) throws PocketSphinx's feature normalisation off."""
    power = float(np.mean(samples.astype(np.float64) ** 2))
    rng = np.random.default_rng(0)  # the same take always aligns the same way
    level = float(np.sqrt(power * 10 ** (DITHER_DB / 10)))
    noise = rng.standard_normal(samples.size).astype(np.float32) * np.float32(level)
    out: Samples = samples + noise
    return out


def _close_gaps(units: list[TimedUnit]) -> list[TimedUnit]:
    """Short pauses between phonemes lengthened into the phoneme before: they are a stop's
    closure (the lips or tongue already in its place), which the aligner hears as silence."""
    out = list(units)
    for i in range(len(out) - 1):
        gap_s = out[i + 1].start_s - out[i].end_s
        if 0.0 < gap_s <= CLOSURE_S:
            out[i] = TimedUnit(out[i].text, out[i].start_s, out[i + 1].start_s)
    return out


def _with_silence(units: list[TimedUnit], duration_s: float) -> tuple[TimedUnit, ...]:
    """Phonemes with SIL filling every gap, merged where two silences meet, up to the end."""
    out: list[TimedUnit] = []
    t = 0.0
    for u in [*units, TimedUnit(SILENCE, duration_s, duration_s)]:
        if u.start_s > t + 1e-6:
            out.append(TimedUnit(SILENCE, t, u.start_s))
        if u.end_s > u.start_s:
            out.append(u)
        t = max(t, u.end_s)
    merged: list[TimedUnit] = []
    for u in out:
        if merged and u.text == SILENCE == merged[-1].text:
            merged[-1] = TimedUnit(SILENCE, merged[-1].start_s, u.end_s)
        else:
            merged.append(u)
    return tuple(merged)


def align_take(samples: Samples, words: Sequence[str]) -> Alignment:
    """Forced alignment of the written `words` to 16 kHz mono `samples` (AlignmentFailed if the
    transcript cannot be found in them)."""
    duration_s = samples.size / ALIGN_RATE_HZ
    tokens = [token_of(w) for w in words]
    spoken = [t for t in tokens if t is not None]
    if not spoken:
        raise AlignmentFailed("the transcript has no words to align")
    if voiced_span(samples) is None:
        raise AlignmentFailed("the take is silent")
    found = _sphinx_align(to_int16(_dithered(samples)).tobytes(), spoken)
    segments = [s for s in found if s[0] != "<sil>"]
    if len(segments) != len(spoken):
        raise AlignmentFailed(f"found {len(segments)} of the transcript's {len(spoken)} words")
    phones: list[TimedUnit] = []
    spans: list[tuple[float, float]] = []
    for _, first, count, seg_phones in segments:
        spans.append((_seconds(first), _seconds(first + count)))
        for name, p_first, p_count in seg_phones:
            a, b = _seconds(p_first), _seconds(p_first + p_count)
            phones.append(TimedUnit(_phone_name(name), a, b))
    return Alignment(
        _word_units(words, tokens, spans),
        _with_silence(_close_gaps(phones), duration_s),
        duration_s,
        "forced",
    )


def _word_units(
    words: Sequence[str], tokens: list[str | None], spans: list[tuple[float, float]]
) -> tuple[TimedUnit, ...]:
    """One unit per written word; a word that says nothing is an instant where it stands."""
    out: list[TimedUnit] = []
    found = iter(spans)
    t = 0.0
    for word, token in zip(words, tokens, strict=True):
        a, b = next(found) if token is not None else (t, t)
        out.append(TimedUnit(word, a, b))
        t = b
    return tuple(out)


def recognise_take(samples: Samples) -> Alignment:
    """Phonemes (PocketSphinx's phone language model) and words (its word model) of a take
    with no transcript; the words are only as good as general English recognition is."""
    audio = to_int16(_dithered(samples)).tobytes()
    duration_s = samples.size / ALIGN_RATE_HZ
    with _Sphinx._lock:
        d = _Sphinx.decoder("phones")
        _decode(d, audio)
        phones = [
            TimedUnit(_phone_name(s.word), _seconds(s.start_frame), _seconds(s.end_frame + 1))
            for s in d.seg()
        ]
        w = _Sphinx.decoder("words")
        _decode(w, audio)
        words = [
            TimedUnit(
                re.sub(r"\(\d+\)$", "", s.word), _seconds(s.start_frame), _seconds(s.end_frame + 1)
            )
            for s in w.seg()
            if not s.word.startswith(("<", "[", "+"))
        ]
    voiced = [p for p in phones if p.text != SILENCE]
    return Alignment(tuple(words), _with_silence(voiced, duration_s), duration_s, "recognised")


def voiced_span(samples: Samples, rate_hz: int = ALIGN_RATE_HZ) -> tuple[float, float] | None:
    """From the first to the last frame within `_VOICED_DB` of the loudest one, in seconds."""
    hop = max(1, rate_hz // int(FRAMES_PER_S))
    count = samples.size // hop
    if count == 0:
        return None
    frames = samples[: count * hop].reshape(count, hop).astype(np.float64)
    energy_db = 10 * np.log10(np.mean(frames**2, axis=1) + 1e-12)
    if energy_db.max() < -70.0:
        return None
    loud = np.flatnonzero(energy_db > energy_db.max() + _VOICED_DB)
    return float(loud[0] * hop / rate_hz), float((loud[-1] + 1) * hop / rate_hz)


def even_spread(
    words: Sequence[str], duration_s: float, span: tuple[float, float] | None = None
) -> Alignment:
    """The estimate for a take that cannot be aligned: each word's dictionary phonemes laid over
    `span` (the voiced part; default the whole take), in proportion to their usual durations."""
    start_s, end_s = span if span is not None else (0.0, duration_s)
    plan = [(w, [(p, phoneme_duration_s(p)) for p in pronounce(token_of(w) or "")]) for w in words]
    total = sum(d for _, ps in plan for _, d in ps) or 1.0
    scale = max(end_s - start_s, 0.0) / total
    t = start_s
    units: list[TimedUnit] = []
    phones: list[TimedUnit] = []
    for word, ps in plan:
        a = t
        for p, d in ps:
            phones.append(TimedUnit(p.rstrip("012"), t, t + d * scale))
            t += d * scale
        units.append(TimedUnit(word, a, t))
    return Alignment(tuple(units), _with_silence(phones, duration_s), duration_s, "even")
