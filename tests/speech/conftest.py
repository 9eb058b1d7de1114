"""The speech tests' fixtures: the real eSpeak NG engine (skipped where it is not installed), a
cache in the test's folder, and a count of what the engine is asked to say."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from studio.speech.espeak import EngineUnavailable, EspeakEngine
from studio.speech.synthesis import SpeechCache


@pytest.fixture
def engine(monkeypatch: pytest.MonkeyPatch) -> EspeakEngine:
    monkeypatch.delenv("STUDIO_TTS", raising=False)
    try:
        return EspeakEngine.get()
    except EngineUnavailable:
        pytest.skip("eSpeak NG is not installed")


@pytest.fixture
def cache(tmp_path: Path) -> SpeechCache:
    return SpeechCache(tmp_path / "speech-cache")


@pytest.fixture
def engine_calls(engine: EspeakEngine, monkeypatch: pytest.MonkeyPatch) -> list[str]:
    calls: list[str] = []
    real = EspeakEngine.synthesize

    def counting(self: EspeakEngine, ssml: str, *args: Any, **kwargs: Any) -> Any:
        calls.append(ssml)
        return real(self, ssml, *args, **kwargs)

    monkeypatch.setattr(EspeakEngine, "synthesize", counting)
    return calls
