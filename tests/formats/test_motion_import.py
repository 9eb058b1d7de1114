"""Animations nobody here wrote import into the library and play: Nancy's four motions, the dork
figure's wave, Joe's kick and the CMU walk (joint counts, durations, sampled rotations)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.pipeline.motion_import import import_motion_file
from tests.conftest import REFERENCE

ANIMATIONS = REFERENCE / "animations"
pytestmark = pytest.mark.skipif(not ANIMATIONS.is_dir(), reason="shared/reference is not here")


def test_nancy_imports_four_motions_with_the_files_cycle_intervals() -> None:
    result = import_motion_file(ANIMATIONS / "nancy_h-anim.wrl")
    names = [m.name for m in result.motions]
    assert names == ["nancy_stand", "nancy_walk", "nancy_run", "nancy_jump"]
    text = (ANIMATIONS / "nancy_h-anim.wrl").read_text(encoding="latin-1")
    intervals = [float(x) for x in re.findall(r"cycleInterval\s+([\d.]+)", text)]
    assert sorted(m.duration_s for m in result.motions) == pytest.approx(
        sorted(max(x, 1e-3) for x in intervals)
    )
    walk = result.motions[1]
    assert len(walk.rotations) == 17  # every Nancy joint with keys
    assert walk.translation is not None
    assert all(Skeleton.standard(2).has(j) for j in walk.rotations)


def test_a_sampled_rotation_equals_the_files_key() -> None:
    from studio.formats.read import vrml97
    from studio.formats.read.humanoid_motion import extract_humanoid_motion

    scene = vrml97.read(ANIMATIONS / "nancy_h-anim.wrl")
    track = next(t for t in extract_humanoid_motion(scene)[1].tracks if t.joint == "l_knee")
    walk = import_motion_file(ANIMATIONS / "nancy_h-anim.wrl").motions[1]
    k = len(track.times) // 2
    rot, _ = walk.sample(np.array([track.times[k] * walk.duration_s]))
    expected = quat.from_axis_angle(track.values[k, :3], track.values[k, 3])
    got = rot[0, walk.joints.index("l_knee")]
    assert abs(float(np.dot(expected, got))) == pytest.approx(1.0, abs=1e-6)


def test_the_walk_bends_knees_and_the_jump_leaves_the_ground() -> None:
    motions = {m.name: m for m in import_motion_file(ANIMATIONS / "nancy_h-anim.wrl").motions}
    walk, jump = motions["nancy_walk"], motions["nancy_jump"]
    t = np.linspace(0, walk.duration_s, 50)
    rot, _ = walk.sample(t)
    knee = np.degrees(quat.to_axis_angle(rot[:, walk.joints.index("l_knee")])[:, 3])
    assert knee.max() > 30
    _, lift = jump.sample(np.linspace(0, jump.duration_s, 50))
    assert lift[:, 1].max() > 0.05


def test_dork_wave_drives_the_right_arm() -> None:
    (wave,) = import_motion_file(ANIMATIONS / "dork-proto.wrl").motions
    assert set(wave.rotations) == {"r_shoulder", "r_elbow"}
    assert wave.duration_s == pytest.approx(2.0)
    assert wave.registration == {"r_shoulder": 2, "r_elbow": 2}


def test_joe_kick_imports_with_warnings_for_joints_the_skeleton_lacks() -> None:
    result = import_motion_file(ANIMATIONS / "JoeKick.x3d")
    (kick,) = result.motions
    assert kick.duration_s == pytest.approx(3.73, abs=0.01)
    assert {"r_hip", "r_knee", "r_ankle"} <= set(kick.rotations)
    assert any("not an H-Anim LOA2 joint" in w.message for w in result.warnings)


def test_cmu_walk_imports_retargeted(tmp_path: Path) -> None:
    (walk,) = import_motion_file(REFERENCE / "bvh" / "cmu_12_01_walk.bvh").motions
    text = (REFERENCE / "bvh" / "cmu_12_01_walk.bvh").read_text()
    frame_time = float(re.search(r"Frame Time:\s*([\d.]+)", text).group(1))  # type: ignore[union-attr]
    assert walk.duration_s == pytest.approx(523 * frame_time)
    assert walk.translation is not None
    travel = walk.translation.values[-1] - walk.translation.values[0]
    assert travel[2] > 3.0  # metres along +Z, the way the figure faces


def test_unknown_file_kind_is_a_usage_error(tmp_path: Path) -> None:
    from studio.core.errors import UsageError

    with pytest.raises(UsageError, match="not a motion file"):
        import_motion_file(tmp_path / "notes.txt")
