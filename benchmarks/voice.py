"""Benchmark of recorded-voice alignment against the truth, and against an even-spread baseline
from the same run.

    .venv/bin/python -m benchmarks.voice

Test takes are eSpeak NG lines in several voices, rates and pitches, clean and with noise
(20 dB SNR) and room reverb (RT60 0.4 s); their truth is eSpeak's own phoneme events. Figures:
mean absolute word-boundary error (goal <= 40 ms) and viseme-frame agreement at 100 fps in the
MPEG-4 and minimal sets (goal >= 85 %), for the aligner and for the even-spread estimate over the
voiced part; and speed: a minute of speech aligned (goal under 3 s, >= 20x real time).
"""

from __future__ import annotations

import json
import statistics
import time

import numpy as np

from benchmarks.speech import long_text
from studio.face.visemes import MINIMAL, MPEG4
from studio.speech.alignment import align_take, even_spread, voiced_span
from studio.speech.audio_io import ALIGN_RATE_HZ
from studio.speech.synthesis import VoiceSettings, available_engine
from studio.speech.voice_eval import (
    KnownTake,
    boundary_error_s,
    synthesised_take,
    viseme_agreement,
)

LINES = (
    "Good morning Anna, the kettle is already boiling on the stove.",
    "Tom waved at her and smiled, then he sat down on the wooden chair.",
    "Please bring me the blue cup from the kitchen table before lunch.",
    "We walked through the quiet garden while the evening lights came on.",
    "Did you really think that the old robot would find its way home?",
)
VOICES = (
    VoiceSettings("en-us", 175, 50),
    VoiceSettings("en", 140, 35),
    VoiceSettings("en-us", 220, 70),
    VoiceSettings("en-gb-x-rp", 160, 50),
    VoiceSettings("en-us", 120, 60),
)
CONDITIONS = (("clean", None, None), ("noise 20 dB", 20.0, None), ("reverb 0.4 s", None, 0.4))


def takes() -> list[KnownTake]:
    out = []
    for i, (line, voice) in enumerate(zip(LINES, VOICES, strict=True)):
        for name, snr, rt60 in CONDITIONS:
            label = f"{voice.voice} {voice.rate_wpm} wpm pitch {voice.pitch}, {name} #{i}"
            out.append(synthesised_take(line, voice, label, snr, rt60))
    return out


def score(take: KnownTake, method: str) -> dict[str, float]:
    duration_s = take.samples.size / ALIGN_RATE_HZ
    if method == "aligner":
        found = align_take(take.samples, take.words)
    else:
        found = even_spread(take.words, duration_s, voiced_span(take.samples))
    truth = take.truth
    return {
        "word_boundary_error_ms": 1000 * boundary_error_s(truth.words, found.words),
        "viseme_agreement_mpeg4_pct": 100
        * viseme_agreement(truth.phonemes, found.phonemes, MPEG4, duration_s),
        "viseme_agreement_minimal_pct": 100
        * viseme_agreement(truth.phonemes, found.phonemes, MINIMAL, duration_s),
    }


def speed() -> dict[str, float]:
    take = synthesised_take(long_text(), VoiceSettings("en-us", 175, 50), "a minute")
    seconds = take.samples.size / ALIGN_RATE_HZ
    align_take(take.samples[:ALIGN_RATE_HZ], take.words[:2])  # the model loads once
    times, cpu = [], []
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        found = align_take(take.samples, take.words)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    wall, busy = statistics.median(times), statistics.median(cpu)
    return {
        "audio_s": round(seconds, 2),
        "align_wall_s": round(wall, 3),
        "align_cpu_s": round(busy, 3),
        "times_real_time_wall": round(seconds / wall, 1),
        "times_real_time_cpu": round(seconds / busy, 1),
        "word_boundary_error_ms": round(1000 * boundary_error_s(take.truth.words, found.words), 1),
    }


def main() -> None:
    if available_engine() is None:
        print(json.dumps({"error": "eSpeak NG is needed for the test takes"}))
        return
    all_takes = takes()
    figures: dict[str, object] = {}
    for method in ("aligner", "even_spread_baseline"):
        rows = {t.label: score(t, method) for t in all_takes}
        keys = next(iter(rows.values())).keys()
        summary = {k: round(float(np.mean([r[k] for r in rows.values()])), 1) for k in keys}
        worst = {
            k: round(
                max(r[k] for r in rows.values())
                if "error" in k
                else min(r[k] for r in rows.values()),
                1,
            )
            for k in keys
        }
        figures[method] = {"mean": summary, "worst": worst, "takes": len(rows)}
        if method == "aligner":
            figures["aligner_by_take"] = {
                k: {m: round(v, 1) for m, v in r.items()} for k, r in rows.items()
            }
    figures["speed"] = speed()
    print(json.dumps(figures, indent=2))


if __name__ == "__main__":
    main()
