"""The eSpeak → ARPAbet table covers every phoneme eSpeak NG's English voices say."""

from __future__ import annotations

from xml.sax.saxutils import escape

import pytest

from studio.model.speech_timing import ARPABET, SILENCE
from studio.speech.espeak import EVENT_PHONEME, EngineUnavailable, EspeakEngine
from studio.speech.fallback import pronouncing_dictionary
from studio.speech.phonemes import ESPEAK_TO_ARPABET, is_pause, to_arpabet

PARAGRAPHS = """
The quick brown fox jumps over the lazy dog, while Bach's choir sings "Ave Maria" in Worcester.
Would you measure the azure beige vision of a genre? Though tough, the thought went through the
borough's rough cough. Joy, toil and oil; our hour of power; fire, wire, higher, choir; poor,
pure, cure, tour; air, care, there, where; ear, near, here; far away, four apples, the apple.
Mr. Smith, Dr. Jones and Mrs. Oyelaran met Siobhan, Nguyen, Xavier, Tchaikovsky, Zhivago and
Joaquín in Reykjavik, Beijing, Leicester and Gloucester on Wednesday, 14 February 2024 at 10:30.
They counted 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 19, 20, 42, 99, 100, 1000, 1,234,567,
3.14159, 1st, 2nd, 3rd, 25%, $45, £3 and €7. Well... hmm! Ugh? Isn't it? I'd say you'll see
we've won; they're here, can't stop, won't stop. Button, kitten, little bottle, water, butter,
rhythm, squirrel, orange, loch, Edinburgh, the year 1984, http://example.com, user@mail.org.
"""


@pytest.fixture(scope="module")
def engine() -> EspeakEngine:
    try:
        return EspeakEngine.get()
    except EngineUnavailable:
        pytest.skip("eSpeak NG is not installed")


def test_the_table_maps_only_onto_arpabet_or_silence() -> None:
    allowed = {*ARPABET, SILENCE}
    for name, phones in ESPEAK_TO_ARPABET.items():
        assert set(phones) <= allowed, name


def test_stress_and_length_marks_are_set_aside() -> None:
    assert to_arpabet("'oU") == ("OW",)
    assert to_arpabet(",i:") == ("IY",)
    assert to_arpabet("3:") == ("ER",)
    assert to_arpabet("aI@") == ("AY", "ER")
    assert to_arpabet("'") == ()
    assert is_pause("_:") and not is_pause("t")
    assert to_arpabet("no-such") is None


def _long_varied_text() -> str:
    sample = sorted(pronouncing_dictionary())[::200]  # some 650 words, names and oddities too
    return PARAGRAPHS + " ".join(sample)


def test_every_phoneme_english_voices_emit_is_in_the_table(engine: EspeakEngine) -> None:
    ssml = f"<speak>{escape(_long_varied_text())}</speak>"
    english = [v for v in engine.list_voices() if v.language.startswith("en")]
    assert english, "no English voice installed"
    seen: dict[str, str] = {}
    for voice in english:
        out = engine.synthesize(ssml, voice.identifier)
        for ev in out.events:
            if ev.kind == EVENT_PHONEME:
                seen.setdefault(ev.name, voice.identifier)
    assert len(seen) > 50  # a real inventory, not an empty one
    unmapped = {name: voice for name, voice in seen.items() if to_arpabet(name) is None}
    assert unmapped == {}, f"eSpeak phonemes missing from the ARPAbet table: {unmapped}"
