"""Mouth cues, and how the peers' mouth shapes meet the studio's phonemes and viseme sets.

A cue is one mouth shape from a time to the next cue. Reading, each foreign mouth stands for a
phoneme that shows it (Preston Blair's `MBP` is M, Rhubarb's `D` is AA), so an imported file
becomes a phoneme timing and fills the viseme lane through the same co-articulation as speech
does, in whichever viseme set the project uses. Writing, each phoneme shows the Rhubarb mouth
its chart gives it (Preston Blair's comes from studio.face.visemes).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from studio.model.speech_timing import SILENCE, SpeechTiming, TimedUnit

PRESTON_BLAIR_PHONEME = {
    "AI": "AA", "E": "EH", "O": "AO", "U": "UW", "etc": "T", "L": "L", "WQ": "W",
    "MBP": "M", "FV": "F", "rest": SILENCE,
}  # fmt: skip
"""Papagayo's and MOHO's Preston Blair mouths: the phoneme each stands for."""

RHUBARB_PHONEME = {
    "A": "M", "B": "T", "C": "EH", "D": "AA", "E": "AO", "F": "UW", "G": "F", "H": "L",
    "X": SILENCE,
}  # fmt: skip
"""Rhubarb's mouths A-H and X (idle): the phoneme each stands for."""

_RHUBARB_OF: dict[str, str] = {
    **dict.fromkeys(("M", "B", "P"), "A"),
    **dict.fromkeys(
        ("K", "S", "T", "D", "G", "N", "NG", "CH", "JH", "SH", "ZH", "Z", "TH", "DH", "Y", "HH",
         "IY", "IH"), "B"),
    **dict.fromkeys(("EH", "AE", "AH", "EY"), "C"),
    **dict.fromkeys(("AA", "AY", "AW"), "D"),
    **dict.fromkeys(("AO", "ER", "R", "OY"), "E"),
    **dict.fromkeys(("UW", "OW", "UH", "W"), "F"),
    **dict.fromkeys(("F", "V"), "G"),
    "L": "H",
    SILENCE: "X",
}  # fmt: skip
"""ARPAbet -> Rhubarb mouth, after Rhubarb's chart (B: most consonants and EE, C: EH AE, ...)."""


@dataclass(frozen=True)
class Cue:
    """A mouth shape from `start_s` to `end_s` (seconds from the file's start)."""

    start_s: float
    end_s: float
    mouth: str


def rhubarb_mouth(phoneme: str) -> str:
    return _RHUBARB_OF.get(phoneme.upper().rstrip("012"), "B")


def phoneme_of(mouth: str) -> str | None:
    """The phoneme a Preston Blair or Rhubarb mouth stands for (case-insensitively for Preston
    Blair's names), None for a mouth neither chart has."""
    if mouth in RHUBARB_PHONEME:
        return RHUBARB_PHONEME[mouth]
    for name, phoneme in PRESTON_BLAIR_PHONEME.items():
        if name.lower() == mouth.lower():
            return phoneme
    return None


def cues_from_starts(starts: Sequence[tuple[float, str]], end_s: float) -> list[Cue]:
    """Cues from (time, mouth) changes, each lasting to the next change (the last to `end_s`)."""
    ordered = sorted(starts, key=lambda s: s[0])
    out = []
    for i, (t, mouth) in enumerate(ordered):
        until = ordered[i + 1][0] if i + 1 < len(ordered) else max(end_s, t)
        if until > t:
            out.append(Cue(t, until, mouth))
    return out


def timing_of(
    cues: Sequence[Cue], words: Sequence[TimedUnit] = (), source: str = ""
) -> tuple[SpeechTiming, list[str]]:
    """The phoneme timing the cues stand for (unknown mouths are rest, with a warning)."""
    phonemes: list[TimedUnit] = []
    unknown: set[str] = set()
    for c in cues:
        phoneme = phoneme_of(c.mouth)
        if phoneme is None:
            unknown.add(c.mouth)
            phoneme = SILENCE
        if phonemes and phonemes[-1].text == phoneme and phonemes[-1].end_s >= c.start_s:
            phonemes[-1] = TimedUnit(phoneme, phonemes[-1].start_s, c.end_s)
        else:
            phonemes.append(TimedUnit(phoneme, c.start_s, c.end_s))
    duration_s = max([c.end_s for c in cues] + [w.end_s for w in words] + [0.0])
    warnings = [f"unknown mouth shape {m!r}: shown as rest" for m in sorted(unknown)]
    timing = SpeechTiming(tuple(words), tuple(phonemes), {}, duration_s, source=source)
    return timing, warnings


def rhubarb_cues(phonemes: Sequence[TimedUnit], end_s: float) -> list[Cue]:
    """Rhubarb cues of a phoneme timing (neighbours with one mouth merged), X before and after."""
    starts: list[tuple[float, str]] = [(0.0, "X")]
    for p in phonemes:
        mouth = rhubarb_mouth(p.text)
        if p.start_s <= starts[-1][0] + 1e-9:
            starts[-1] = (starts[-1][0], mouth)
        elif mouth != starts[-1][1]:
            starts.append((p.start_s, mouth))
    last = max([p.end_s for p in phonemes] + [0.0])
    if starts[-1][1] != "X" and last < end_s:
        starts.append((last, "X"))
    return cues_from_starts(starts, end_s)
