"""`studio compose`: natural language to timeline (SPEC.md), through studio.composer and the
composition path the window shares (studio.speech.compose_speech)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from studio.cli.engine_cmds import speak_into
from studio.composer.compose import compose
from studio.core.files import writing
from studio.formats import eml
from studio.model.project import Project
from studio.model.schedule import resolve
from studio.speech.compose_speech import compose_spoken, synthesised_length
from studio.speech.project_speech import speak_project, timings_of

EXIT_OK, EXIT_NOTHING = 0, 2

__all__ = ["cmd_compose", "synthesised_length"]


def _speak(project: Project, out: Path) -> None:
    """Speak, keep the relations and lip-sync every line of `project` in place, WAVs beside
    `out` (the benchmarks time this step on its own)."""
    speech = speak_project(project)
    speak_into(project, out, speech, resolve(project, timings_of(project, speech)))
    for w in speech.warnings:
        print(f"{out}: warning: {w}", file=sys.stderr)


def cmd_compose(args: argparse.Namespace) -> int:
    out = Path(args.out)
    project = eml.read(args.into).project if args.into else Project(title=out.stem)
    with writing(out):  # the lines' WAVs go beside `out`
        result = compose_spoken(
            args.text,
            project,
            compose,
            at_s=args.at,
            narrate=args.narrate,
            speech=not args.no_speech,
            audio_path=out,
        )
    composition = result.composition
    for line in composition.understood:
        print(f"understood: {line}")
    for line in composition.problems:
        print(f"studio compose: {line}", file=sys.stderr)
    if composition.empty:
        print("studio compose: nothing in the text could be used", file=sys.stderr)
        return EXIT_NOTHING
    result.edit.do(project)
    for w in result.warnings:
        print(f"{out}: warning: {w}", file=sys.stderr)
    with writing(out):
        eml.write(project, out)
    print(f"{out}: composed {len(composition.clips)} clip(s)")
    return EXIT_OK
