"""A speech clip's waveform as a pyramid of min/max envelopes (numpy, no Qt), so that the speech
lane draws it at any zoom from about one envelope block per pixel column, never from every
sample; and the per-clip store that builds each envelope once, when the clip's audio changes.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

BASE_BLOCK = 32
"""Samples per block of the finest envelope level; each coarser level halves the blocks."""
BLOCKS_PER_COLUMN = 8
"""A column reads a level with at least this many blocks under it, so that where a block
boundary falls misplaces the column's extremes by under a pixel's eighth."""
FULL_SCALE = 32768.0
"""A 16-bit sample's full scale: amplitudes are drawn against it, as audio editors do."""

FloatArray = npt.NDArray[np.float32]
Int16Array = npt.NDArray[np.int16]


class WaveformEnvelope:
    """Min and max of 16-bit mono audio at block sizes BASE_BLOCK, 2·BASE_BLOCK, 4·BASE_BLOCK …
    (with the samples themselves for the deepest zoom): about twice the audio's memory."""

    def __init__(self, samples: Int16Array, sample_rate: int) -> None:
        if sample_rate <= 0 or not len(samples):
            raise ValueError("a waveform needs samples and a sample rate")
        self.samples = np.asarray(samples, dtype=np.int16)
        self.sample_rate = int(sample_rate)
        self.duration_s = len(self.samples) / self.sample_rate
        x, starts = self.samples, np.arange(0, len(self.samples), BASE_BLOCK)
        lo, hi = np.minimum.reduceat(x, starts), np.maximum.reduceat(x, starts)
        self.levels: list[tuple[int, Int16Array, Int16Array]] = [(BASE_BLOCK, lo, hi)]
        block = BASE_BLOCK
        while len(lo) > 1:
            if len(lo) % 2:  # the last block pairs with itself
                lo, hi = np.append(lo, lo[-1]), np.append(hi, hi[-1])
            lo, hi = np.minimum(lo[0::2], lo[1::2]), np.maximum(hi[0::2], hi[1::2])
            block *= 2
            self.levels.append((block, lo, hi))

    def _level(self, samples_per_column: float) -> tuple[int, Int16Array, Int16Array]:
        """The coarsest level with BLOCKS_PER_COLUMN blocks under a column (the samples
        themselves when the finest level has fewer)."""
        per_block = samples_per_column / BLOCKS_PER_COLUMN
        if per_block < BASE_BLOCK:
            return 1, self.samples, self.samples
        k = min(len(self.levels) - 1, int(np.log2(per_block / BASE_BLOCK)))
        return self.levels[k]

    def columns(
        self, first_s: float, column_s: float, n: int
    ) -> tuple[npt.NDArray[np.intp], FloatArray, FloatArray]:
        """The audio under `n` columns, column k covering [first_s + k·column_s, first_s +
        (k+1)·column_s) seconds of the audio: the indices of the columns that have audio under
        them, and the min and max amplitude (-1..1) under each of those."""
        if n <= 0 or column_s <= 0:
            empty = np.zeros(0, np.float32)
            return np.zeros(0, np.intp), empty, empty
        rate = self.sample_rate
        edges = (first_s + np.arange(n + 1) * column_s) * rate  # in samples
        has = np.flatnonzero((edges[1:] > 0) & (edges[:-1] < len(self.samples)))
        if not len(has):
            empty = np.zeros(0, np.float32)
            return has, empty, empty
        block, lo, hi = self._level(column_s * rate)
        at = np.clip(np.floor(edges[has] / block).astype(np.intp), 0, len(lo) - 1)
        end = min(len(lo), int(np.ceil(edges[has[-1] + 1] / block)))
        first = int(at[0])
        end = max(end, int(at[-1]) + 1)
        # reduceat over the visible stretch: each column from its first block to the next's.
        mins = np.minimum.reduceat(lo[first:end], at - first)
        maxs = np.maximum.reduceat(hi[first:end], at - first)
        scale = np.float32(1.0 / FULL_SCALE)
        return has, mins.astype(np.float32) * scale, maxs.astype(np.float32) * scale


class WaveformStore:
    """Each speech clip's envelope, built once and kept while the clip's audio is the same
    (the schedule is re-synthesised after every edit, from the speech cache, as new arrays)."""

    def __init__(self) -> None:
        self._kept: dict[str, WaveformEnvelope] = {}

    def update(self, audio: Mapping[str, tuple[Int16Array, int]]) -> dict[str, WaveformEnvelope]:
        """The envelopes of `audio` (clip id -> samples, sample rate); clips without samples
        get none. Envelopes of clips no longer in `audio` are dropped."""
        kept: dict[str, WaveformEnvelope] = {}
        for clip_id, (samples, rate) in audio.items():
            if rate <= 0 or not len(samples):
                continue
            old = self._kept.get(clip_id)
            if old is not None and (
                old.samples is samples
                or (
                    old.sample_rate == rate
                    and len(old.samples) == len(samples)
                    and np.array_equal(old.samples, samples)
                )
            ):
                kept[clip_id] = old
            else:
                kept[clip_id] = WaveformEnvelope(samples, rate)
        self._kept = kept
        return dict(kept)
