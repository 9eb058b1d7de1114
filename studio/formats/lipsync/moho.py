"""Reading a MOHO switch file (.dat): "MohoSwitch1", then "FRAME MOUTH" lines, frames counted
from 1 at a frame rate the file does not say (24 unless told), mouths in Preston Blair's or
Rhubarb's names. (The studio writes them with studio.formats.moho_export.)"""

from __future__ import annotations

from pathlib import Path

from studio.core.errors import InputError
from studio.formats.lipsync.mouths import Cue, cues_from_starts

HOLD_LAST_S = 0.5
"""How long the last switch is held: the file has no end of its own."""


def read(path: Path, fps: float = 24.0) -> list[Cue]:
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    if not lines or lines[0].strip() != "MohoSwitch1":
        raise InputError.at(str(path), 1, 1, "not a MOHO switch file (no MohoSwitch1 line)")
    starts: list[tuple[float, str]] = []
    for number, raw in enumerate(lines[1:], 2):
        if not raw.strip():
            continue
        fields = raw.split()
        try:
            frame, mouth = int(fields[0]), fields[1]
        except (ValueError, IndexError):
            raise InputError.at(str(path), number, 1, "expected FRAME MOUTH") from None
        starts.append(((frame - 1) / fps, mouth))
    end_s = max((t for t, _ in starts), default=0.0) + HOLD_LAST_S
    return cues_from_starts(starts, end_s)
