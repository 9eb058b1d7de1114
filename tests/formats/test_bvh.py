"""The BVH reader: the reference captures parse to what their text says, and every broken file
is reported at the line and column a user would fix."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from studio.core.errors import InputError, Severity
from studio.engine import quaternion as quat
from studio.formats.read import bvh

REFERENCE = Path("/work/shared/reference/bvh")
CMU = REFERENCE / "cmu_12_01_walk.bvh"
MIXAMO = REFERENCE / "test_freebvh.bvh"
needs_reference = pytest.mark.skipif(not CMU.exists(), reason="reference BVH files absent")

SMALL = [
    "HIERARCHY",  # 1
    "ROOT Hips",
    "{",
    "\tOFFSET 0 0 0",
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",  # 5
    "\tJOINT a:Leg",
    "\t{",
    "\t\tOFFSET 0 -1 0",
    "\t\tCHANNELS 3 Yrotation Xrotation Zrotation",
    "\t\tEnd Site",  # 10
    "\t\t{",
    "\t\t\tOFFSET 0 -1 0",
    "\t\t}",
    "\t}",
    "}",  # 15
    "MOTION",
    "Frames: 2",
    "Frame Time: 0.5",
    "1 2 3 0 0 0 0 90 0",
    "4 5 6 10 20 30 40 50 60",  # 20
]


def small(**replace: str) -> str:
    """SMALL with lines replaced (`l5="..."`), or cut after line N (`cut="N"`)."""
    lines = list(SMALL)
    for key, text in replace.items():
        if key.startswith("l"):
            lines[int(key[1:]) - 1] = text
    if "cut" in replace:
        lines = lines[: int(replace["cut"])]
    return "\n".join(lines) + "\n"


def where(text: str) -> tuple[int, int, str]:
    with pytest.raises(InputError) as caught:
        bvh.parse(text, "t.bvh")
    problem = caught.value.problems[0]
    return problem.location.line, problem.location.column, problem.message


def test_small_file_reads_joints_channels_and_frames() -> None:
    motion = bvh.parse(small(), "walk.bvh")
    assert motion.name == "walk"
    assert motion.joint_names == ("Hips", "a:Leg")
    assert list(motion.parents) == [-1, 0]
    assert motion.joints[1].end_site is not None
    np.testing.assert_allclose(motion.joints[1].end_site, [0, -1, 0])
    assert motion.frame_count == 2 and motion.frame_time_s == 0.5 and motion.duration_s == 1.0
    np.testing.assert_allclose(motion.root_positions(), [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_allclose(motion.channel("a:Leg", "Xrotation"), [90, 50])


def test_rotations_follow_each_joints_channel_order() -> None:
    rotations = bvh.parse(small(), "t.bvh").local_rotations()
    assert rotations.shape == (2, 2, 4)
    np.testing.assert_allclose(rotations[1, 0], quat.from_euler([10, 20, 30], "ZXY"))
    np.testing.assert_allclose(rotations[1, 1], quat.from_euler([40, 50, 60], "YXZ"))
    # 90 degrees about X takes the leg's +Y to +Z
    np.testing.assert_allclose(quat.rotate(rotations[0, 1], [0, 1, 0]), [0, 0, 1], atol=1e-12)


def test_mixed_line_endings_and_spaces_read_alike() -> None:
    mixed = "".join(line + ("\r\n" if i % 2 else "\n") for i, line in enumerate(SMALL))
    spaced = small().replace("\t", "    ").replace("\n", "\r")
    expected = bvh.parse(small(), "t.bvh").frames
    np.testing.assert_array_equal(bvh.parse(mixed, "t.bvh").frames, expected)
    np.testing.assert_array_equal(bvh.parse(spaced, "t.bvh").frames, expected)


def test_a_joint_may_lack_some_rotation_channels() -> None:
    text = small(l9="\t\tCHANNELS 1 Xrotation", l19="1 2 3 0 0 0 90", l20="4 5 6 0 0 0 0")
    rotations = bvh.parse(text, "t.bvh").local_rotations()
    np.testing.assert_allclose(rotations[0, 1], quat.from_euler([90, 0, 0], "XYZ"))


@pytest.mark.parametrize(
    ("replace", "line", "column", "words"),
    [
        ({"l1": "HIERARCH"}, 1, 1, "starts with HIERARCHY"),
        ({"cut": "15"}, 15, 2, "no MOTION"),
        ({"l16": "MOTON"}, 16, 1, "expected MOTION"),
        ({"l14": ""}, 16, 1, "never closed"),
        ({"l16": "JOINT Stray", "l17": "MOTION"}, 16, 1, "outside the ROOT's braces"),
        ({"l16": "}"}, 16, 1, "outside the ROOT's braces"),
        ({"l9": "\t\tCHANNELS 3 Yrotation Xrotaton Zrotation"}, 9, 24, "unknown channel"),
        ({"l9": "\t\tCHANNELS 3 Yrotation Yrotation Zrotation"}, 9, 24, "twice"),
        ({"l8": "\t\tOFFSET 0 -1"}, 9, 3, "OFFSET value"),
        ({"l20": "4 5 6 10 20 30 40 50"}, 20, 21, "needs 9 values, this one has 8"),
        ({"l20": "4 5 6 10 20 30 40 50 60 70"}, 20, 25, "needs 9 values, this one has 10"),
        ({"l20": "4 5 6 1O 20 30 40 50 60"}, 20, 7, "not a number: '1O'"),
        ({"l19": "1 2 3 0 nan 0 0 90 0"}, 19, 9, "not a number"),
        ({"l17": "Frames: 3"}, 20, 24, "declares 3 frames but the file ends after 2"),
        ({"l17": "Frames: two"}, 17, 9, "whole number"),
        ({"l17": "Frame: 2"}, 17, 1, "expected 'Frames:'"),
        ({"l18": "Frame Time: 0"}, 18, 13, "must be positive"),
        ({"l18": "Frame Time:  -0.01"}, 18, 14, "must be positive"),
        ({"l18": "Frame Time: fast"}, 18, 13, "must be a number"),
    ],
)
def test_errors_name_their_line_and_column(
    replace: dict[str, str], line: int, column: int, words: str
) -> None:
    got_line, got_column, message = where(small(**replace))
    assert (got_line, got_column) == (line, column), message
    assert words in message


def test_more_frame_lines_than_declared_is_a_warning() -> None:
    motion = bvh.parse(small() + "7 8 9 0 0 0 0 0 0\n", "t.bvh")
    assert motion.frame_count == 2
    (warning,) = motion.warnings
    assert warning.severity is Severity.WARNING
    assert (warning.location.line, warning.location.column) == (21, 1)


def test_error_messages_read_file_line_col() -> None:
    with pytest.raises(InputError) as caught:
        bvh.parse(small(l18="Frame Time: 0"), "walk.bvh")
    assert caught.value.lines()[0].startswith("walk.bvh:18:13: ")


def test_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError):
        bvh.read(tmp_path / "absent.bvh")


@needs_reference
def test_cmu_walk_matches_its_text() -> None:
    motion = bvh.read(CMU)
    assert motion.frame_count == 524
    assert motion.frame_time_s == pytest.approx(1 / 120, rel=1e-4)
    assert len(motion.joints) == CMU.read_text().count("JOINT") + 1  # + the ROOT
    assert motion.joint_names[:3] == ("Hips", "LHipJoint", "LeftUpLeg")
    assert motion.frames.shape == (524, 96)
    lines = CMU.read_text().splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("Frame Time")) + 1
    np.testing.assert_array_equal(
        motion.frames[300], [float(v) for v in lines[first + 300].split()]
    )
    assert not motion.warnings


@needs_reference
def test_cmu_walk_root_travels_metres_forward() -> None:
    path = bvh.read(CMU).root_positions()
    # CMU lengths are about 0.056 m per unit: 63 units is some 3.5 m of walking along +Z
    assert path[-1, 2] - path[0, 2] > 50
    assert np.ptp(path[:, 0]) < 5


@needs_reference
def test_mixamo_names_keep_their_prefix() -> None:
    motion = bvh.read(MIXAMO)
    assert motion.joint_names[0] == "mixamorig:Hips"
    assert "mixamorig:LeftToeBase" in motion.joint_names
    assert motion.frame_count == 69
    assert motion.frame_time_s == pytest.approx(1 / 30, rel=1e-5)
