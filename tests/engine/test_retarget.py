"""Retargeting BVH captures onto the H-Anim skeleton: what a user sees when the clip plays,
checked by forward kinematics on the H-Anim figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from studio.engine import quaternion as quat
from studio.engine import retarget as rt
from studio.engine.humanoid import PoseResult, Skeleton
from studio.formats.read import bvh

REFERENCE = Path("/work/shared/reference/bvh")
CMU = REFERENCE / "cmu_12_01_walk.bvh"
MIXAMO = REFERENCE / "test_freebvh.bvh"
pytestmark = pytest.mark.skipif(not CMU.exists(), reason="reference BVH files absent")

SKELETON = Skeleton.standard(2)


def at(name: str) -> int:
    return SKELETON.index(name)


@pytest.fixture(scope="module")
def cmu() -> bvh.BvhMotion:
    return bvh.read(CMU)


@pytest.fixture(scope="module")
def walk(cmu: bvh.BvhMotion) -> rt.RetargetedMotion:
    return rt.retarget(cmu)


@pytest.fixture(scope="module")
def pose(walk: rt.RetargetedMotion) -> PoseResult:
    return SKELETON.global_transforms(walk.rotations, walk.root_translation)


def test_clip_keeps_timing_and_names_every_hanim_joint(walk: rt.RetargetedMotion) -> None:
    assert walk.frame_time_s == pytest.approx(1 / 120, rel=1e-4)
    assert walk.rotations.shape == (524, len(SKELETON), 4)
    assert walk.root_translation.shape == (524, 3)
    assert walk.joints == list(SKELETON.names)
    np.testing.assert_allclose(np.linalg.norm(walk.rotations, axis=-1), 1.0)


def test_unmapped_cmu_joints_are_reported(walk: rt.RetargetedMotion) -> None:
    reported = " ".join(walk.warnings)
    for name in ("LHipJoint", "RHipJoint", "LThumb", "RightFingerBase"):
        assert repr(name) in reported
    assert "'LeftUpLeg'" not in reported


def test_walk_travels_metres_along_plus_z(walk: rt.RetargetedMotion) -> None:
    start, end = walk.root_translation[0], walk.root_translation[-1]
    np.testing.assert_allclose(start[[0, 2]], 0.0)
    assert 3.0 < end[2] - start[2] < 5.0
    assert abs(end[0] - start[0]) < 0.3


def test_feet_alternate(pose: PoseResult) -> None:
    lead = pose.joint_positions[:, at("l_ankle"), 2] - pose.joint_positions[:, at("r_ankle"), 2]
    assert lead.max() > 0.3 and lead.min() < -0.3
    steps = np.flatnonzero(np.diff(np.sign(lead[np.abs(lead) > 0.1])))
    assert len(steps) >= 5  # left ahead, then right, ... over some six steps


def test_feet_stay_near_the_floor(pose: PoseResult) -> None:
    for ankle in ("l_ankle", "r_ankle"):
        height = pose.joint_positions[:, at(ankle), 1]
        assert 0.0 < height.min() < 0.2
        assert height.max() < 0.5


def test_knees_never_bend_backwards(pose: PoseResult) -> None:
    positions = pose.joint_positions
    left_of_body = positions[:, at("l_hip")] - positions[:, at("r_hip")]
    for side in "lr":
        thigh = positions[:, at(f"{side}_knee")] - positions[:, at(f"{side}_hip")]
        shin = positions[:, at(f"{side}_ankle")] - positions[:, at(f"{side}_knee")]
        bend = np.cross(thigh, shin)
        sine = np.sum(bend * left_of_body, axis=-1) / np.linalg.norm(left_of_body, axis=-1)
        sine /= np.linalg.norm(thigh, axis=-1) * np.linalg.norm(shin, axis=-1)
        # the shin swings behind the thigh (a forward knee) and never the other way
        assert sine.min() > np.sin(np.radians(-3.0))
        assert sine.max() > np.sin(np.radians(30.0))


def test_figure_stays_upright(pose: PoseResult) -> None:
    head = pose.joint_positions[:, at("skullbase")]
    hips = pose.joint_positions[:, at("HumanoidRoot")]
    assert np.all(head[:, 1] - hips[:, 1] > 0.6)


def test_bones_point_where_the_performers_did(cmu: bvh.BvhMotion, pose: PoseResult) -> None:
    world = np.zeros((cmu.frame_count, len(cmu.joints), 3))
    rotations = cmu.local_rotations()
    turned = rotations.copy()
    for j in range(1, len(cmu.joints)):
        p = cmu.parents[j]
        turned[:, j] = quat.multiply(turned[:, p], rotations[:, j])
        world[:, j] = world[:, p] + quat.rotate(turned[:, p], cmu.offsets[j])
    names = cmu.joint_names
    for b0, b1, h0, h1 in [
        ("LeftUpLeg", "LeftLeg", "l_hip", "l_knee"),
        ("RightLeg", "RightFoot", "r_knee", "r_ankle"),
        ("LeftArm", "LeftForeArm", "l_shoulder", "l_elbow"),
        ("RightForeArm", "RightHand", "r_elbow", "r_wrist"),
        ("Spine", "Spine1", "vt10", "vt1"),
    ]:
        d_b = world[:, names.index(b1)] - world[:, names.index(b0)]
        d_h = pose.joint_positions[:, at(h1)] - pose.joint_positions[:, at(h0)]
        cosine = np.sum(d_b * d_h, -1) / np.linalg.norm(d_b, axis=-1) / np.linalg.norm(d_h, axis=-1)
        assert cosine.min() > np.cos(np.radians(0.1)), b0


def test_t_pose_stays_a_t_pose(cmu: bvh.BvhMotion) -> None:
    rest = bvh.BvhMotion("rest", cmu.joints, cmu.frame_time_s, np.zeros((1, cmu.frames.shape[1])))
    positions = SKELETON.global_transforms(**_fk(rt.retarget(rest))).joint_positions[0]
    for side, outward in (("l", 1.0), ("r", -1.0)):
        shoulder, wrist = positions[at(f"{side}_shoulder")], positions[at(f"{side}_wrist")]
        assert wrist[1] == pytest.approx(shoulder[1], abs=0.02)  # arms out, not hanging down
        assert outward * (wrist[0] - shoulder[0]) > 0.4


def _fk(motion: rt.RetargetedMotion) -> dict[str, np.ndarray]:
    return {"local_rotations": motion.rotations, "root_translation": motion.root_translation}


def test_heading_turns_the_walk(cmu: bvh.BvhMotion) -> None:
    turned = rt.retarget(cmu, heading_rad=np.pi)
    assert turned.root_translation[-1, 2] < -3.0
    positions = SKELETON.global_transforms(**_fk(turned)).joint_positions
    # facing -Z now, so the figure's left hip is at -X
    assert np.all(positions[:, at("l_hip"), 0] < positions[:, at("r_hip"), 0])


def test_loa1_skeleton_drops_missing_spine_joints(cmu: bvh.BvhMotion) -> None:
    loa1 = Skeleton.standard(1)
    motion = rt.retarget(cmu, loa1)
    assert motion.rotations.shape == (524, 18, 4)
    assert any("'Spine1' maps to vt1, which LOA1 lacks" in w for w in motion.warnings)
    head = loa1.global_transforms(**_fk(motion)).joint_positions[:, loa1.index("skullbase")]
    assert np.all(head[:, 1] > 1.2)


def test_mixamo_names_map_after_their_prefix() -> None:
    motion = bvh.read(MIXAMO)
    assert rt.guess_naming(motion.joint_names) == "Mixamo"
    mapping, warnings = rt.joint_mapping(motion.joint_names, SKELETON, rt.MIXAMO_TO_HANIM)
    named = {SKELETON.names[h]: motion.joint_names[b] for h, b in mapping.items()}
    assert named["HumanoidRoot"] == "mixamorig:Hips"
    assert named["l_hip"] == "mixamorig:LeftUpLeg"
    assert named["r_knee"] == "mixamorig:RightLeg"
    assert named["vt1"] == "mixamorig:Spine2"
    assert named["l_wrist"] == "mixamorig:LeftHand"
    assert any("mixamorig:HeadTop_End" in w for w in warnings)
    played = SKELETON.global_transforms(**_fk(rt.retarget(motion))).joint_positions
    assert np.all(played[:, at("skullbase"), 1] > played[:, at("HumanoidRoot"), 1] + 0.6)
    assert played[:, at("l_ankle"), 1].min() < 0.2


def test_cmu_names_guess_cmu(cmu: bvh.BvhMotion) -> None:
    assert rt.guess_naming(cmu.joint_names) == "CMU"
    assert rt.short_name("mixamorig:Hips") == "Hips"
