"""The built-in music library, user folders, and the director's choice of piece."""

from __future__ import annotations

import json
import re
import wave
from pathlib import Path

import numpy as np
import pytest

from studio.core.errors import InputError
from studio.director import plan
from studio.director.music import (
    SAMPLE_RATE_HZ,
    MusicLibrary,
    builtin_pieces,
    ensure_builtin,
)
from studio.model.content import MusicContent
from studio.model.kinds import Expression, Valence
from studio.model.schedule import resolve
from tests.director import cast, feel


def _samples(path: Path) -> np.ndarray:
    with wave.open(str(path), "rb") as w:
        assert (w.getnchannels(), w.getframerate(), w.getsampwidth()) == (1, SAMPLE_RATE_HZ, 2)
        return np.frombuffer(w.readframes(w.getnframes()), "<i2").astype(np.float64) / 32767


def _onset_spacing_s(x: np.ndarray) -> float:
    """Median time between onsets: rises of the 10 ms energy envelope."""
    hop = SAMPLE_RATE_HZ // 100
    energy = np.sqrt(np.mean(x[: len(x) // hop * hop].reshape(-1, hop) ** 2, axis=1))
    rise = np.diff(energy, prepend=0.0)
    peaks = [
        i
        for i in range(1, len(rise) - 1)
        if rise[i] > 0.25 * rise.max() and rise[i] >= rise[i - 1] and rise[i] > rise[i + 1]
    ]
    return float(np.median(np.diff(peaks))) * hop / SAMPLE_RATE_HZ


def test_the_builtin_pieces_are_written_once_with_their_beat(tmp_path: Path) -> None:
    pieces = ensure_builtin(tmp_path)
    assert len(pieces) == 6
    assert {(p.valence, p.mode) for p in pieces} == {
        (v, m) for v in Valence for m in ("major", "minor")
    }
    meta = json.loads((tmp_path / "library.json").read_text())
    assert [m["name"] for m in meta["pieces"]] == [p.name for p in pieces]
    for piece in pieces:
        x = _samples(Path(piece.file))
        assert 20.0 <= len(x) / SAMPLE_RATE_HZ <= 30.0
        assert piece.duration_s == pytest.approx(len(x) / SAMPLE_RATE_HZ, abs=1e-3)
        assert 0.5 < np.max(np.abs(x)) <= 1.0
        beat = 60.0 / piece.tempo_bpm
        assert _onset_spacing_s(x) == pytest.approx(beat, rel=0.1), piece.name
    stamps = {p.file: Path(p.file).stat().st_mtime_ns for p in pieces}
    stamps[str(tmp_path / "library.json")] = (tmp_path / "library.json").stat().st_mtime_ns
    again = MusicLibrary.builtin(tmp_path)
    assert [p.name for p in again.pieces] == [p.name for p in pieces]
    for file, stamp in stamps.items():
        assert Path(file).stat().st_mtime_ns == stamp


def test_tempo_follows_valence() -> None:
    tempo = {p.valence: p.tempo_bpm for p in builtin_pieces()}
    assert tempo[Valence.POSITIVE] > tempo[Valence.NEUTRAL] > tempo[Valence.NEGATIVE]


def _music(
    title: str, expression: Expression, library: MusicLibrary | None = None
) -> list[MusicContent]:
    p = cast("john", title=title)
    feel(p, "john", expression, [(0.0, 0.9), (20.0, 0.9)])
    cues = plan(p, resolve(p), library=library).music
    return [c.content for c in cues if isinstance(c.content, MusicContent)]


def test_a_negative_mood_picks_a_slow_piece_and_a_happy_one_a_fast_one() -> None:
    (sad,) = _music("Rainy day", Expression.SADNESS)
    (happy,) = _music("Rainy day", Expression.JOY)
    assert sad.valence is Valence.NEGATIVE and sad.tempo_bpm < 80
    assert happy.valence is Valence.POSITIVE and happy.tempo_bpm > 120
    assert sad.fade_s > 0


def test_the_choice_is_the_same_for_the_same_project(tmp_path: Path) -> None:
    folder = tmp_path / "mine"
    folder.mkdir()
    entries = [
        {"file": f"sad{i}.wav", "valence": "negative", "tempo_bpm": 60 + i} for i in range(5)
    ]
    (folder / "music.json").write_text(json.dumps({"pieces": entries}))
    library = MusicLibrary()
    library.add_folder(folder)
    picks = {_music("The same story", Expression.SADNESS, library)[0].piece for _ in range(3)}
    assert len(picks) == 1
    titles = [f"Story {i}" for i in range(12)]
    assert len({_music(t, Expression.SADNESS, library)[0].piece for t in titles}) > 1
    assert library.piece("sad3").file == str(folder / "sad3.wav")


def test_a_broken_music_list_names_the_file(tmp_path: Path) -> None:
    (tmp_path / "music.json").write_text('{"pieces": [{"file": "a.wav", "valence": "glum"}]}')
    with pytest.raises(InputError, match=re.escape("music.json:1:1: piece a.wav: valence")):
        MusicLibrary().add_folder(tmp_path)
    (tmp_path / "music.json").write_text("{oops")
    with pytest.raises(InputError, match="not JSON"):
        MusicLibrary().add_folder(tmp_path)


def test_the_rules_tempo_picks_among_the_pieces_of_a_mood(tmp_path: Path) -> None:
    folder = tmp_path / "mine"
    folder.mkdir()
    entries = [
        {"file": f"sad{bpm}.wav", "valence": "negative", "tempo_bpm": bpm, "mode": "minor"}
        for bpm in (50, 66, 90)
    ]
    (folder / "music.json").write_text(json.dumps({"pieces": entries}))
    library = MusicLibrary()
    library.add_folder(folder)
    assert library.choose(Valence.NEGATIVE, 7, ["minor"], 88.0).name == "sad90"  # type: ignore[union-attr]
    assert library.choose(Valence.NEGATIVE, 7, ["minor"], 52.0).name == "sad50"  # type: ignore[union-attr]
    assert library.choose(Valence.NEGATIVE, 7, ["minor"], 200.0).name == "sad90"  # type: ignore[union-attr]
    p = cast("john")
    feel(p, "john", Expression.SADNESS, [(0.0, 0.9), (20.0, 0.9)])
    faster = {"music": {"negative": {"tempo_bpm": 90}}}
    for rules, piece in ((None, "sad66"), (faster, "sad90")):  # the default rule: 66 bpm
        cues = plan(p, resolve(p), rules, library=library).music
        assert [getattr(c.content, "piece", None) for c in cues] == [piece]
