"""When a line of speech says what: words, phonemes and time markers, in seconds from its start.

Made by studio.speech (eSpeak NG's synthesis events, or the pronouncing dictionary when no TTS
engine is present) and used by the schedule, lip-sync and exports. Phonemes are ARPAbet symbols
without stress (`HH AH L OW`), the inventory of the CMU pronouncing dictionary, with `SIL` for
pauses, so one viseme table serves every source.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

ARPABET = (
    "AA", "AE", "AH", "AO", "AW", "AY", "B", "CH", "D", "DH", "EH", "ER", "EY", "F", "G", "HH",
    "IH", "IY", "JH", "K", "L", "M", "N", "NG", "OW", "OY", "P", "R", "S", "SH", "T", "TH", "UH",
    "UW", "V", "W", "Y", "Z", "ZH",
)  # fmt: skip
"""The 39 phonemes of the CMU pronouncing dictionary."""
SILENCE = "SIL"


@dataclass(frozen=True)
class TimedUnit:
    """A word or a phoneme, `start_s`..`end_s` seconds from the start of its speech clip."""

    text: str
    start_s: float
    end_s: float


@dataclass(frozen=True)
class SpeechTiming:
    """The timing of one speech clip's line."""

    words: tuple[TimedUnit, ...]
    phonemes: tuple[TimedUnit, ...]
    marks: Mapping[str, float] = field(default_factory=dict)
    duration_s: float = 0.0
    audio: str | None = None
    """The WAV file (path relative to the project file), or None when there is no audio."""
    estimated: bool = False
    """True when no TTS engine made it (dictionary timings, no audio)."""
    source: str = ""
    """What made it: "espeak-ng 1.51", "cmudict", ..."""
