"""A project read from its EML file with its speech synthesised (through the speech cache) and
its times resolved, and the evaluator that poses it: what every command and export starts from.
"""

from __future__ import annotations

from pathlib import Path

from studio.engine.evaluate import Evaluator
from studio.formats import eml
from studio.formats.eml.reader import LoadResult
from studio.gesture.player import GesturePlayer
from studio.model.schedule import Schedule, resolve
from studio.speech.project_speech import ProjectSpeech, speak_project, timings_of


def load_spoken(path: str | Path) -> tuple[LoadResult, ProjectSpeech, Schedule]:
    """A project with its speech synthesised (through the cache) and its times resolved."""
    result = eml.read(path)
    speech = speak_project(result.project)
    schedule = resolve(result.project, timings_of(result.project, speech))
    return result, speech, schedule


def evaluator_for(result: LoadResult, schedule: Schedule | None = None) -> Evaluator:
    """The evaluator of a loaded project, gesture keys included."""
    schedule = schedule or resolve(result.project)
    player = GesturePlayer(result.project, schedule)
    return Evaluator(result.project, result.library, schedule, procedural=player)
