"""Composer benchmark: a 100-sentence story composes without synthesis (goal < 1 s), and one
sentence with speech is ready to play, synthesised and lip-synced (goal < 0.3 s).

The baseline, measured in the same run, composes the story the naive way: sentence by sentence,
re-composing the whole text so far each time (what a composer box that re-parses on every
sentence would do). Prints one JSON object.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from studio.cli.compose_cmd import _speak, synthesised_length
from studio.composer.compose import compose
from studio.model.project import Project

_STORY = [
    "John waved while he walked to the door.",
    "Mary sat down and then she nodded.",
    "John jumped twice.",
    "Nancy picked up the cup and drank.",
    "Mary walked into the house after John knocked on the door three times.",
    "John and Mary bowed at the same time.",
    "Nancy clapped happily.",
    "John slept for hours.",
    "Mary looked around sadly.",
    "Nancy gave John a loaf of bread.",
]
STORY = " ".join(_STORY[i % len(_STORY)] for i in range(100))
GOAL_STORY_S, GOAL_SPEECH_S = 1.0, 0.3


def _best(fn: object, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()  # type: ignore[operator]
        times.append(time.perf_counter() - t0)
    return min(times)


def story() -> None:
    p = Project()
    compose(STORY, p).macro.do(p)


def baseline() -> None:
    sentences = [_STORY[i % len(_STORY)] for i in range(100)]
    for n in range(1, len(sentences) + 1, 10):
        p = Project()
        compose(" ".join(sentences[:n]), p).macro.do(p)


def one_line_with_speech(folder: Path) -> None:
    p = Project()
    comp = compose('John said "Hello world!" happily.', p, speech_length=synthesised_length)
    comp.macro.do(p)
    _speak(p, folder / "one.eml")


def main() -> None:
    story()  # warm the lexicon and library caches
    with tempfile.TemporaryDirectory() as tmp, tempfile.TemporaryDirectory() as cache:
        # A cold line: nothing in the speech cache yet (synthesis, lip-sync, WAV write).
        os.environ["XDG_CACHE_HOME"] = cache
        t0 = time.perf_counter()
        one_line_with_speech(Path(tmp))
        cold_s = time.perf_counter() - t0
        speech_s = _best(lambda: one_line_with_speech(Path(tmp)))  # the same line, cached
    story_s = _best(story)
    base_s = _best(baseline, repeat=1)
    print(
        json.dumps(
            {
                "story_sentences": 100,
                "story_s": round(story_s, 4),
                "story_goal_s": GOAL_STORY_S,
                "story_ok": story_s < GOAL_STORY_S,
                "baseline_recompose_every_10th_sentence_s": round(base_s, 4),
                "speedup_vs_baseline": round(base_s / story_s, 1),
                "one_sentence_with_speech_cold_s": round(cold_s, 4),
                "one_sentence_with_speech_cached_s": round(speech_s, 4),
                "speech_goal_s": GOAL_SPEECH_S,
                "speech_ok": cold_s < GOAL_SPEECH_S,
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
