"""Writes the expected exports of the golden project (tests/golden/scene.eml) that
tests/test_golden.py compares byte for byte; run it after a reviewed change to an export:
`.venv/bin/python -m tools.make_golden`."""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import wave
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from studio import __version__
from studio.pipeline.exports import BML_TARGETS, ExportRequest, export_project

GOLDEN = Path(__file__).resolve().parents[1] / "tests" / "golden"
SOURCE = GOLDEN / "scene.eml"
VERSION = f"studio {__version__}".encode()
VERSION_MARK = b"studio VERSION"
"""The studio's version is written into the worlds; the expected files hold this instead, so a
release does not change them."""


@contextmanager
def _no_tts_engine() -> Iterator[None]:
    """Speech timed from the pronouncing dictionary, so the files do not depend on which
    eSpeak NG a machine has."""
    before = os.environ.get("STUDIO_TTS")
    os.environ["STUDIO_TTS"] = "none"
    try:
        yield
    finally:
        if before is None:
            del os.environ["STUDIO_TTS"]
        else:
            os.environ["STUDIO_TTS"] = before


def stage(folder: Path) -> Path:
    """The golden project copied into `folder` with a short silent WAV for its speech, so the
    world has a Sound whose url is relative to a folder of the caller's choosing."""
    project = folder / SOURCE.name
    shutil.copyfile(SOURCE, project)
    assets = folder / "scene.assets"
    assets.mkdir(exist_ok=True)
    with wave.open(str(assets / "s1.wav"), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(16000)
        w.writeframes(bytes(320))
    return project


def golden_exports(folder: Path) -> dict[str, bytes]:
    """Every export of the golden project (each BML target), by file name, the version
    normalised; written through `studio export`'s pipeline inside `folder`."""
    project = stage(folder)
    out: dict[str, bytes] = {}
    with _no_tts_engine():
        for i, target in enumerate(BML_TARGETS):
            first = i == 0
            request = ExportRequest(
                vrml=folder / "scene.wrl" if first else None,
                x3d=folder / "scene.x3d" if first else None,
                dat=folder / "scene.dat" if first else None,
                bml=folder / f"scene.{target}.bml",
                bml_target=target,
            )
            for path, _size in export_project(project, request).written:
                out[path.name] = path.read_bytes().replace(VERSION, VERSION_MARK)
    return out


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="vh-studio-golden-") as tmp:
        for name, data in golden_exports(Path(tmp)).items():
            (GOLDEN / name).write_bytes(data)
            print(f"{GOLDEN / name} ({len(data)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
