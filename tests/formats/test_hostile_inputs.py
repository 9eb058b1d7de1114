"""Issue 20's hostile inputs to the importers and the EML reader (cases 1-5 and 7): each gives a
located error (`FILE:LINE:COL`, the line within the file) or imports into a project that
validates, never another exception."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from benchmarks.fuzz import check_eml, check_motion_import
from studio.core.errors import InputError
from studio.formats.read import bvh, vrml97
from studio.pipeline.motion_import import import_motion_file
from tests.conftest import EXAMPLES

HEADER = "#VRML V2.0 utf8\n"
ELBOW = (
    "DEF Clock TimeSensor { cycleInterval 1 loop TRUE }\n"
    "DEF ElbowRot OrientationInterpolator { key [ 0 7 ] keyValue [ 1 0 0 0  1 0 0 1 ] }\n"
    'DEF hanim_l_elbow Joint { name "l_elbow" }\n'
    "ROUTE Clock.fraction_changed TO ElbowRot.set_fraction\n"
    "ROUTE ElbowRot.value_changed TO hanim_l_elbow.set_rotation\n"
)
BVH_LEGS = (
    "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n"
    "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "JOINT LeftUpLeg\n{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "JOINT LeftLeg\n{\nOFFSET 0 -4 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "End Site\n{\nOFFSET 0 -4 0\n}\n}\n}\n}\nMOTION\nFrames: {frames}\nFrame Time: {time}\n"
)
FRAME = "0 9 0 0 0 0 0 0 0 0 0 0\n"


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, "utf-8")
    return path


def error_of(path: Path) -> InputError:
    """The located error importing `path` gives (the oracle checks the line is in the file)."""
    assert check_motion_import(path, path.parent) == "error"
    with pytest.raises(InputError) as caught:
        import_motion_file(path)
    return caught.value


def bvh_text(frames: int, frame_time: str) -> str:
    head = BVH_LEGS.replace("{frames}", str(frames)).replace("{time}", frame_time)
    return head + FRAME * frames


# -- case 1: deep VRML nesting ---------------------------------------------------------------


def test_170_nested_transforms_are_a_located_error(tmp_path: Path) -> None:
    text = HEADER + "Transform { children [\n" * 170 + "] }\n" * 170
    path = write(tmp_path, "deep.wrl", text)
    error = error_of(path)
    assert re.match(rf"{re.escape(str(path))}:102:1: nodes and PROTOs are nested", error.lines()[0])


def test_nesting_an_h_anim_figure_needs_still_reads(tmp_path: Path) -> None:
    scene = vrml97.parse(HEADER + "Transform { children [\n" * 90 + "] }\n" * 90, "ok.wrl")
    assert len(scene.find("Transform")) == 90


def test_400_nested_protos_are_counted(tmp_path: Path) -> None:
    text = HEADER + "PROTO P [ ] {\n" * 400 + "Group { }\n" + "}\n" * 400
    error = error_of(write(tmp_path, "protos.wrl", text))
    assert "nested more than 100 deep" in error.lines()[0]


# -- case 2: deep and huge BVH ----------------------------------------------------------------


def test_1000_nested_bvh_joints_read_without_recursion(tmp_path: Path) -> None:
    joint = "JOINT j{0}\n{{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n"
    text = "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n"
    text += "".join(joint.format(i) for i in range(1000)) + "}\n" * 1001
    text += "MOTION\nFrames: 1\nFrame Time: 0.1\n" + "0 " * 1001 + "\n"
    motion = bvh.parse(text, "deep.bvh")
    assert motion.frame_count == 1 and len(motion.joints) == 1001
    assert motion.joints[-1].parent == 999
    # Importing it: no leg maps onto H-Anim, which is a located error, not a crash.
    assert "cannot size the BVH figure" in error_of(write(tmp_path, "deep.bvh", text)).lines()[0]


def test_a_2_gb_bvh_is_refused_before_it_is_read(tmp_path: Path) -> None:
    path = tmp_path / "huge.bvh"
    with path.open("wb") as f:
        f.truncate(2 << 30)  # sparse: no disk used
    start = time.perf_counter()
    error = error_of(path)
    assert time.perf_counter() - start < 2.0
    assert error.lines() == [f"{path}:1:1: file is 2.0 GB, over the 64.0 MB limit"]
    os.remove(path)


# -- case 3 and the BVH frame time ----------------------------------------------------------


def test_bvh_with_no_frames_is_a_located_error(tmp_path: Path) -> None:
    path = write(tmp_path, "empty.bvh", bvh_text(0, "0.033"))
    line = bvh_text(0, "0.033").splitlines().index("Frames: 0") + 1
    assert error_of(path).lines() == [f"{path}:{line}:9: 'Frames: 0': the file holds no motion"]


@pytest.mark.parametrize("frame_time", ["1e-300", "5000"])
def test_bvh_frame_times_out_of_range_are_located_errors(tmp_path: Path, frame_time: str) -> None:
    path = write(tmp_path, "time.bvh", bvh_text(3, frame_time))
    assert "the frame time must lie within" in error_of(path).lines()[0]


def test_a_long_capture_over_the_longest_motion_is_refused(tmp_path: Path) -> None:
    path = write(tmp_path, "long.bvh", bvh_text(400, "10"))  # 3,990 s, over the hour
    assert "duration_s: 3990.0 is out of range (0.001 to 3600.0)" in error_of(path).lines()[0]


def test_a_good_bvh_imports_into_a_project_that_validates(tmp_path: Path) -> None:
    path = write(tmp_path, "good.bvh", bvh_text(3, "0.033"))
    assert check_motion_import(path, tmp_path) == "project"


# -- cases 4 and 5: keys the motion file would refuse ---------------------------------------


def test_empty_root_position_keys_are_skipped(tmp_path: Path) -> None:
    text = (
        HEADER
        + ELBOW.replace("key [ 0 7 ]", "key [ 0 1 ]")
        + (
            "DEF RootPos PositionInterpolator { key [ ] keyValue [ ] }\n"
            'DEF hanim_HumanoidRoot Joint { name "HumanoidRoot" }\n'
            "ROUTE Clock.fraction_changed TO RootPos.set_fraction\n"
            "ROUTE RootPos.value_changed TO hanim_HumanoidRoot.set_translation\n"
        )
    )
    path = write(tmp_path, "root.wrl", text)
    assert check_motion_import(path, tmp_path) == "project"
    result = import_motion_file(path)
    assert result.motions[0].translation is None
    assert any("no keys" in w.message for w in result.warnings)


def test_empty_root_position_keys_in_x3d_are_skipped(tmp_path: Path) -> None:
    text = (
        '<?xml version="1.0"?>\n<X3D><Scene>\n<TimeSensor DEF="Clock" cycleInterval="1"/>\n'
        '<PositionInterpolator DEF="Pos" key="" keyValue=""/>\n'
        '<HAnimJoint DEF="hanim_HumanoidRoot" name="HumanoidRoot"/>\n'
        '<ROUTE fromNode="Clock" fromField="fraction_changed" toNode="Pos" toField="set_fraction"/>\n'
        '<ROUTE fromNode="Pos" fromField="value_changed" toNode="hanim_HumanoidRoot"'
        ' toField="set_translation"/>\n</Scene></X3D>\n'
    )
    assert check_motion_import(write(tmp_path, "root.x3d", text), tmp_path) == "empty"


def test_key_times_past_the_cycle_are_a_located_error(tmp_path: Path) -> None:
    path = write(tmp_path, "elbow.wrl", HEADER + ELBOW)
    message = error_of(path).lines()[0]
    assert message.startswith(f"{path}:2:11: ")  # the TimeSensor, where the animation is
    assert "key times must lie within 0 to 1.0 s" in message


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("cycleInterval 1 ", "cycleInterval 1e30 ", "duration_s"),
        ("cycleInterval 1 ", "cycleInterval 1e400 ", "too large to be a number"),
        ("key [ 0 1 ]", "key [ 0 0x" + "f" * 300 + " ]", "too large to be a number"),
    ],
)
def test_numbers_out_of_range_are_located_errors(
    tmp_path: Path, old: str, new: str, expected: str
) -> None:
    path = write(
        tmp_path, "n.wrl", HEADER + ELBOW.replace("key [ 0 7 ]", "key [ 0 1 ]").replace(old, new)
    )
    assert expected in error_of(path).lines()[0]


def test_an_interpolator_without_keys_imports_nothing(tmp_path: Path) -> None:
    text = HEADER + ELBOW.replace("key [ 0 7 ] keyValue [ 1 0 0 0  1 0 0 1 ]", "")
    assert check_motion_import(write(tmp_path, "nokeys.wrl", text), tmp_path) == "empty"


def test_studio_import_exits_2_with_the_place(tmp_path: Path) -> None:
    path = write(tmp_path, "elbow.wrl", HEADER + ELBOW)
    run = subprocess.run(
        [sys.executable, "-m", "studio", "import", str(path), "-o", str(tmp_path / "p.eml")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 2, run.stderr
    assert re.search(rf"^{re.escape(str(path))}:2:11: ", run.stderr, re.MULTILINE), run.stderr
    assert not (tmp_path / "p.eml").exists()


# -- case 7: XInclude in EML ----------------------------------------------------------------


def test_xinclude_in_eml_is_a_located_schema_error(tmp_path: Path) -> None:
    text = (EXAMPLES / "dialogue.eml").read_text("utf-8")
    text = re.sub(r"<eml\b", '<eml xmlns:xi="http://www.w3.org/2001/XInclude"', text, count=1)
    text = text.replace("<title>", '<title><xi:include href="file:///etc/passwd" parse="text"/>', 1)
    path = write(tmp_path, "xi.eml", text)
    assert check_eml(path, tmp_path) == "error"
    from studio.formats import eml

    with pytest.raises(InputError) as caught:
        eml.read(path)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "xi:include" in t)
    assert caught.value.lines()[0].startswith(f"{path}:{line}:")
    assert "root:" not in str(caught.value)  # nothing of the included file is read


def test_deep_x3d_nesting_is_a_located_error(tmp_path: Path) -> None:
    text = '<?xml version="1.0"?>\n<X3D><Scene>\n' + "<Transform>\n" * 150
    text += "</Transform>\n" * 150 + "</Scene></X3D>\n"
    error = error_of(write(tmp_path, "deep.x3d", text))
    assert error.lines()[0].startswith(f"{tmp_path / 'deep.x3d'}:103:")
    assert "nested more than 100 deep" in error.lines()[0]
