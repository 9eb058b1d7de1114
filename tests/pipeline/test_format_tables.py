"""The exporters' and importers' tables are the one list of formats: `studio export` has a flag
per exporter and any one alone is enough, `studio import` and its errors name every importer's
suffixes, and docs/exports.md lists them all."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from studio.cli import main
from studio.core.errors import UsageError
from studio.formats.write.vrml97.protos import PROTO_FILE
from studio.pipeline.exports import BML_TARGETS, EXPORTERS
from studio.pipeline.motion_import import (
    IMPORTERS,
    MOTION_SUFFIXES,
    import_motion_file,
    importer_for,
)
from tests.conftest import EXAMPLES, REPO


def _help(*command: str) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
        main([*command, "--help"])
    return " ".join(out.getvalue().split())


@pytest.mark.parametrize("name", [e.name for e in EXPORTERS])
def test_any_one_export_format_alone_is_enough(name: str, tmp_path: Path) -> None:
    e = next(e for e in EXPORTERS if e.name == name)
    out = tmp_path / f"hello{e.suffix}"
    assert main(["export", str(EXAMPLES / "hello_world.eml"), f"--{name}", str(out)]) == 0
    # and only what it ships beside: the VRML97 world's PROTO file, the web page's folder
    beside = {PROTO_FILE, f"{out.stem}.files"}
    assert out.name in {p.name for p in tmp_path.iterdir()} and out.stat().st_size > 0
    assert {p.name for p in tmp_path.iterdir()} - {out.name} <= beside


def test_the_export_flags_and_bml_targets_come_from_the_tables() -> None:
    text = _help("export")
    for e in EXPORTERS:
        assert f"--{e.name} OUT{e.suffix}" in text and e.title in text
    assert "{" + ",".join(BML_TARGETS) + "}" in text


def test_the_importers_read_wrl_gz_and_wrz_in_any_case() -> None:
    assert {".wrl", ".wrl.gz", ".wrz", ".x3d", ".bvh"} <= set(MOTION_SUFFIXES)
    vrml = importer_for("nancy.wrl")
    assert vrml is not None and importer_for("NANCY.WRZ") is vrml
    assert importer_for("x.wrl.gz") is vrml and importer_for("walk.fbx") is None


def test_a_file_no_importer_reads_is_refused_naming_every_suffix() -> None:
    with pytest.raises(UsageError) as caught:
        import_motion_file("walk.fbx")
    for suffix in MOTION_SUFFIXES:
        assert suffix in str(caught.value)
    text = _help("import")
    assert all(i.title in text for i in IMPORTERS)


def test_docs_list_every_format_of_the_tables() -> None:
    doc = (REPO / "docs" / "exports.md").read_text("utf-8")
    for e in EXPORTERS:
        assert f"--{e.name}" in doc and f"`{e.suffix}`" in doc
    for suffix in MOTION_SUFFIXES:
        assert f"`{suffix}`" in doc
    assert all(f"`{t}`" in doc for t in BML_TARGETS)
