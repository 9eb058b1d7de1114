"""One export of a saved project into every format asked for: all written from one load, or
none when something is wrong or the export is cancelled; warnings are returned, not printed."""

from __future__ import annotations

from pathlib import Path

import pytest

from studio.cli import main
from studio.core.errors import UsageError
from studio.formats.write.vrml97.protos import PROTO_FILE
from studio.pipeline.exports import ExportCancelled, ExportRequest, export_project
from tests.formats.test_vrml_export import EXAMPLES

HELLO = EXAMPLES / "hello_world.eml"


def test_every_format_from_one_export(tmp_path: Path) -> None:
    request = ExportRequest(
        vrml=tmp_path / "h.wrl",
        x3d=tmp_path / "h.x3d",
        bml=tmp_path / "h.bml",
        bml_target="smartbody",
        dat=tmp_path / "h.dat",
        fps=25.0,
    )
    report = export_project(HELLO, request)
    written = [p for p, _n in report.written]
    assert written == [*request.targets(), tmp_path / PROTO_FILE]  # the world's PROTOs beside it
    for path, size in report.written:
        assert path.stat().st_size == size > 0
    assert (tmp_path / "h.wrl").read_bytes().startswith(b"#VRML V2.0 utf8")
    assert b"<X3D" in (tmp_path / "h.x3d").read_bytes()
    assert b"<bml" in (tmp_path / "h.bml").read_bytes()
    assert (tmp_path / "h.dat").read_text("ascii").startswith("MohoSwitch1")


def test_only_bml_needs_no_world(tmp_path: Path) -> None:
    report = export_project(HELLO, ExportRequest(bml=tmp_path / "h.bml"))
    assert [p.name for p, _n in report.written] == ["h.bml"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["h.bml"]


def test_a_missing_folder_writes_nothing(tmp_path: Path) -> None:
    request = ExportRequest(vrml=tmp_path / "h.wrl", bml=tmp_path / "gone" / "h.bml")
    with pytest.raises(UsageError, match="gone"):
        export_project(HELLO, request)
    assert list(tmp_path.iterdir()) == []


def test_cancelled_exports_write_nothing(tmp_path: Path) -> None:
    with pytest.raises(ExportCancelled):
        export_project(HELLO, ExportRequest(vrml=tmp_path / "h.wrl"), cancelled=lambda: True)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("request_", "words"),
    [
        (ExportRequest(), "at least one format"),
        (ExportRequest(bml=Path("x.bml"), bml_target="maya"), "unknown BML target"),
        (ExportRequest(vrml=Path("x.wrl"), fps=0.0), "frame rate must be positive"),
        (ExportRequest(dat=Path("x.dat"), character="nobody"), "no character 'nobody'"),
    ],
)
def test_bad_requests_say_why(request_: ExportRequest, words: str) -> None:
    with pytest.raises(UsageError, match=words):
        export_project(HELLO, request_)


def test_the_command_line_reports_a_missing_folder_with_exit_code_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["export", str(HELLO), "--vrml", str(tmp_path / "no" / "h.wrl")])
    assert code == 2
    err = capsys.readouterr().err
    assert "the folder" in err and "does not exist" in err and "Traceback" not in err
