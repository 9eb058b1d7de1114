"""`studio voice`: a recorded take (or a Papagayo/Rhubarb/MOHO lip-sync file) on a character's
speech and viseme lanes, saved in place."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from studio.core.errors import UsageError
from studio.formats import eml
from studio.model.kinds import TrackKind
from studio.model.project import Project


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "voice",
        help="put a recorded take on a character's speech lane, aligned to its text",
        description="Copies TAKE (WAV, FLAC or OGG; any rate, mono or stereo) into"
        " FILE.assets/ as a mono WAV, aligns --text to it with PocketSphinx (recognises it"
        " when there is no text), and fills the character's viseme lane. With --lipsync,"
        " imports a Papagayo .pgo, Rhubarb .tsv/.json/.xml or MOHO .dat file instead.",
    )
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("--character", required=True, metavar="NAME")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--audio", metavar="TAKE.wav")
    source.add_argument("--lipsync", metavar="FILE", help=".pgo, .tsv, .json, .xml or .dat")
    p.add_argument("--text", metavar="TEXT", help="what the take says")
    p.add_argument("--at", type=float, metavar="T", help="seconds (default: after the last line)")
    p.add_argument("--fps", type=float, default=24.0, help="frame rate of a .dat (default 24)")
    p.set_defaults(run=cmd_voice)


def _load(path: Path) -> Project:
    if path.exists():
        return eml.read(path).project
    if not path.parent.is_dir():
        raise UsageError(f"cannot create {path}: the folder {path.parent} does not exist")
    return Project(title=path.stem)


def cmd_voice(args: argparse.Namespace) -> int:
    path = Path(args.file)
    project = _load(path)
    if args.lipsync:
        from studio.formats.lipsync.place import import_lipsync

        placed = import_lipsync(project, Path(args.lipsync), args.character, args.at, args.fps)
        placed.macro.do(project)
        summary = f"imported {placed.cues} mouth cues from {args.lipsync}"
        warnings: tuple[str, ...] = placed.warnings
    else:
        from studio.speech.voice import voice_commands

        line = voice_commands(project, path, args.character, Path(args.audio), args.text, args.at)
        line.macro.do(project)
        words = len(line.alignment.words)
        how = {"forced": "aligned", "recognised": "recognised", "even": "estimated (not aligned)"}
        summary = (
            f"added {line.clip_id} ({line.alignment.duration_s:.2f} s, {words} words"
            f" {how.get(line.alignment.method, line.alignment.method)}), wrote {line.wav}"
        )
        warnings = line.warnings
    try:
        eml.write(project, path)
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror}") from None
    for w in warnings:
        print(f"{path}: warning: {w}", file=sys.stderr)
    keys = sum(len(t.keys) for t in project.tracks if t.kind is TrackKind.VISEME)
    print(f"{path}: {summary}; {keys} viseme keys")
    return 0
