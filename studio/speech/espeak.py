"""eSpeak NG through ctypes (the library pyttsx3's espeak driver loads): samples and timed events.

eSpeak is a process-wide C library with one synthesis callback, so there is one `EspeakEngine`
per process and a lock serialises its calls. It is initialised once for synchronous output with
phoneme events: its callback receives the samples and the word, phoneme and `<mark>` events with
their sample positions. pyttsx3's own `espeak_Initialize` would undo that, so the studio does not
speak through pyttsx3's espeak driver in the same process.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import threading
from ctypes import CFUNCTYPE, POINTER, Structure, Union, c_char, c_char_p, c_int, c_short
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from studio.core.errors import StudioError, UsageError

EVENT_LIST_TERMINATED = 0
EVENT_WORD = 1
EVENT_SENTENCE = 2
EVENT_MARK = 3
EVENT_PLAY = 4
EVENT_END = 5
EVENT_MSG_TERMINATED = 6
EVENT_PHONEME = 7
EVENT_SAMPLERATE = 8

_AUDIO_OUTPUT_SYNCHRONOUS = 2
_INITIALIZE_PHONEME_EVENTS = 0x0001
_CHARS_UTF8 = 1
_SSML = 0x10
_POS_CHARACTER = 1
_BUFFER_MS = 200
_PARAM_RATE, _PARAM_VOLUME, _PARAM_PITCH = 1, 2, 3


class _EventId(Union):
    # pyttsx3's union lacks `string`, which is where phoneme events put the phoneme's name.
    _fields_ = (("number", c_int), ("name", c_char_p), ("string", c_char * 8))


class _Event(Structure):
    _fields_ = (
        ("type", c_int),
        ("unique_identifier", ctypes.c_uint),
        ("text_position", c_int),
        ("length", c_int),
        ("audio_position", c_int),
        ("sample", c_int),
        ("user_data", ctypes.c_void_p),
        ("id", _EventId),
    )


class _Voice(Structure):
    _fields_ = (
        ("name", c_char_p),
        ("languages", c_char_p),
        ("identifier", c_char_p),
        ("gender", ctypes.c_ubyte),
        ("age", ctypes.c_ubyte),
        ("variant", ctypes.c_ubyte),
        ("xx1", ctypes.c_ubyte),
        ("score", c_int),
        ("spare", ctypes.c_void_p),
    )


_Callback = CFUNCTYPE(c_int, POINTER(c_short), c_int, POINTER(_Event))


class EngineUnavailable(StudioError):
    """No eSpeak NG library on this machine (or it would not start)."""


class SynthesisError(StudioError):
    """eSpeak NG refused a text."""


@dataclass(frozen=True)
class EspeakEvent:
    """One synthesis event: `sample` is its position in the audio; `name` a phoneme or mark."""

    kind: int
    sample: int
    text_position: int
    length: int
    name: str = ""
    number: int = 0


@dataclass(frozen=True)
class VoiceInfo:
    identifier: str
    """The voice file, e.g. "gmw/en-US": what `synthesize` selects."""
    name: str
    language: str
    gender: str

    @property
    def short_name(self) -> str:
        return self.identifier.rsplit("/", 1)[-1]


@dataclass(frozen=True)
class SynthOutput:
    samples: npt.NDArray[np.int16]
    sample_rate: int
    events: tuple[EspeakEvent, ...]


def _pyttsx3_dll() -> ctypes.CDLL | None:
    """The handle pyttsx3's espeak driver has loaded, where it found the library."""
    try:
        from pyttsx3.drivers import _espeak
    except Exception:  # pyttsx3 raises RuntimeError (or worse) where eSpeak is missing
        return None
    dll = getattr(_espeak, "dll", None)
    return dll if isinstance(dll, ctypes.CDLL) else None


def _load_library() -> ctypes.CDLL:
    dll = _pyttsx3_dll()
    if dll is not None:
        return dll
    path = ctypes.util.find_library("espeak-ng") or "libespeak-ng.so.1"
    try:
        return ctypes.CDLL(path)
    except OSError as exc:
        raise EngineUnavailable(f"eSpeak NG is not installed ({exc})") from exc


def _proto(dll: ctypes.CDLL, name: str, restype: Any, *argtypes: Any) -> Any:
    # Our own prototypes: attributes set on dll.<name> would be shared with pyttsx3's.
    return CFUNCTYPE(restype, *argtypes)((name, dll))


def _gender(code: int) -> str:
    return {1: "male", 2: "female"}.get(code, "")


class EspeakEngine:
    """The process's eSpeak NG: `synthesize` SSML into samples and timed events."""

    _instance: ClassVar[EspeakEngine | None] = None
    _instance_lock: ClassVar[threading.Lock] = threading.Lock()

    @classmethod
    def get(cls) -> EspeakEngine:
        """The engine, started on first use; EngineUnavailable where there is none."""
        with cls._instance_lock:
            if cls._instance is None:
                cls._instance = cls(_load_library())
            return cls._instance

    def __init__(self, dll: ctypes.CDLL) -> None:
        self._lock = threading.Lock()
        self._dll = dll
        init = _proto(dll, "espeak_Initialize", c_int, c_int, c_int, c_char_p, c_int)
        rate = init(_AUDIO_OUTPUT_SYNCHRONOUS, _BUFFER_MS, None, _INITIALIZE_PHONEME_EVENTS)
        if rate <= 0:
            raise EngineUnavailable("eSpeak NG would not start (espeak_Initialize failed)")
        self.sample_rate: int = rate
        info = _proto(dll, "espeak_Info", c_char_p, ctypes.c_void_p)
        self.version: str = (info(None) or b"?").decode()
        self._synth = _proto(
            dll, "espeak_Synth", c_int, c_char_p, ctypes.c_size_t, ctypes.c_uint, c_int,
            ctypes.c_uint, ctypes.c_uint, POINTER(ctypes.c_uint), ctypes.c_void_p,
        )  # fmt: skip
        self._set_voice = _proto(dll, "espeak_SetVoiceByName", c_int, c_char_p)
        self._set_param = _proto(dll, "espeak_SetParameter", c_int, c_int, c_int, c_int)
        self._list = _proto(dll, "espeak_ListVoices", POINTER(POINTER(_Voice)), POINTER(_Voice))
        self._chunks: list[bytes] = []
        self._events: list[EspeakEvent] = []
        self._callback = _Callback(self._on_synth)  # kept alive as long as the engine
        _proto(dll, "espeak_SetSynthCallback", None, _Callback)(self._callback)
        self._voices: tuple[VoiceInfo, ...] | None = None
        self._keep_events = True

    @property
    def source(self) -> str:
        return f"espeak-ng {self.version}"

    def _on_synth(self, wav: Any, count: int, events: Any) -> int:
        if wav and count > 0:
            self._chunks.append(ctypes.string_at(wav, count * 2))
        i = 0
        while self._keep_events and events[i].type != EVENT_LIST_TERMINATED:
            self._events.append(_read_event(events[i]))
            i += 1
        return 0

    def list_voices(self) -> tuple[VoiceInfo, ...]:
        """The installed voices eSpeak can speak with (MBROLA voices and variants aside)."""
        with self._lock:
            if self._voices is None:
                found: list[VoiceInfo] = []
                table = self._list(None)
                i = 0
                while table[i]:
                    v = table[i][0]
                    lang = (v.languages or b"")[1:].decode(errors="replace")
                    found.append(
                        VoiceInfo(v.identifier.decode(), v.name.decode(), lang, _gender(v.gender))
                    )
                    i += 1
                self._voices = tuple(sorted(found, key=lambda x: x.language))
            return self._voices

    def find_voice(self, voice: str) -> VoiceInfo:
        """The voice named `voice` (identifier, file name, name or language), or UsageError."""
        wanted = voice.strip().lower()
        voices = self.list_voices()
        for key in ("identifier", "short_name", "language", "name"):
            for v in voices:
                value = str(getattr(v, key)).lower()
                if value == wanted or (key == "name" and value.replace(" ", "_") == wanted):
                    return v
        listing = ", ".join(f"{v.language} ({v.name})" for v in voices)
        raise UsageError(f"voice {voice!r} is not installed; installed voices: {listing}")

    def synthesize(
        self, ssml: str, voice: str = "en", rate_wpm: int = 175, pitch: int = 50, volume: int = 100
    ) -> SynthOutput:
        """Speak SSML: the int16 samples, their rate in Hz, and the events in audio order."""
        chosen = self.find_voice(voice)
        data = ssml.encode("utf-8")
        with self._lock:
            if self._set_voice(chosen.identifier.encode()) != 0:
                raise UsageError(f"eSpeak NG could not select voice {voice!r}")
            self._set_param(_PARAM_RATE, int(rate_wpm), 0)
            self._set_param(_PARAM_PITCH, int(pitch), 0)
            self._set_param(_PARAM_VOLUME, int(volume), 0)
            self._chunks, self._events = [], []
            flags = _CHARS_UTF8 | _SSML
            status = self._synth(data, len(data) + 1, 0, _POS_CHARACTER, 0, flags, None, None)
            chunks, events = self._chunks, self._events
            self._chunks, self._events = [], []
        if status != 0:
            raise SynthesisError(f"eSpeak NG could not synthesise the text (error {status})")
        samples = np.frombuffer(b"".join(chunks), dtype=np.int16).copy()
        return SynthOutput(samples, self.sample_rate, tuple(events))

    def synthesize_plain(self, text: str, voice: str = "en") -> int:
        """Speak plain text with no SSML, keeping only the sample count (a benchmark baseline)."""
        chosen = self.find_voice(voice)
        data = text.encode("utf-8")
        with self._lock:
            self._set_voice(chosen.identifier.encode())
            self._chunks, self._keep_events = [], False
            try:
                self._synth(data, len(data) + 1, 0, _POS_CHARACTER, 0, _CHARS_UTF8, None, None)
            finally:
                self._keep_events = True
            count = sum(len(c) for c in self._chunks) // 2
            self._chunks = []
        return count


def _read_event(ev: Any) -> EspeakEvent:
    name = ""
    number = 0
    if ev.type == EVENT_PHONEME:
        name = ev.id.string.decode("ascii", errors="replace")
    elif ev.type == EVENT_MARK:
        name = (ev.id.name or b"").decode("utf-8", errors="replace")
    else:
        number = ev.id.number
    return EspeakEvent(ev.type, ev.sample, ev.text_position, ev.length, name, number)
