"""Forced alignment of recorded takes against the truth: eSpeak NG lines whose phoneme times
come from the synthesiser's own events, clean and recorded-style (noise, reverb, slow)."""

from __future__ import annotations

import numpy as np
import pytest

from studio.face.visemes import MINIMAL
from studio.speech.alignment import (
    AlignmentFailed,
    align_take,
    even_spread,
    phones_of,
    recognise_take,
    voiced_span,
)
from studio.speech.audio_io import ALIGN_RATE_HZ
from studio.speech.espeak import EspeakEngine
from studio.speech.synthesis import VoiceSettings
from studio.speech.voice_eval import (
    KnownTake,
    boundary_error_s,
    synthesised_take,
    viseme_agreement,
)

TAKES = (
    ("Good morning Anna, the kettle is already boiling.", VoiceSettings("en-us", 175, 50)),
    ("Tom waved at her and smiled, then he sat down.", VoiceSettings("en", 150, 35)),
    ("Please bring me the blue cup from the table.", VoiceSettings("en-us", 220, 70)),
    ("We walked through the quiet garden at night.", VoiceSettings("en-gb-x-rp", 160, 50)),
    ("Did you really think the robot would come home?", VoiceSettings("en-us", 130, 60)),
)


def _check(take: KnownTake, max_error_s: float, min_agreement: float) -> None:
    found = align_take(take.samples, take.words)
    assert found.method == "forced"
    assert [w.text for w in found.words] == list(take.words)
    error_s = boundary_error_s(take.truth.words, found.words)
    duration_s = take.samples.size / ALIGN_RATE_HZ
    agreement = viseme_agreement(take.truth.phonemes, found.phonemes, MINIMAL, duration_s)
    assert error_s <= max_error_s, f"{take.label}: words {error_s * 1000:.0f} ms off"
    assert agreement >= min_agreement, f"{take.label}: visemes agree {agreement:.0%}"
    # The estimate is clearly worse: the aligner really listens.
    guess = even_spread(take.words, duration_s, voiced_span(take.samples))
    assert boundary_error_s(take.truth.words, guess.words) > error_s


@pytest.mark.parametrize(("text", "voice"), TAKES)
def test_generated_takes_align_to_the_synthesisers_truth(
    engine: EspeakEngine, text: str, voice: VoiceSettings
) -> None:
    _check(synthesised_take(text, voice), 0.045, 0.80)


def test_a_recorded_style_take_noisy_reverberant_and_slow_still_aligns(
    engine: EspeakEngine,
) -> None:
    take = synthesised_take(
        "Anna picked up the cup and handed it to Tom.",
        VoiceSettings("en-us", 110, 45),
        snr_db=15.0,
        rt60_s=0.5,
    )
    _check(take, 0.080, 0.70)


def test_the_wrong_transcript_or_silence_cannot_be_aligned(engine: EspeakEngine) -> None:
    with pytest.raises(AlignmentFailed, match="silent"):
        align_take(np.zeros(ALIGN_RATE_HZ, np.float32), ["hello"])
    with pytest.raises(AlignmentFailed, match="no words"):
        align_take(np.ones(ALIGN_RATE_HZ, np.float32), ["...", "!"])


def test_words_outside_the_dictionary_get_a_pronunciation() -> None:
    assert phones_of("kettle") == ["K", "EH", "T", "AH", "L"]  # the CMU dictionary's
    made_up = phones_of("zorblax")  # in no dictionary: spelled out
    assert made_up[:2] == ["Z", "AO"] and "L" in made_up


def test_a_made_up_name_is_aligned_with_its_guessed_pronunciation(engine: EspeakEngine) -> None:
    take = synthesised_take("Hello Zorblax, come here.", VoiceSettings("en-us", 160, 50))
    found = align_take(take.samples, take.words)
    assert boundary_error_s(take.truth.words, found.words) < 0.08


def test_without_a_transcript_the_phonemes_are_recognised(engine: EspeakEngine) -> None:
    take = synthesised_take("Mama made a moon pie for Bob.", VoiceSettings("en-us", 150, 50))
    found = recognise_take(take.samples)
    duration_s = take.samples.size / ALIGN_RATE_HZ
    assert found.method == "recognised"
    spoken = [p for p in found.phonemes if p.text != "SIL"]
    assert len(spoken) >= 8
    # Better than nothing at all: more frames agree than a silent mouth would.
    silent = viseme_agreement(take.truth.phonemes, (), MINIMAL, duration_s)
    assert viseme_agreement(take.truth.phonemes, found.phonemes, MINIMAL, duration_s) > silent
