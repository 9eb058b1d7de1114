"""The motion library: the built-in animations shipped in studio/data/motions/, plus the ones a
project imported. Looked up by name; each carries its registration row and body channel.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from importlib import resources
from importlib.resources.abc import Traversable

from studio.engine.motion import Motion
from studio.engine.motion_json import read_motion_text

MOTIONS_PACKAGE = "studio.data"
MOTIONS_FOLDER = "motions"
SUFFIX = ".motion.json"


@dataclass(frozen=True)
class MotionSummary:
    """What a list of animations shows of one: its category and length."""

    category: str
    duration_s: float


class MotionLibrary(Mapping[str, Motion]):
    """Name -> Motion. Later additions with the same name shadow earlier ones. Motions may be
    given as loaders, read the first time they are looked up (so a lookup of names is cheap),
    with `summaries` that read only a file's header (so listing them is cheap too)."""

    def __init__(
        self,
        motions: Iterable[Motion] = (),
        loaders: Mapping[str, Callable[[], Motion]] | None = None,
        summaries: Mapping[str, Callable[[], MotionSummary]] | None = None,
    ) -> None:
        self._loaders: dict[str, Callable[[], Motion]] = dict(loaders or {})
        self._summaries: dict[str, Callable[[], MotionSummary]] = dict(summaries or {})
        self._motions: dict[str, Motion] = {}
        for m in motions:
            self._loaders.pop(m.name, None)
            self._motions[m.name] = m

    def __getitem__(self, name: str) -> Motion:
        if name not in self._motions:
            loader = self._loaders.pop(name)  # KeyError for an unknown name
            self._motions[name] = loader()
        return self._motions[name]

    def __iter__(self) -> Iterator[str]:
        return iter([*self._motions, *self._loaders])

    def __len__(self) -> int:
        return len(self._motions) + len(self._loaders)

    def __contains__(self, name: object) -> bool:
        return name in self._motions or name in self._loaders

    def with_motions(self, motions: Iterable[Motion]) -> MotionLibrary:
        """This library plus `motions` (a project's imported animations)."""
        return MotionLibrary([*self._motions.values(), *motions], self._loaders, self._summaries)

    def summary(self, name: str) -> MotionSummary:
        """`name`'s category and length, without reading its curves where it is not read yet."""
        if name not in self._motions and name in self._summaries:
            return self._summaries[name]()
        motion = self[name]
        return MotionSummary(motion.category, motion.duration_s)

    def categories(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for name in self:
            out.setdefault(self.summary(name).category, []).append(name)
        return {k: sorted(v) for k, v in sorted(out.items())}

    def closest(self, name: str, n: int = 3) -> list[str]:
        """Known names that look like `name`, for "unknown animation" messages."""
        import difflib

        return difflib.get_close_matches(name, list(self), n=n, cutoff=0.5)


def _loader(entry: Traversable, source: str) -> Callable[[], Motion]:
    return lambda: read_motion_text(entry.read_text(encoding="utf-8"), source)


def _summary(entry: Traversable, source: str) -> Callable[[], MotionSummary]:
    """The header of a shipped motion file; the whole file is read where the header is odd
    (so a broken file fails with the reader's own message)."""

    @functools.cache
    def read() -> MotionSummary:
        data = json.loads(entry.read_text(encoding="utf-8"))
        category, duration_s = data.get("category", "general"), data.get("duration_s")
        if isinstance(category, str) and isinstance(duration_s, (int, float)):
            return MotionSummary(category, float(duration_s))
        motion = read_motion_text(entry.read_text(encoding="utf-8"), source)
        return MotionSummary(motion.category, motion.duration_s)

    return read


@functools.cache
def builtin_library() -> MotionLibrary:
    """The animations that ship with the studio (each read the first time it is used)."""
    folder = resources.files(MOTIONS_PACKAGE).joinpath(MOTIONS_FOLDER)
    loaders: dict[str, Callable[[], Motion]] = {}
    summaries: dict[str, Callable[[], MotionSummary]] = {}
    if folder.is_dir():
        for entry in sorted(folder.iterdir(), key=lambda e: e.name):
            if entry.name.endswith(SUFFIX):
                name = entry.name.removesuffix(SUFFIX)
                source = f"studio/data/{MOTIONS_FOLDER}/{entry.name}"
                loaders[name] = _loader(entry, source)
                summaries[name] = _summary(entry, source)
    return MotionLibrary(loaders=loaders, summaries=summaries)
