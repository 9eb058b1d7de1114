"""The X3D export: the same world in XML with HAnim 2.0 nodes, readable by lxml."""

from __future__ import annotations

from pathlib import Path

from lxml import etree

from studio.cli import main
from tests.formats.test_vrml_export import EXAMPLES


def test_the_x3d_is_immersive_with_hanim_and_uses_hanim_2_0_names(tmp_path: Path) -> None:
    out = tmp_path / "w.x3d"
    assert (
        main(
            [
                "export",
                str(EXAMPLES / "walk_and_wave.eml"),
                "--vrml",
                str(tmp_path / "w.wrl"),
                "--x3d",
                str(out),
            ]
        )
        == 0
    )
    root = etree.parse(str(out)).getroot()
    assert root.get("profile") == "Immersive" and root.get("version") == "3.3"
    assert root.find("head/component").get("name") == "H-Anim"
    humanoid = root.find("Scene/HAnimHumanoid")
    assert humanoid is not None and humanoid.get("version") == "2.0"
    names = {j.get("name") for j in humanoid.iter("HAnimJoint") if j.get("name")}
    assert {"humanoid_root", "l_radiocarpal", "r_knee"} <= names
    assert "l_wrist" not in names
    routes = root.findall("Scene/ROUTE")
    assert any(
        r.get("toNode") == "hanim_r_radiocarpal" and r.get("toField") == "set_rotation"
        for r in routes
    )
    assert len(root.findall("Scene/TimeSensor")) == 1
