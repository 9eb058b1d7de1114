"""The music library: six short pieces the studio synthesises itself (fast/positive,
medium/neutral and slow/negative, each in major and minor), and folders of the user's music.

A built-in piece is a melody of chord tones, one note per beat, over a bass note per bar, on
the progression I–V–vi–IV (major) or i–VI–III–VII (minor), with a soft triangle-like timbre and
a plucked envelope (8 ms attack, decay over a third of a beat), so every beat is an onset. Mono,
22050 Hz, 16 bit, about 24 s (whole bars). They are written once, as WAV files with a
`library.json` of their metadata, into `$XDG_CACHE_HOME/vh-studio/music` (or a folder given).

A user folder holds audio files and a `music.json`:
`{"pieces": [{"file": "calm.wav", "valence": "negative", "tempo_bpm": 60, "mode": "minor"}]}`
(`name` defaults to the file's stem, `mode` is optional).
"""

from __future__ import annotations

import io
import json
import math
import os
import wave
import zlib
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from studio.core.atomic import atomic_write_bytes
from studio.core.errors import InputError
from studio.model.kinds import Valence
from studio.model.project import Project

Float = NDArray[np.float64]

SAMPLE_RATE_HZ = 22050
TARGET_LENGTH_S = 24.0
SYNTH_VERSION = 1
METADATA_FILE = "library.json"
USER_METADATA_FILE = "music.json"
TEMPO_TOLERANCE = 0.1
"""Pieces within this share of the rules' tempo count as at that tempo."""
BUILTIN_TEMPO_BPM = {Valence.POSITIVE: 132.0, Valence.NEUTRAL: 100.0, Valence.NEGATIVE: 66.0}
PACE = {Valence.POSITIVE: "fast", Valence.NEUTRAL: "medium", Valence.NEGATIVE: "slow"}
PROGRESSION = {  # chord roots (semitones above the key) and chord kinds, one chord per bar
    "major": ((0, "major"), (7, "major"), (9, "minor"), (5, "major")),
    "minor": ((0, "minor"), (8, "major"), (3, "major"), (10, "major")),
}
CHORD = {"major": (0, 4, 7, 12), "minor": (0, 3, 7, 12)}
PATTERNS = ((0, 1, 2, 1), (2, 1, 0, 1), (0, 2, 1, 2), (1, 2, 3, 2))
KEY_HZ = {"major": 261.63, "minor": 220.0}  # C4 for major, A3 for minor


@dataclass(frozen=True)
class MusicPiece:
    name: str
    file: str
    """The audio file's path (absolute, or relative to the library folder)."""
    valence: Valence
    tempo_bpm: float
    mode: str | None = None
    duration_s: float | None = None


def default_cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "vh-studio" / "music"


def _tone(freq_hz: float, length: int, decay_s: float) -> Float:
    t = np.arange(length) / SAMPLE_RATE_HZ
    phase = 2.0 * math.pi * freq_hz * t
    # The first odd harmonics of a triangle wave, softened: a mellow, flute-like tone.
    wave_ = np.sin(phase) - np.sin(3 * phase) / 9.0 + np.sin(5 * phase) / 25.0
    attack = np.minimum(1.0, t / 0.008)
    envelope: Float = attack * np.exp(-t / decay_s)
    return wave_ * envelope


def synthesize(tempo_bpm: float, mode: str, seed: int = 0) -> Float:
    """Samples in [-1, 1] of a built-in piece (whole bars, about TARGET_LENGTH_S)."""
    beat_s = 60.0 / tempo_bpm
    bars = max(1, round(TARGET_LENGTH_S / (4 * beat_s)))
    beat_n = round(beat_s * SAMPLE_RATE_HZ)
    out = np.zeros(bars * 4 * beat_n)
    rng = np.random.default_rng(seed)
    for bar in range(bars):
        root, kind = PROGRESSION[mode][bar % 4]
        pattern = PATTERNS[int(rng.integers(len(PATTERNS)))]
        base_hz = KEY_HZ[mode] * 2.0 ** (root / 12.0)
        at = bar * 4 * beat_n
        out[at : at + 4 * beat_n] += 0.35 * _tone(base_hz / 2.0, 4 * beat_n, 1.2 * beat_s)
        for beat, step in enumerate(pattern):
            hz = base_hz * 2.0 ** (CHORD[kind][step] / 12.0)
            accent = 1.0 if beat == 0 else 0.8
            start = at + beat * beat_n
            out[start : start + beat_n] += 0.5 * accent * _tone(hz, beat_n, beat_s / 3.0)
    peak = float(np.max(np.abs(out))) or 1.0
    result: Float = 0.8 * out / peak
    return result


def wav_bytes(samples: Float) -> bytes:
    pcm = np.round(np.clip(samples, -1.0, 1.0) * 32767).astype("<i2")
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(SAMPLE_RATE_HZ)
        w.writeframes(pcm.tobytes())
    return buffer.getvalue()


def builtin_pieces() -> list[MusicPiece]:
    """The built-in catalogue (no files touched): file names relative to the cache folder."""
    pieces = []
    for valence, tempo in BUILTIN_TEMPO_BPM.items():
        for mode in ("major", "minor"):
            name = f"studio-{PACE[valence]}-{mode}"
            beat_s = 60.0 / tempo
            bars = max(1, round(TARGET_LENGTH_S / (4 * beat_s)))
            length_s = bars * 4 * round(beat_s * SAMPLE_RATE_HZ) / SAMPLE_RATE_HZ
            pieces.append(MusicPiece(name, f"{name}.wav", valence, tempo, mode, round(length_s, 6)))
    return pieces


def _write_if_changed(path: Path, data: bytes) -> bool:
    if path.exists() and path.read_bytes() == data:
        return False
    atomic_write_bytes(path, data, keep_backup=False)
    return True


def ensure_builtin(cache_dir: Path | None = None) -> list[MusicPiece]:
    """Writes the built-in pieces that are missing (never rewriting one that is there) and the
    metadata; returns the pieces with absolute file paths."""
    folder = cache_dir if cache_dir is not None else default_cache_dir()
    folder.mkdir(parents=True, exist_ok=True)
    pieces = builtin_pieces()
    for piece in pieces:
        path = folder / piece.file
        if not path.exists():
            assert piece.mode is not None
            seed = zlib.crc32(piece.name.encode())
            data = wav_bytes(synthesize(piece.tempo_bpm, piece.mode, seed))
            atomic_write_bytes(path, data, keep_backup=False)
    meta = {"version": SYNTH_VERSION, "pieces": [_metadata(p) for p in pieces]}
    _write_if_changed(folder / METADATA_FILE, (json.dumps(meta, indent=2) + "\n").encode())
    return [_absolute(p, folder) for p in pieces]


def _metadata(piece: MusicPiece) -> dict[str, Any]:
    data = asdict(piece)
    data["valence"] = piece.valence.value
    return data


def _absolute(piece: MusicPiece, folder: Path) -> MusicPiece:
    path = Path(piece.file)
    full = path if path.is_absolute() else folder / path
    return MusicPiece(
        piece.name, str(full), piece.valence, piece.tempo_bpm, piece.mode, piece.duration_s
    )


def _user_piece(entry: Any, where: str) -> MusicPiece:
    if not isinstance(entry, dict) or not isinstance(entry.get("file"), str):
        raise InputError.at(where, 1, 1, f"each piece needs a 'file' name, not {entry!r}")
    try:
        valence = Valence(str(entry.get("valence")))
    except ValueError:
        raise InputError.at(
            where, 1, 1, f"piece {entry['file']}: valence must be positive, neutral or negative"
        ) from None
    tempo = entry.get("tempo_bpm")
    if isinstance(tempo, bool) or not isinstance(tempo, int | float) or not 0 < tempo <= 400:
        raise InputError.at(where, 1, 1, f"piece {entry['file']}: tempo_bpm must be in (0, 400]")
    name = str(entry.get("name") or Path(entry["file"]).stem)
    mode = entry.get("mode")
    return MusicPiece(name, entry["file"], valence, float(tempo), str(mode) if mode else None)


def read_folder(folder: Path) -> list[MusicPiece]:
    """The pieces a user folder's music.json lists, with absolute file paths."""
    meta = folder / USER_METADATA_FILE
    where = str(meta)
    try:
        data = json.loads(meta.read_text("utf-8"))
    except OSError as e:
        raise InputError.at(where, 1, 1, f"cannot read the music list: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError.at(where, e.lineno, e.colno, f"not JSON: {e.msg}") from None
    entries = data.get("pieces") if isinstance(data, dict) else data
    if not isinstance(entries, list):
        raise InputError.at(where, 1, 1, 'expected {"pieces": [...]}')
    return [_absolute(_user_piece(e, where), folder) for e in entries]


class MusicLibrary:
    """The pieces the director may choose from, by name."""

    def __init__(self, pieces: Iterable[MusicPiece] = ()) -> None:
        self.pieces: list[MusicPiece] = list(pieces)

    @staticmethod
    def builtin(cache_dir: Path | None = None) -> MusicLibrary:
        """The built-in pieces, their files written into `cache_dir` if missing."""
        return MusicLibrary(ensure_builtin(cache_dir))

    @staticmethod
    def catalogue() -> MusicLibrary:
        """The built-in pieces without touching the disk (names and metadata only)."""
        return MusicLibrary(builtin_pieces())

    def add_folder(self, folder: Path) -> None:
        known = {p.name for p in self.pieces}
        self.pieces += [p for p in read_folder(folder) if p.name not in known]

    def piece(self, name: str) -> MusicPiece:
        for p in self.pieces:
            if p.name == name:
                return p
        raise KeyError(name)

    def choose(
        self,
        valence: Valence,
        seed: int,
        modes: Iterable[str] = (),
        tempo_bpm: float | None = None,
    ) -> MusicPiece | None:
        """A piece of that valence (of a preferred mode if there is one, and of those the ones
        within TEMPO_TOLERANCE of `tempo_bpm`, or the nearest), the same for the same seed; the
        piece of the nearest valence when none has it; None when empty."""
        order = [valence, Valence.NEUTRAL, *Valence]
        for v in order:
            same = sorted((p for p in self.pieces if p.valence is v), key=lambda p: p.name)
            if same:
                wanted = set(modes)
                preferred = [p for p in same if p.mode in wanted] or same
                if tempo_bpm is not None:
                    near = max(min(abs(p.tempo_bpm - tempo_bpm) for p in preferred),
                               TEMPO_TOLERANCE * tempo_bpm)  # fmt: skip
                    preferred = [p for p in preferred if abs(p.tempo_bpm - tempo_bpm) <= near]
                return preferred[seed % len(preferred)]
        return None


def project_seed(project: Project) -> int:
    """A stable number from the project's title (Python's hash() changes between runs)."""
    return zlib.crc32(project.title.encode("utf-8"))
