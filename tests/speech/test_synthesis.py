"""Speaking voice-texts with eSpeak NG: words, phonemes and markers in time, WAVs, the cache."""

from __future__ import annotations

import wave
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from studio.core.errors import UsageError
from studio.model.markup import Markup, MarkupElement, MarkupNode
from studio.model.speech_timing import ARPABET, SILENCE, SpeechTiming, TimedUnit
from studio.speech import synthesis
from studio.speech.espeak import EVENT_MARK, EngineUnavailable, EspeakEngine
from studio.speech.fallback import guess_pronunciation, pronounce
from studio.speech.ssml import markup_to_ssml
from studio.speech.synthesis import (
    EMPTY_WARNING,
    NO_ENGINE_WARNING,
    SpeechCache,
    SynthResult,
    VoiceSettings,
    synthesize_async,
    synthesize_markup,
    write_wav,
)


def el(tag: str, *children: MarkupNode, **attrs: str) -> MarkupElement:
    return MarkupElement(tag, tuple(attrs.items()), tuple(children))


# The paper's example: <div>Hello<emph><tm name='t2' event='onStart'/>world!</emph></div>
HELLO_WORLD = Markup(
    (el("div", "Hello", el("emph", el("tm", name="t2", event="onStart"), "world!")),)
)


def say(markup: Markup, **settings: Any) -> SynthResult:
    return synthesize_markup(markup, VoiceSettings(**settings), cache=None)


def phonemes_within(timing: SpeechTiming, index: int) -> list[str]:
    w = timing.words[index]
    return [p.text for p in timing.phonemes if w.start_s <= p.start_s < w.end_s]


def test_hello_world_speaks_its_two_words_in_order(engine: EspeakEngine) -> None:
    result = say(HELLO_WORLD)
    t = result.timing
    assert [w.text for w in t.words] == ["Hello", "world!"]
    hello, world = t.words
    assert 0.0 <= hello.start_s < hello.end_s <= world.start_s < world.end_s <= t.duration_s
    assert t.duration_s == pytest.approx(len(result.samples) / result.sample_rate)
    assert np.abs(result.samples).max() > 1000  # audible, not silence
    assert not t.estimated and t.source.startswith("espeak-ng")
    assert result.warnings == ()


def test_phonemes_are_arpabet_and_cover_the_audio(engine: EspeakEngine) -> None:
    t = say(HELLO_WORLD).timing
    assert {p.text for p in t.phonemes} <= {*ARPABET, SILENCE}
    assert phonemes_within(t, 0) == ["HH", "AH", "L", "OW"]
    assert phonemes_within(t, 1) == ["W", "ER", "L", "D"]
    assert t.phonemes[0].start_s == 0.0 and t.phonemes[-1].end_s == pytest.approx(t.duration_s)
    for a, b in zip(t.phonemes, t.phonemes[1:], strict=False):
        assert a.end_s == pytest.approx(b.start_s) and a.start_s < a.end_s


def test_the_marker_t2_lands_at_the_start_of_world(engine: EspeakEngine) -> None:
    t = say(HELLO_WORLD).timing
    world = t.words[1]
    assert t.marks["t2"] == pytest.approx(world.start_s)
    # eSpeak's own mark event agrees to within one phoneme.
    out = engine.synthesize(markup_to_ssml(HELLO_WORLD).text, "en")
    event_s = next(e.sample for e in out.events if e.kind == EVENT_MARK and e.name == "t2")
    event_s /= out.sample_rate
    between = [p for p in t.phonemes if event_s < p.start_s < world.start_s]
    assert event_s <= world.start_s + 1e-3 and len(between) <= 1


def test_an_on_end_marker_lands_at_the_end_of_its_word(engine: EspeakEngine) -> None:
    markup = Markup(("Hello world!", el("tm", name="done", event="onEnd"), "Bye."))
    t = say(markup).timing
    assert t.marks["done"] == pytest.approx(t.words[1].end_s)


def test_a_break_of_half_a_second_lengthens_the_speech_by_half_a_second(
    engine: EspeakEngine,
) -> None:
    plain = say(Markup(("Hello there my friend",))).timing
    paused = say(Markup(("Hello there", el("break", msec="500"), "my friend"))).timing
    assert paused.words[2].start_s - paused.words[1].end_s == pytest.approx(0.5, abs=0.05)
    # eSpeak also lengthens "there", now clause-final, by a tenth of a second or so.
    assert 0.45 <= paused.duration_s - plain.duration_s <= 0.8


def test_a_faster_rate_is_shorter(engine: EspeakEngine) -> None:
    text = Markup(("The quick brown fox jumps over the lazy dog.",))
    fast, slow = say(text, rate_wpm=300).timing, say(text, rate_wpm=120).timing
    assert fast.duration_s < 0.6 * slow.duration_s
    assert [w.text for w in fast.words] == [w.text for w in slow.words]


def test_the_wav_file_is_readable_and_lasts_as_long_as_the_speech(
    engine: EspeakEngine, tmp_path: Path
) -> None:
    result = say(HELLO_WORLD)
    path = tmp_path / "hello.wav"
    write_wav(path, result.samples, result.sample_rate)
    with wave.open(str(path), "rb") as w:
        assert (w.getnchannels(), w.getsampwidth(), w.getframerate()) == (1, 2, result.sample_rate)
        assert w.getnframes() / w.getframerate() == pytest.approx(result.timing.duration_s)


def test_the_cache_makes_the_second_synthesis_engine_free(
    engine_calls: list[str], cache: SpeechCache
) -> None:
    first = synthesize_markup(HELLO_WORLD, cache=cache)
    second = synthesize_markup(HELLO_WORLD, cache=cache)
    assert len(engine_calls) == 1
    assert not first.from_cache and second.from_cache
    assert second.timing == first.timing
    assert np.array_equal(second.samples, first.samples)
    assert first.timing.audio is not None and Path(first.timing.audio).is_file()
    assert Path(first.timing.audio).parent == cache.folder
    synthesize_markup(HELLO_WORLD, VoiceSettings(rate_wpm=200), cache=cache)
    assert len(engine_calls) == 2  # other settings, another synthesis


def test_a_damaged_cache_entry_is_synthesised_again(
    engine_calls: list[str], cache: SpeechCache
) -> None:
    first = synthesize_markup(HELLO_WORLD, cache=cache)
    assert first.timing.audio is not None
    Path(first.timing.audio).write_bytes(b"not a wav")
    again = synthesize_markup(HELLO_WORLD, cache=cache)
    assert len(engine_calls) == 2 and not again.from_cache
    assert [w.text for w in again.timing.words] == ["Hello", "world!"]


def same_speech(a: SpeechTiming, b: SpeechTiming, tolerance_s: float = 0.06) -> bool:
    """eSpeak NG's pauses vary by a few tens of ms from one call to the next (its state carries
    over between utterances); the words and phonemes, in order, and their times do not."""

    def close(x: tuple[TimedUnit, ...], y: tuple[TimedUnit, ...]) -> bool:
        return [u.text for u in x] == [u.text for u in y] and all(
            abs(u.start_s - v.start_s) <= tolerance_s for u, v in zip(x, y, strict=True)
        )

    return close(a.words, b.words) and close(a.phonemes, b.phonemes)


def test_the_async_path_gives_the_same_timing(engine: EspeakEngine, cache: SpeechCache) -> None:
    futures = [synthesize_async(HELLO_WORLD, cache=None) for _ in range(3)]
    expected = say(HELLO_WORLD).timing
    assert all(same_speech(f.result(timeout=60).timing, expected) for f in futures)
    stored = synthesize_markup(HELLO_WORLD, cache=cache)
    assert synthesize_async(HELLO_WORLD, cache=cache).result(timeout=60).timing == stored.timing


def test_without_an_engine_timings_are_estimated_and_silent(
    engine: EspeakEngine, monkeypatch: pytest.MonkeyPatch
) -> None:
    spoken = say(HELLO_WORLD).timing
    monkeypatch.setenv("STUDIO_TTS", "none")
    synthesis.reset_no_engine_notice()
    first, second = say(HELLO_WORLD), say(HELLO_WORLD)
    t = first.timing
    assert t.estimated and t.audio is None and t.source == "cmudict"
    assert len(first.samples) == 0
    assert [w.text for w in t.words] == [w.text for w in spoken.words]
    assert [p.text for p in t.phonemes] == ["HH", "AH", "L", "OW", "W", "ER", "L", "D", SILENCE]
    assert t.marks["t2"] == pytest.approx(t.words[1].start_s)
    assert [*first.warnings, *second.warnings].count(NO_ENGINE_WARNING) == 1


def test_estimated_timings_pause_at_punctuation_and_breaks(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STUDIO_TTS", "none")
    t = say(Markup(("One, two.", el("break", msec="500"), "Three")), rate_wpm=175).timing
    one, two, three = t.words
    assert two.start_s - one.end_s == pytest.approx(0.2)
    assert three.start_s - two.end_s == pytest.approx(0.9)
    slower = say(Markup(("One, two.",)), rate_wpm=100).timing
    assert slower.words[1].end_s > t.words[1].end_s


def test_unknown_words_get_a_guessed_pronunciation() -> None:
    assert pronounce("hello") == ["HH", "AH0", "L", "OW1"]
    assert guess_pronunciation("zorbix") == ["Z", "AO1", "R", "B", "IH1", "K", "S"]
    assert pronounce("R2") == ["AA1", "R", "T", "UW1"]


def test_an_unknown_voice_names_the_installed_ones(engine: EspeakEngine) -> None:
    with pytest.raises(UsageError) as info:
        say(HELLO_WORLD, voice="klingon-x")
    message = str(info.value)
    assert "klingon-x" in message and "not installed" in message and "en-us" in message


def test_a_voice_is_found_by_language_or_name(engine: EspeakEngine) -> None:
    assert (
        engine.find_voice("en-us").identifier == engine.find_voice("English (America)").identifier
    )
    us = say(HELLO_WORLD, voice="en-us").timing
    assert [w.text for w in us.words] == ["Hello", "world!"]


def test_settings_out_of_range_are_refused() -> None:
    with pytest.raises(UsageError):
        VoiceSettings(rate_wpm=2000)


def test_emoji_and_control_characters_do_not_crash(engine: EspeakEngine) -> None:
    result = say(Markup(("Hi \U0001f642 there\x00\x07 \u200d",)))
    words = result.timing.words
    assert [w.text for w in words][:3] == ["Hi", "\U0001f642", "there\x00\x07"]
    assert words[1].start_s == words[1].end_s  # nothing said for the emoji
    assert words[2].end_s > words[2].start_s >= words[0].end_s
    assert any("U+1F642" in w for w in result.warnings)


def test_an_empty_voice_text_is_an_empty_timing_with_a_warning(engine_calls: list[str]) -> None:
    markup = Markup((el("tm", name="m1", event="onStart"),))
    result = synthesize_markup(markup, cache=None)
    assert result.timing.words == () and result.timing.duration_s == 0.0
    assert result.timing.marks == {"m1": 0.0}
    assert result.warnings == (EMPTY_WARNING,)
    assert engine_calls == []


def test_an_unknown_element_is_spoken_with_a_warning(engine: EspeakEngine) -> None:
    result = say(Markup(("say", el("whisper", "softly"))))
    assert [w.text for w in result.timing.words] == ["say", "softly"]
    assert any("<whisper>" in w for w in result.warnings)


def test_a_missing_engine_falls_back_to_the_dictionary(monkeypatch: pytest.MonkeyPatch) -> None:
    def missing() -> EspeakEngine:
        raise EngineUnavailable("eSpeak NG is not installed")

    monkeypatch.delenv("STUDIO_TTS", raising=False)
    monkeypatch.setattr(EspeakEngine, "get", staticmethod(missing))
    result = say(HELLO_WORLD)
    assert result.timing.estimated and [w.text for w in result.timing.words] == ["Hello", "world!"]
