"""Benchmark of speech synthesis with timings: prints figures against a baseline measured in the
same run, eSpeak NG alone speaking the same text as plain text (no SSML, no events kept).

    .venv/bin/python -m benchmarks.speech

The studio's whole path for a line of about a minute: SABLE markup → SSML with word marks,
eSpeak NG with phoneme events, events → words/phonemes/markers, WAV + timing JSON written to a
(fresh, temporary) cache. Goal: more than 100× real time.
"""

from __future__ import annotations

import json
import random
import statistics
import tempfile
import time
from pathlib import Path

from studio.model.markup import Markup, MarkupElement, MarkupNode
from studio.speech.espeak import EngineUnavailable, EspeakEngine
from studio.speech.synthesis import SpeechCache, VoiceSettings, synthesize_markup

SUBJECTS = ("the director", "a tall stranger", "my old friend", "the small robot", "everyone here")
VERBS = ("quietly walked toward", "pointed at", "waved to", "looked across", "smiled at")
OBJECTS = ("the bright window", "an empty stage", "the three lanterns", "a distant harbour")
ENDINGS = ("before the music stopped", "while the lights dimmed", "at half past seven", "again")
REPEATS = 5


def long_text(words: int = 172, seed: int = 7) -> str:
    """About a minute of English at 175 words a minute, the same every run."""
    rng = random.Random(seed)
    sentences: list[str] = []
    count = 0
    while count < words:
        s = f"{rng.choice(SUBJECTS)} {rng.choice(VERBS)} {rng.choice(OBJECTS)} {rng.choice(ENDINGS)}"
        sentences.append(s[0].upper() + s[1:] + rng.choice((".", ",", "!", "?")))
        count += len(s.split())
    return " ".join(sentences)


def long_markup(text: str) -> Markup:
    """The text with an emphasis and a marker every tenth word, as a composed line would have."""
    nodes: list[MarkupNode] = []
    for i, word in enumerate(text.split()):
        if i % 10 == 5:
            nodes.append(MarkupElement("tm", (("name", f"m{i}"), ("event", "onStart"))))
            nodes.append(MarkupElement("emph", (), (word,)))
        else:
            nodes.append(word)
    return Markup(tuple(nodes))


def main() -> None:
    try:
        engine = EspeakEngine.get()
    except EngineUnavailable as exc:
        print(json.dumps({"error": str(exc)}))
        return
    text = long_text()
    markup = long_markup(text)
    settings = VoiceSettings()
    whole: list[float] = []
    alone: list[float] = []
    speech_s = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(REPEATS):
            t0 = time.perf_counter()
            result = synthesize_markup(markup, settings, cache=SpeechCache(Path(tmp) / str(rep)))
            whole.append(time.perf_counter() - t0)
            speech_s = result.timing.duration_s
            t0 = time.perf_counter()
            samples = engine.synthesize_plain(text, settings.voice)
            alone.append(time.perf_counter() - t0)
    plain_s = samples / engine.sample_rate
    whole_s, alone_s = statistics.median(whole), statistics.median(alone)
    report = {
        "engine": engine.source,
        "words": len(text.split()),
        "speech_s": round(speech_s, 2),
        "whole_path_wall_s": round(whole_s, 4),
        "whole_path_realtime_factor": round(speech_s / whole_s, 1),
        "espeak_alone_speech_s": round(plain_s, 2),
        "espeak_alone_wall_s": round(alone_s, 4),
        "espeak_alone_realtime_factor": round(plain_s / alone_s, 1),
        "overhead_vs_espeak_alone": round(whole_s / alone_s, 2),
        "goal_realtime_factor": 100,
        "goal_met": speech_s / whole_s > 100,
        "repeats": REPEATS,
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
