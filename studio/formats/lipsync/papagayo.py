"""Reading a Papagayo-NG project (.pgo, "lipsync version 1"): the sound file, frame rate and
length, then per voice its name, text, and phrases of words, each word with its first and last
frame and its phonemes as (frame, Preston Blair mouth); frames count from 0."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from studio.core.errors import InputError
from studio.formats.lipsync.mouths import Cue, cues_from_starts
from studio.model.speech_timing import TimedUnit


@dataclass
class PapagayoVoice:
    name: str
    text: str
    words: list[TimedUnit] = field(default_factory=list)
    mouths: list[tuple[float, str]] = field(default_factory=list)
    """(seconds, mouth) at each phoneme; rest where a word ends before the next begins."""


@dataclass
class PapagayoProject:
    sound: str
    fps: float
    duration_s: float
    voices: list[PapagayoVoice]

    def cues(self, voice: int = 0) -> list[Cue]:
        return cues_from_starts(self.voices[voice].mouths, self.duration_s)


class _Lines:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.lines = path.read_text(encoding="utf-8-sig").splitlines()
        self.at = 0

    def next(self) -> str:
        if self.at >= len(self.lines):
            raise InputError.at(str(self.path), self.at, 1, "the Papagayo file ends too soon")
        self.at += 1
        return self.lines[self.at - 1].strip()

    def number(self) -> int:
        text = self.next()
        try:
            return int(float(text))
        except ValueError:
            raise InputError.at(
                str(self.path), self.at, 1, f"expected a number, not {text!r}"
            ) from None

    def fields(self, count: int) -> list[str]:
        parts = self.next().split()
        if len(parts) < count:
            raise InputError.at(str(self.path), self.at, 1, f"expected {count} fields")
        return parts


def _voice(lines: _Lines, fps: float) -> PapagayoVoice:
    voice = PapagayoVoice(lines.next(), lines.next().replace("|", " "))
    for _ in range(lines.number()):  # phrases
        lines.next()  # the phrase's text
        lines.number(), lines.number()  # its frames: the words' own say the same
        for _ in range(lines.number()):
            parts = lines.fields(4)
            text, first, last, count = " ".join(parts[:-3]), *map(int, parts[-3:])
            voice.words.append(TimedUnit(text, first / fps, (last + 1) / fps))
            for _ in range(count):
                frame, mouth = lines.fields(2)[:2]
                voice.mouths.append((int(frame) / fps, mouth))
            voice.mouths.append(((last + 1) / fps, "rest"))
    # A word's closing rest gives way to the next word's first mouth on the same frame.
    latest: dict[float, str] = {}
    for t, mouth in voice.mouths:
        latest[t] = mouth if t not in latest or latest[t] == "rest" else latest[t]
    voice.mouths = sorted(latest.items())
    return voice


def read(path: Path) -> PapagayoProject:
    lines = _Lines(path)
    if lines.next() != "lipsync version 1":
        raise InputError.at(str(path), 1, 1, "not a Papagayo file (no 'lipsync version 1')")
    sound = lines.next()
    fps = float(lines.number())
    if fps <= 0:
        raise InputError.at(str(path), 3, 1, "the frame rate must be above 0")
    duration_s = lines.number() / fps
    voices = [_voice(lines, fps) for _ in range(lines.number())]
    return PapagayoProject(sound, fps, duration_s, voices)
