"""Speaking a project in two steps: what the cache already holds at once, the rest listed as
pending for a worker to speak, after which the project is fully timed without the engine."""

from __future__ import annotations

from pathlib import Path

from studio.formats import eml
from studio.speech.espeak import EspeakEngine
from studio.speech.project_speech import speak_lines, speak_project
from studio.speech.synthesis import SpeechCache

DIALOGUE = Path(__file__).resolve().parents[2] / "projects_example" / "dialogue.eml"


def test_pending_lines_are_spoken_by_speak_lines_then_come_from_the_cache(
    engine: EspeakEngine,
    cache: SpeechCache,
    engine_calls: list[str],
) -> None:
    project = eml.read(DIALOGUE).project
    first = speak_project(project, cache, cached_only=True)
    assert first.results == {} and len(first.pending) >= 2 and engine_calls == []
    assert speak_lines(first.pending, cache) == len(first.pending)
    spoken = len(engine_calls)
    assert spoken == len(first.pending)
    again = speak_project(project, cache, cached_only=True)
    assert not again.pending and set(again.results) == set(first.pending)
    full = speak_project(project, cache)
    assert len(engine_calls) == spoken  # nothing more for the engine to say
    assert {c: r.timing.duration_s for c, r in full.results.items()} == {
        c: r.timing.duration_s for c, r in again.results.items()
    }


def test_speak_lines_stops_when_cancelled(
    engine: EspeakEngine,
    cache: SpeechCache,
    engine_calls: list[str],
) -> None:
    project = eml.read(DIALOGUE).project
    pending = speak_project(project, cache, cached_only=True).pending
    assert speak_lines(pending, cache, cancelled=lambda: True) == 0
    assert engine_calls == []
