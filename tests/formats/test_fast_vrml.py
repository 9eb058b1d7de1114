"""VRML97 that opens at once (issue 15): the H-Anim node types are EXTERNPROTOs naming the
browser's built-in node first and the PROTO file written beside the world second. Checked with
Castle Game Engine (view3dscene, tovrmlx3d): the same picture as the inline PROTOs gave, the
PROTO file alone still makes a complete world, and a two-character LOA2 scene opens quickly."""

from __future__ import annotations

import re
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from studio.cli import main
from studio.formats.read import vrml97
from studio.formats.write.vrml97.protos import (
    EXTERNPROTOS,
    NODE_TYPES,
    PROTO_FILE,
    PROTO_LIBRARY,
    URN,
)
from tests.formats.test_vrml_export import EXAMPLES, composed_project
from tests.test_viewer import QUIET, missing, problems, screenshot, waving_project

needs_castle = pytest.mark.skipif(bool(missing), reason=f"{', '.join(missing)} not installed")


def export_vrml(project: Path, out: Path) -> str:
    assert main(["export", str(project), "--vrml", str(out)]) == 0
    return out.read_text("utf-8")


def with_inline_protos(text: str) -> str:
    """The world as the studio wrote it before: the PROTOs declared inline in the file."""
    inline = PROTO_LIBRARY.split("\n", 3)[3]  # the PROTOs, without the file's header
    body = text.replace(EXTERNPROTOS, inline)
    assert "EXTERNPROTO" not in body
    return body


def test_the_world_declares_each_hanim_node_as_an_externproto_with_its_file_beside(
    tmp_path: Path,
) -> None:
    text = export_vrml(EXAMPLES / "walk_and_wave.eml", tmp_path / "w.wrl")
    for name in NODE_TYPES:
        assert f"EXTERNPROTO {name} [" in text
        assert f'[ "{URN}{name}" "{PROTO_FILE}#{name}" ]' in text
    assert not re.search(r"^PROTO ", text, re.M)  # nothing is declared inline any more
    beside = vrml97.read(tmp_path / PROTO_FILE)
    assert set(beside.protos) == set(NODE_TYPES)
    world = vrml97.read(tmp_path / "w.wrl")
    for name, proto in world.protos.items():  # the same interface as the PROTO it names
        full = beside.protos[name]
        assert [(d.kind, d.name) for d in proto.interface] == [
            (d.kind, d.name) for d in full.interface
        ]


def test_two_worlds_in_one_folder_share_one_proto_file(tmp_path: Path) -> None:
    export_vrml(EXAMPLES / "walk_and_wave.eml", tmp_path / "a.wrl")
    first = (tmp_path / PROTO_FILE).read_bytes()
    export_vrml(EXAMPLES / "props.eml", tmp_path / "b.wrl")
    assert (tmp_path / PROTO_FILE).read_bytes() == first
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix == ".wrl") == sorted(
        ["a.wrl", "b.wrl", PROTO_FILE]
    )


@needs_castle
@pytest.mark.parametrize("name", sorted(p.stem for p in EXAMPLES.glob("*.eml")))
def test_tovrmlx3d_reports_nothing_on_every_example(name: str, tmp_path: Path) -> None:
    wrl = tmp_path / f"{name}.wrl"
    export_vrml(EXAMPLES / f"{name}.eml", wrl)
    assert problems(wrl, "--encoding", "classic", "--no-x3d-extensions") == ""
    assert problems(tmp_path / PROTO_FILE, "--encoding", "classic", "--no-x3d-extensions") == ""


@needs_castle
def test_the_picture_is_the_one_the_inline_protos_gave_and_the_file_alone_suffices(
    tmp_path: Path,
) -> None:
    # LOA1, so that the inline-PROTO world (slow to build in view3dscene) opens in time.
    project, t_wave = waving_project(tmp_path)
    text = export_vrml(project, tmp_path / "wave.wrl")
    (tmp_path / "inline.wrl").write_text(with_inline_protos(text), "utf-8")
    # A browser with no built-in H-Anim nodes: the URN resolves to nothing, the file is used.
    (tmp_path / "fallback.wrl").write_text(text.replace(URN, "urn:nowhere:"), "utf-8")
    new = screenshot(tmp_path / "wave.wrl", t_wave, tmp_path / "new.png")
    old = screenshot(tmp_path / "inline.wrl", t_wave, tmp_path / "old.png")
    fallback = screenshot(tmp_path / "fallback.wrl", t_wave, tmp_path / "fallback.png")
    assert new.std() > 5  # a figure, not an empty frame
    for other in (old, fallback):
        # Castle's built-in Joint and the PROTO's Transform round alike but for the odd pixel
        # (one pixel, one level of one channel, was seen); a changed pose moves hundreds.
        changed = np.abs(new - other).max(axis=-1)
        assert changed.max() <= 2 and (changed > 0).sum() <= 10


@needs_castle
def test_a_two_character_loa2_scene_opens_in_seconds(tmp_path: Path) -> None:
    project = composed_project(tmp_path)
    wrl = tmp_path / "c.wrl"
    export_vrml(project, wrl)
    start = time.perf_counter()
    subprocess.run(
        ["xvfb-run", "-a", "view3dscene", str(wrl), "--screenshot", "0", str(tmp_path / "s.png")],
        capture_output=True,
        timeout=120,
        check=True,
        env=QUIET,
    )
    # 75 s with inline PROTOs; about 1 s now (benchmarks/viewer.py measures it against Nancy).
    assert time.perf_counter() - start < 15.0
