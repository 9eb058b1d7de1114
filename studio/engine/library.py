"""The motion library: the built-in animations shipped in studio/data/motions/, plus the ones a
project imported. Looked up by name; each carries its registration row and body channel.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Iterator, Mapping
from importlib import resources

from studio.engine.motion import Motion
from studio.engine.motion_json import read_motion_text

MOTIONS_PACKAGE = "studio.data"
MOTIONS_FOLDER = "motions"
SUFFIX = ".motion.json"


class MotionLibrary(Mapping[str, Motion]):
    """Name -> Motion. Later additions with the same name shadow earlier ones."""

    def __init__(self, motions: Iterable[Motion] = ()) -> None:
        self._motions: dict[str, Motion] = {}
        for m in motions:
            self._motions[m.name] = m

    def __getitem__(self, name: str) -> Motion:
        return self._motions[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._motions)

    def __len__(self) -> int:
        return len(self._motions)

    def with_motions(self, motions: Iterable[Motion]) -> MotionLibrary:
        """This library plus `motions` (a project's imported animations)."""
        return MotionLibrary([*self._motions.values(), *motions])

    def categories(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for m in self._motions.values():
            out.setdefault(m.category, []).append(m.name)
        return {k: sorted(v) for k, v in sorted(out.items())}

    def closest(self, name: str, n: int = 3) -> list[str]:
        """Known names that look like `name`, for "unknown animation" messages."""
        import difflib

        return difflib.get_close_matches(name, list(self._motions), n=n, cutoff=0.5)


@functools.cache
def builtin_library() -> MotionLibrary:
    """The animations that ship with the studio (read once)."""
    folder = resources.files(MOTIONS_PACKAGE).joinpath(MOTIONS_FOLDER)
    motions = []
    if folder.is_dir():
        for entry in sorted(folder.iterdir(), key=lambda e: e.name):
            if entry.name.endswith(SUFFIX):
                source = f"studio/data/{MOTIONS_FOLDER}/{entry.name}"
                motions.append(read_motion_text(entry.read_text(encoding="utf-8"), source))
    return MotionLibrary(motions)
