"""Rhubarb Lip Sync's output: TSV ("SECONDS<TAB>MOUTH" lines, the last one the recording's end),
XML (`rhubarbResult/mouthCues/mouthCue start= end=`) and JSON (`mouthCues: [{start, end,
value}]`), read as cues and written from them, as Rhubarb's README describes each format."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from lxml import etree

from studio.core.errors import InputError
from studio.formats.lipsync.mouths import Cue, cues_from_starts


def _fail(path: Path, line: int, message: str) -> InputError:
    return InputError.at(str(path), line, 1, message)


def read_tsv(path: Path) -> list[Cue]:
    starts: list[tuple[float, str]] = []
    for number, raw in enumerate(path.read_text(encoding="utf-8-sig").splitlines(), 1):
        if not raw.strip():
            continue
        fields = raw.split("\t")
        try:
            starts.append((float(fields[0]), fields[1].strip()))
        except (ValueError, IndexError):
            raise _fail(path, number, "expected SECONDS<TAB>MOUTH") from None
    if not starts:
        raise _fail(path, 1, "no mouth cues")
    # The last line only says where the recording ends.
    return cues_from_starts(starts[:-1], starts[-1][0]) if len(starts) > 1 else []


def read_json(path: Path) -> list[Cue]:
    try:
        data = json.loads(path.read_text(encoding="utf-8-sig"))
        return [Cue(float(c["start"]), float(c["end"]), str(c["value"])) for c in data["mouthCues"]]
    except json.JSONDecodeError as e:
        raise InputError.at(str(path), e.lineno, e.colno, e.msg) from None
    except (KeyError, TypeError, ValueError):
        raise _fail(path, 1, "not Rhubarb JSON (mouthCues with start, end, value)") from None


def read_xml(path: Path) -> list[Cue]:
    try:
        root = etree.parse(str(path)).getroot()
    except etree.XMLSyntaxError as e:
        raise _fail(path, int(e.lineno or 1), str(e.msg)) from None
    cues = []
    for el in root.iter("mouthCue"):
        try:
            cues.append(
                Cue(float(el.get("start", "")), float(el.get("end", "")), (el.text or "").strip())
            )
        except ValueError:
            line = el.sourceline if isinstance(el.sourceline, int) else 1
            raise _fail(path, line, "mouthCue needs start and end seconds") from None
    return cues


def read(path: Path) -> list[Cue]:
    """Rhubarb cues from a .tsv, .json or .xml file (by its extension)."""
    reader = {".tsv": read_tsv, ".txt": read_tsv, ".json": read_json, ".xml": read_xml}
    try:
        return reader[path.suffix.lower()](path)
    except KeyError:
        raise _fail(path, 1, "Rhubarb output is .tsv, .json or .xml") from None


def tsv(cues: Sequence[Cue], end_s: float) -> bytes:
    lines = [f"{c.start_s:.2f}\t{c.mouth}" for c in cues]
    lines.append(f"{end_s:.2f}\tX")
    return ("\n".join(lines) + "\n").encode("utf-8")


def json_bytes(cues: Sequence[Cue], end_s: float, sound_file: str = "") -> bytes:
    data = {
        "metadata": {"soundFile": sound_file, "duration": round(end_s, 2)},
        "mouthCues": [
            {"start": round(c.start_s, 2), "end": round(c.end_s, 2), "value": c.mouth} for c in cues
        ],
    }
    return (json.dumps(data, indent=2) + "\n").encode("utf-8")
