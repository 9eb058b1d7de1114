"""Speaking a voice-text: SSML to eSpeak NG, its events to a `SpeechTiming`, cached WAV files.

`synthesize_markup` is the one entry point: it writes the markup as SSML, has eSpeak NG speak it
(or, with no engine, estimates the timing from the pronouncing dictionary), and keeps the WAV
and the timing in a cache folder keyed by what was said and how, so re-opening a project does
not re-synthesise unchanged lines. `synthesize_async` does the same off the caller's thread.
"""

from __future__ import annotations

import concurrent.futures
import hashlib
import io
import json
import logging
import os
import threading
import wave
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from studio.core.atomic import atomic_write_bytes
from studio.core.errors import UsageError
from studio.model.markup import MarkerEvent, Markup, SpeechLayout, layout
from studio.model.speech_timing import SILENCE, SpeechTiming, TimedUnit
from studio.speech.espeak import (
    EVENT_MARK,
    EVENT_PHONEME,
    EngineUnavailable,
    EspeakEngine,
    SynthOutput,
)
from studio.speech.fallback import estimate_timing
from studio.speech.phonemes import to_arpabet
from studio.speech.ssml import SsmlDocument, markup_to_ssml, word_mark_index

log = logging.getLogger(__name__)

CACHE_FORMAT = 1
NO_ENGINE_WARNING = (
    "no TTS engine: speech is silent and its timing estimated from the pronouncing dictionary"
)
EMPTY_WARNING = "the voice-text is empty: there is nothing to say"


@dataclass(frozen=True)
class VoiceSettings:
    """How a character speaks: an eSpeak voice (name or language), words a minute, pitch 0–100
    (50 normal) and volume 0–200 (100 normal)."""

    voice: str = "en"
    rate_wpm: int = 175
    pitch: int = 50
    volume: int = 100

    def __post_init__(self) -> None:
        for label, value, low, high in (
            ("rate", self.rate_wpm, 80, 450),
            ("pitch", self.pitch, 0, 100),
            ("volume", self.volume, 0, 200),
        ):
            if not low <= value <= high:
                raise UsageError(f"voice {label} {value} is outside {low}..{high}")


@dataclass(frozen=True)
class SynthResult:
    timing: SpeechTiming
    samples: npt.NDArray[np.int16]
    sample_rate: int
    warnings: tuple[str, ...] = ()
    from_cache: bool = False


def default_cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "vh-studio" / "speech"


def write_wav(path: Path | str, samples: npt.NDArray[np.int16], sample_rate: int) -> None:
    """Write mono 16-bit samples as a WAV file, atomically."""
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(sample_rate)
        w.writeframes(np.ascontiguousarray(samples, dtype="<i2").tobytes())
    atomic_write_bytes(path, buffer.getvalue(), keep_backup=False)


def read_wav(path: Path | str) -> tuple[npt.NDArray[np.int16], int]:
    with wave.open(str(path), "rb") as w:
        if w.getsampwidth() != 2 or w.getnchannels() != 1:
            raise ValueError(f"{path}: not a mono 16-bit WAV file")
        frames = w.readframes(w.getnframes())
        return np.frombuffer(frames, dtype="<i2").astype(np.int16), w.getframerate()


def _units_json(units: tuple[TimedUnit, ...]) -> list[list[Any]]:
    return [[u.text, u.start_s, u.end_s] for u in units]


def _units(raw: list[list[Any]]) -> tuple[TimedUnit, ...]:
    return tuple(TimedUnit(str(t), float(s), float(e)) for t, s, e in raw)


class SpeechCache:
    """A folder of `KEY.wav` + `KEY.json` (the timing), KEY hashing what was said and how."""

    def __init__(self, folder: Path | str | None = None) -> None:
        self.folder = Path(folder) if folder is not None else default_cache_dir()

    @staticmethod
    def key(ssml: str, settings: VoiceSettings, source: str) -> str:
        blob = json.dumps([CACHE_FORMAT, ssml, asdict(settings), source], sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:32]

    def load(self, key: str) -> SynthResult | None:
        meta, wav = self.folder / f"{key}.json", self.folder / f"{key}.wav"
        try:
            data = json.loads(meta.read_text(encoding="utf-8"))
            samples, rate = read_wav(wav)
            timing = SpeechTiming(
                words=_units(data["words"]),
                phonemes=_units(data["phonemes"]),
                marks={str(k): float(v) for k, v in data["marks"].items()},
                duration_s=float(data["duration_s"]),
                audio=str(wav),
                source=str(data["source"]),
            )
        except (OSError, ValueError, KeyError, TypeError, EOFError, wave.Error):
            return None  # absent or damaged: synthesise again
        return SynthResult(timing, samples, rate, tuple(data.get("warnings", ())), True)

    def store(self, key: str, result: SynthResult) -> SynthResult:
        """Keep a result; it comes back with `timing.audio` naming the cached WAV."""
        self.folder.mkdir(parents=True, exist_ok=True)
        wav = self.folder / f"{key}.wav"
        write_wav(wav, result.samples, result.sample_rate)
        t = result.timing
        data = {
            "format": CACHE_FORMAT, "words": _units_json(t.words),
            "phonemes": _units_json(t.phonemes), "marks": dict(t.marks),
            "duration_s": t.duration_s, "source": t.source, "warnings": list(result.warnings),
        }  # fmt: skip
        meta = json.dumps(data, ensure_ascii=False).encode()
        atomic_write_bytes(self.folder / f"{key}.json", meta, keep_backup=False)
        return replace(result, timing=replace(t, audio=str(wav)))


class _PhonemeTrack:
    """ARPAbet phonemes (with SIL filling pauses), their spans per word, in samples."""

    def __init__(self) -> None:
        self.units: list[tuple[str, int, int]] = []
        self.word_spans: dict[int, list[int]] = {}
        self.unknown: set[str] = set()

    def add(self, name: str, start: int, end: int, word: int) -> None:
        arpa = to_arpabet(name)
        if arpa is None:
            self.unknown.add(name)
            arpa = ("AH",)
        if arpa == (SILENCE,):
            self.silence(start, end)
        elif arpa:
            for k, phone in enumerate(arpa):
                a = start + (end - start) * k // len(arpa)
                b = start + (end - start) * (k + 1) // len(arpa)
                self.units.append((phone, a, b))
            if word >= 0:
                span = self.word_spans.setdefault(word, [start, end])
                span[1] = end

    def silence(self, start: int, end: int) -> None:
        if self.units and self.units[-1][0] == SILENCE and self.units[-1][2] >= start:
            self.units[-1] = (SILENCE, self.units[-1][1], end)
        else:
            self.units.append((SILENCE, start, end))


def _collect(out: SynthOutput) -> tuple[_PhonemeTrack, dict[str, int], dict[int, int]]:
    phones: list[tuple[int, str, int]] = []
    marks: dict[str, int] = {}
    word_marks: dict[int, int] = {}
    word = -1
    for ev in out.events:
        if ev.kind == EVENT_MARK:
            index = word_mark_index(ev.name)
            if index is None:
                marks.setdefault(ev.name, ev.sample)
            else:
                word = index
                word_marks.setdefault(index, ev.sample)
        elif ev.kind == EVENT_PHONEME:
            phones.append((ev.sample, ev.name, word))
    phones.sort(key=lambda p: p[0])
    total = len(out.samples)
    track = _PhonemeTrack()
    if phones and phones[0][0] > 0:
        track.silence(0, min(phones[0][0], total))
    for i, (start, name, w) in enumerate(phones):
        end = min(phones[i + 1][0] if i + 1 < len(phones) else total, total)
        if end > start:
            track.add(name, start, end, w)
    return track, marks, word_marks


def _word_units(
    doc: SsmlDocument, plan: SpeechLayout, track: _PhonemeTrack, word_marks: dict[int, int]
) -> list[tuple[str, int, int]]:
    spans = dict(track.word_spans)
    for first, last in doc.shared_words:
        if last in spans:  # the words of a `pron sub` share the alias's time evenly
            a, b = spans.pop(last)
            n = last - first + 1
            for k in range(n):
                spans[first + k] = [a + (b - a) * k // n, a + (b - a) * (k + 1) // n]
    words: list[tuple[str, int, int]] = []
    previous_end = 0
    for i, word in enumerate(plan.words):
        if i in spans:
            start, end = spans[i]
        else:  # nothing said (an emoji alone): an instant where the word stood
            start = end = max(previous_end, word_marks.get(i, previous_end))
        words.append((word.text, start, end))
        previous_end = max(previous_end, end)
    return words


def _mark_times(
    plan: SpeechLayout, words: list[tuple[str, int, int]], events: dict[str, int], total: int
) -> dict[str, int]:
    # A marker means the start (or end) of a word; eSpeak's own mark events can sit on the far
    # side of a pause, so they serve only where the word has no speech.
    out: dict[str, int] = {}
    for m in plan.markers:
        if 0 <= m.word < len(words) and words[m.word][2] > words[m.word][1]:
            _, start, end = words[m.word]
            out[m.name] = end if m.event is MarkerEvent.ON_END else start
        elif m.name in events:
            out[m.name] = events[m.name]
        else:
            out[m.name] = total if m.word >= len(words) else 0
    return out


def timing_from_events(
    doc: SsmlDocument, plan: SpeechLayout, out: SynthOutput, source: str
) -> tuple[SpeechTiming, list[str]]:
    """The timing of a synthesised line from eSpeak's events, and warnings about them."""
    track, mark_events, word_marks = _collect(out)
    words = _word_units(doc, plan, track, word_marks)
    total = len(out.samples)
    marks = _mark_times(plan, words, mark_events, total)
    rate = float(out.sample_rate)
    timing = SpeechTiming(
        words=tuple(TimedUnit(t, a / rate, b / rate) for t, a, b in words),
        phonemes=tuple(TimedUnit(p, a / rate, b / rate) for p, a, b in track.units),
        marks={k: v / rate for k, v in marks.items()},
        duration_s=total / rate,
        source=source,
    )
    warnings = [f"eSpeak phoneme {n!r} has no ARPAbet entry" for n in sorted(track.unknown)]
    return timing, warnings


_fallback_lock = threading.Lock()
_fallback_warned = False


def _no_engine_notice() -> list[str]:
    """The no-engine warning, the first time in this process only."""
    global _fallback_warned
    with _fallback_lock:
        if _fallback_warned:
            return []
        _fallback_warned = True
    log.warning(NO_ENGINE_WARNING)
    return [NO_ENGINE_WARNING]


def reset_no_engine_notice() -> None:
    global _fallback_warned
    with _fallback_lock:
        _fallback_warned = False


def available_engine() -> EspeakEngine | None:
    """eSpeak NG, or None where it is missing or `STUDIO_TTS=none` asks for none."""
    if os.environ.get("STUDIO_TTS", "").strip().lower() == "none":
        return None
    try:
        return EspeakEngine.get()
    except EngineUnavailable:
        return None


_EMPTY_AUDIO: npt.NDArray[np.int16] = np.zeros(0, dtype=np.int16)


def _empty(plan: SpeechLayout) -> SynthResult:
    timing = SpeechTiming((), (), {m.name: 0.0 for m in plan.markers}, 0.0)
    return SynthResult(timing, _EMPTY_AUDIO, 0, (EMPTY_WARNING,))


def synthesize_markup(
    markup: Markup,
    settings: VoiceSettings | None = None,
    *,
    cache: SpeechCache | Literal["default"] | None = "default",
) -> SynthResult:
    """Speak a voice-text; `cache=None` synthesises without keeping (or reading) a cache."""
    result = _speak(markup, settings, cache, synthesize=True)
    assert result is not None
    return result


def cached_markup(
    markup: Markup,
    settings: VoiceSettings | None = None,
    *,
    cache: SpeechCache | Literal["default"] = "default",
) -> SynthResult | None:
    """What `synthesize_markup` would give, if it needs no synthesis (the line is cached, empty,
    or there is no engine to speak it); None when the engine would have to speak it."""
    return _speak(markup, settings, cache, synthesize=False)


def _speak(
    markup: Markup,
    settings: VoiceSettings | None,
    cache: SpeechCache | Literal["default"] | None,
    synthesize: bool,
) -> SynthResult | None:
    settings = settings or VoiceSettings()
    plan = layout(markup)
    if not plan.words:
        return _empty(plan)
    doc = markup_to_ssml(markup)
    engine = available_engine()
    if engine is None:
        timing = estimate_timing(markup, settings.rate_wpm)
        warnings = (*_no_engine_notice(), *doc.warnings)
        return SynthResult(timing, _EMPTY_AUDIO, 0, warnings)
    engine.find_voice(settings.voice)  # a voice that is not installed fails before the cache
    store = SpeechCache() if cache == "default" else cache
    key = SpeechCache.key(doc.text, settings, engine.source)
    if store is not None and (hit := store.load(key)) is not None:
        return hit
    if not synthesize:
        return None
    out = engine.synthesize(
        doc.text, settings.voice, settings.rate_wpm, settings.pitch, settings.volume
    )
    timing, notes = timing_from_events(doc, plan, out, engine.source)
    result = SynthResult(timing, out.samples, out.sample_rate, (*doc.warnings, *notes))
    return store.store(key, result) if store is not None else result


@dataclass
class _Pool:
    lock: threading.Lock = field(default_factory=threading.Lock)
    executor: concurrent.futures.ThreadPoolExecutor | None = None

    def get(self) -> concurrent.futures.ThreadPoolExecutor:
        with self.lock:
            if self.executor is None:
                self.executor = concurrent.futures.ThreadPoolExecutor(
                    max_workers=2, thread_name_prefix="studio-speech"
                )
            return self.executor


_pool = _Pool()


def synthesize_async(
    markup: Markup,
    settings: VoiceSettings | None = None,
    *,
    cache: SpeechCache | Literal["default"] | None = "default",
) -> concurrent.futures.Future[SynthResult]:
    """`synthesize_markup` on a worker thread (eSpeak's lock keeps one synthesis at a time)."""
    return _pool.get().submit(synthesize_markup, markup, settings, cache=cache)
