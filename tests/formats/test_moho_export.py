"""The MOHO switch file: the format Papagayo-NG writes, Preston Blair mouths, ascending frames."""

from __future__ import annotations

from pathlib import Path

from studio.cli import main
from studio.face.visemes import PRESTON_BLAIR
from tests.formats.test_vrml_export import EXAMPLES


def test_the_dat_file_is_a_moho_switch_file(tmp_path: Path) -> None:
    out = tmp_path / "h.dat"
    assert (
        main(
            [
                "export",
                str(EXAMPLES / "hello_world.eml"),
                "--vrml",
                str(tmp_path / "h.wrl"),
                "--dat",
                str(out),
            ]
        )
        == 0
    )
    lines = out.read_text("ascii").splitlines()
    assert lines[0] == "MohoSwitch1"
    frames = [int(line.split()[0]) for line in lines[1:]]
    mouths = [line.split()[1] for line in lines[1:]]
    assert frames == sorted(set(frames)) and frames[0] == 1
    assert set(mouths) <= set(PRESTON_BLAIR.visemes)
    assert mouths[0] == mouths[-1] == "rest" and len(set(mouths)) > 3
