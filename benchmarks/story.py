"""Story benchmark (issue 14): a 30-sentence story with three characters — entering, sitting,
talking with feelings, giving, leaving — composed on the scene state with speech (eSpeak NG
timings, lip-sync, WAV files) must take under 1 s.

The baseline, measured in the same run, is the way the studio composed a story before: sentence
by sentence, each one its own compose call and undo step on the growing project (as typed into
the composer box one at a time), with the same speech at the end. Prints one JSON object.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from benchmarks.composer import _best
from studio.cli.compose_cmd import _speak, synthesised_length
from studio.composer.compose import compose
from studio.model.project import Project

SENTENCES = [
    "Anna walked into the kitchen and sat down on the chair.",
    "Tom came in.",
    "He waved at her and smiled.",
    '"Good morning, Anna!" he said cheerfully.',
    'She looked at him angrily and said "You ate my cake!"',
    "Tom was afraid.",
    '"I am sorry," he said sadly.',
    "Anna laughed.",
    "Lucy came in.",
    '"What is going on?" she asked.',
    "Tom shrugged.",
    "Anna stood up.",
    "She walked to Lucy and hugged her.",
    '"Tom ate my cake," she said.',
    "Lucy frowned.",
    '"That is not nice, Tom," she said.',
    "Tom nodded sadly.",
    "He walked to the table and picked up the cup.",
    "He gave Anna the cup.",
    "She drank and smiled.",
    '"Thank you," she said happily.',
    "Lucy sat down on the chair.",
    "Tom sat down next to her.",
    '"Shall we bake a new cake?" Lucy asked.',
    '"Yes!" Anna replied.',
    "Tom jumped happily.",
    "Anna laughed and clapped.",
    "Lucy stood up.",
    "Tom and Lucy walked out.",
    "Anna waved.",
]
STORY = " ".join(SENTENCES)
GOAL_S = 1.0


def whole(folder: Path) -> Project:
    p = Project()
    compose(STORY, p, speech_length=synthesised_length).macro.do(p)
    _speak(p, folder / "story.eml")
    return p


def sentence_by_sentence(folder: Path) -> Project:
    p = Project()
    for sentence in SENTENCES:
        compose(sentence, p, speech_length=synthesised_length).macro.do(p)
    _speak(p, folder / "one_by_one.eml")
    return p


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp, tempfile.TemporaryDirectory() as cache:
        os.environ["XDG_CACHE_HOME"] = cache
        folder = Path(tmp)
        t0 = time.perf_counter()
        p = whole(folder)  # cold: every line synthesised for the first time
        cold_s = time.perf_counter() - t0
        story_s = _best(lambda: whole(folder))
        base_s = _best(lambda: sentence_by_sentence(folder))
        problems = compose(STORY, Project()).problems
    print(
        json.dumps(
            {
                "sentences": len(SENTENCES),
                "characters": len(p.characters),
                "clips": sum(len(t.clips) for t in p.tracks),
                "story_with_speech_cold_s": round(cold_s, 4),
                "story_with_speech_s": round(story_s, 4),
                "goal_s": GOAL_S,
                "ok": cold_s < GOAL_S and story_s < GOAL_S,
                "baseline_sentence_by_sentence_s": round(base_s, 4),
                "speedup_vs_baseline": round(base_s / story_s, 2),
                "not_understood": problems,
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
