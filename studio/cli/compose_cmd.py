"""`studio compose`: natural language to timeline (SPEC.md), through studio.composer."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from studio.cli.engine_cmds import speak_into
from studio.composer.compose import compose
from studio.core.errors import UsageError
from studio.formats import eml
from studio.model.markup import Markup
from studio.model.project import Character, Project
from studio.model.schedule import resolve
from studio.speech.project_speech import speak_project, timings_of, voice_of
from studio.speech.synthesis import synthesize_markup

EXIT_OK, EXIT_NOTHING = 0, 2


def synthesised_length(markup: Markup, character: Character) -> float:
    """A line's real length, synthesised through the cache (so `speak` later reuses it)."""
    return synthesize_markup(markup, voice_of(character)).timing.duration_s


def _speak(project: Project, out: Path) -> None:
    speech = speak_project(project)
    speak_into(project, out, speech, resolve(project, timings_of(project, speech)))
    for w in speech.warnings:
        print(f"{out}: warning: {w}", file=sys.stderr)


def cmd_compose(args: argparse.Namespace) -> int:
    out = Path(args.out)
    project = eml.read(args.into).project if args.into else Project(title=out.stem)
    speech = not args.no_speech
    composition = compose(
        args.text,
        project,
        at_s=args.at,
        narrate=args.narrate,
        speech_length=synthesised_length if speech else None,
    )
    for line in composition.understood:
        print(f"understood: {line}")
    for line in composition.problems:
        print(f"studio compose: {line}", file=sys.stderr)
    if composition.empty:
        print("studio compose: nothing in the text could be used", file=sys.stderr)
        return EXIT_NOTHING
    composition.macro.do(project)
    if speech:
        _speak(project, out)
    try:
        eml.write(project, out)
    except OSError as e:
        raise UsageError(f"cannot write {out}: {e.strerror}") from None
    print(f"{out}: composed {len(composition.clips)} clip(s)")
    return EXIT_OK
