"""H-Anim skeletons, forward kinematics, LOA mapping and sites, checked against the reference figures."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton, UnknownJointError, map_to_loa
from studio.engine.sites import (
    PAPER_SITES,
    UnknownSiteError,
    rest_site_position,
    site_parent,
    site_position,
)

HANIM = Path(__file__).resolve().parents[2].parent / "shared" / "reference" / "hanim"
FINGER = re.compile(r"[lr]_(thumb|index|middle|ring|pinky)\d")


def figure(file_name: str) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """Joint centres and site positions of a reference x3d figure, by their names there."""
    path = HANIM / file_name
    if not path.exists():
        pytest.skip(f"reference figure {path} is not here")
    root = etree.parse(str(path)).getroot()
    joints = {
        j.get("name"): [float(v) for v in j.get("center", "0 0 0").split()]
        for j in root.iter("HAnimJoint")
        if j.get("name")
    }
    sites = {
        s.get("name"): [float(v) for v in s.get("translation", "0 0 0").split()]
        for s in root.iter("HAnimSite")
        if s.get("name")
    }
    return joints, sites


def spec_table(section: str) -> dict[str, int]:
    """HAnim 2.0 joint name -> LOA from one hierarchy table of the standard (markdown copy)."""
    path = HANIM / "HAnimHierarchyWeb3d-19774-V2.0.md"
    if not path.exists():
        pytest.skip(f"{path} is not here")
    text = path.read_text(encoding="utf-8", errors="replace")
    body = text.split(f"## {section}", 1)[1].split("\n## ", 1)[0]
    return {m[1]: int(m[0]) for m in re.findall(r"\[LOA-(\d)\] (\w+) :", body)}


@pytest.fixture(scope="module")
def loa1() -> Skeleton:
    return Skeleton.standard(1)


@pytest.fixture(scope="module")
def loa2() -> Skeleton:
    return Skeleton.standard(2)


def test_hierarchy_uses_h_anim_names(loa1: Skeleton, loa2: Skeleton) -> None:
    for skeleton in (loa1, loa2):
        assert skeleton.names[0] == "HumanoidRoot" and skeleton.parent("HumanoidRoot") is None
        assert skeleton.parent("l_knee") == "l_hip"
        assert skeleton.parent("r_ankle") == "r_knee"
        assert skeleton.parent("l_hip") == "sacroiliac"
        assert skeleton.parent("r_elbow") == "r_shoulder"
        assert all(p < j for j, p in enumerate(skeleton.parents))
    assert loa1.children("vl5") == ("skullbase", "l_shoulder", "r_shoulder")
    assert loa2.parent("skullbase") == "vc2"
    assert loa2.parent("l_shoulder") == "l_acromioclavicular"
    assert loa2.children("r_index1") == ("r_index2",)
    assert loa2.children("l_wrist")[0] == "l_thumb1" and len(loa2.children("l_wrist")) == 5


def test_hanim_2_0_names_for_x3d_export(loa2: Skeleton) -> None:
    renamed = dict(zip(loa2.names, loa2.names_2_0, strict=True))
    assert renamed["HumanoidRoot"] == "humanoid_root"
    assert renamed["l_ankle"] == "l_talocrural"
    assert renamed["r_wrist"] == "r_radiocarpal"
    assert renamed["l_midtarsal"] == "l_metatarsophalangeal"
    assert renamed["r_index3"] == "r_carpal_distal_interphalangeal_2"
    assert loa2.index("l_talocrural") == loa2.index("l_ankle")
    assert all(loa2.index(alias) == j for j, alias in enumerate(loa2.names_2_0))


def test_loa2_is_the_standards_figure_4_11(loa1: Skeleton, loa2: Skeleton) -> None:
    table = spec_table("4.9.6.2 LOA-2 hierarchy")
    assert set(loa2.names_2_0) == set(table)
    assert {n for n in loa2.names_2_0 if table[n] <= 1} == set(loa1.names_2_0)
    assert (len(loa1), len(loa2)) == (18, 71)
    assert sum(1 for n in loa2.names if FINGER.fullmatch(n)) == 38
    assert {"l_sternoclavicular", "r_acromioclavicular", "vt6", "vc2"} <= set(loa2.names)


def test_joint_sets_against_the_diamondman_figures(loa1: Skeleton, loa2: Skeleton) -> None:
    diamond1 = set(figure("DiamondManLOA_1.x3d")[0])
    diamond2 = set(figure("DiamondManLOA_2.x3d")[0])
    assert len(diamond1) == 20 and len(diamond2) == 50
    # DiamondManLOA_1 is the standard's 18 plus vl1 and vc4 hung off the root, off-standard.
    assert diamond1 - set(loa1.names) == {"vl1", "vc4"} and set(loa1.names) <= diamond1
    # DiamondManLOA_2 has every vertebra (LOA3's) but fingers on the left hand only.
    loa3_only = {n for n, level in spec_table("4.9.6.3 LOA-3 hierarchy").items() if level == 3}
    assert diamond2 - set(loa2.names) <= loa3_only
    assert diamond2 & set(loa2.names) >= {"l_thumb3", "l_index3", "l_subtalar", "vt1"}


def test_centres_are_the_reference_figures(loa2: Skeleton) -> None:
    joints, _ = figure("HAnim1SpecificationLOA3Invisible.x3d")
    assert np.allclose(loa2.center("HumanoidRoot"), joints["humanoid_root"])
    for name in ("l_knee", "r_wrist", "skullbase", "vt1", "l_index3", "r_metatarsal"):
        assert np.allclose(loa2.center(name), joints[name]), name


def test_rest_pose_puts_every_joint_at_its_centre(loa1: Skeleton, loa2: Skeleton) -> None:
    for skeleton in (loa1, loa2):
        rotations, positions = skeleton.global_transforms(skeleton.rest_rotations((3,)))
        assert positions.shape == (3, len(skeleton), 3)
        assert np.allclose(positions, skeleton.centers, atol=1e-12)
        assert np.allclose(rotations, quat.identity())


def test_raising_the_left_arm_sideways(loa2: Skeleton) -> None:
    rotations = loa2.rest_rotations()
    rotations[loa2.index("l_shoulder")] = quat.from_axis_angle([0, 0, 1], math.pi / 2)
    _, positions = loa2.global_transforms(rotations)
    shoulder, wrist = loa2.center("l_shoulder"), loa2.center("l_wrist")
    hang = wrist - shoulder  # the arm hangs down: about (0, -0.57, 0)
    expected = shoulder + np.array([-hang[1], hang[0], hang[2]])  # +90 deg about Z
    assert np.allclose(positions[loa2.index("l_wrist")], expected)
    # The arm now points out to the figure's left (+X) at shoulder height.
    assert positions[loa2.index("l_wrist"), 1] == pytest.approx(shoulder[1], abs=0.01)
    assert positions[loa2.index("l_wrist"), 0] > shoulder[0] + 0.5
    assert np.allclose(positions[loa2.index("r_wrist")], loa2.center("r_wrist"))
    assert np.allclose(positions[loa2.index("l_shoulder")], shoulder)


def naive_forward_kinematics(
    skeleton: Skeleton, local: np.ndarray, translation: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Oracle: 4x4 matrices, one joint of one frame at a time, T(c) R T(-c) as H-Anim writes it."""
    frames, count = local.shape[:2]
    matrices = np.zeros((frames, count, 3, 3))
    positions = np.zeros((frames, count, 3))
    for f in range(frames):
        world: list[np.ndarray] = []
        for j in range(count):
            c = skeleton.centers[j]
            joint = np.eye(4)
            joint[:3, :3] = quat.to_matrix(local[f, j])
            joint[:3, 3] = c - joint[:3, :3] @ c
            if skeleton.parents[j] < 0:
                move = np.eye(4)
                move[:3, 3] = translation[f]
                world.append(move @ joint)
            else:
                world.append(world[skeleton.parents[j]] @ joint)
            matrices[f, j] = world[j][:3, :3]
            positions[f, j] = (world[j] @ np.append(c, 1.0))[:3]
    return matrices, positions


def test_vectorised_fk_equals_a_per_joint_loop(loa2: Skeleton) -> None:
    rng = np.random.default_rng(2024)
    local = quat.from_axis_angle(
        rng.normal(size=(120, len(loa2), 3)), rng.uniform(-1, 1, (120, 71))
    )
    translation = rng.normal(scale=0.3, size=(120, 3))
    rotations, positions = loa2.global_transforms(local, translation)
    expected_matrices, expected_positions = naive_forward_kinematics(loa2, local, translation)
    assert np.allclose(positions, expected_positions, atol=1e-12)
    assert np.allclose(quat.to_matrix(rotations), expected_matrices, atol=1e-12)


def test_fk_takes_any_leading_axes(loa1: Skeleton) -> None:
    local = quat.from_axis_angle([1, 0, 0], np.linspace(0, 1, 2 * 3 * 18).reshape(2, 3, 18))
    _, positions = loa1.global_transforms(local, np.zeros(3))
    _, single = loa1.global_transforms(local[1, 2])
    assert positions.shape == (2, 3, 18, 3) and np.allclose(positions[1, 2], single)
    with pytest.raises(ValueError):
        loa1.global_transforms(np.zeros((5, 71, 4)))


def test_scale_grows_the_body_from_the_floor() -> None:
    base, tall = Skeleton.standard(2), Skeleton.standard(2, scale=1.1)
    assert Skeleton.standard(2, 1.1) is tall
    assert tall.center("skullbase")[1] == pytest.approx(1.1 * base.center("skullbase")[1])
    assert tall.center("HumanoidRoot")[1] == pytest.approx(1.1 * 0.824)
    assert tall.center("l_metatarsal")[1] == pytest.approx(0.0)  # feet stay on the floor
    assert np.allclose(tall.center("HumanoidRoot")[[0, 2]], base.center("HumanoidRoot")[[0, 2]])
    assert rest_site_position(tall, "skull_tip")[1] == pytest.approx(1.1 * 1.7504)


def test_skeletons_are_immutable(loa1: Skeleton) -> None:
    with pytest.raises(ValueError):
        loa1.centers[0, 0] = 1.0
    with pytest.raises(AttributeError):
        loa1.loa = 2  # type: ignore[misc]


def test_mistakes_a_user_can_make_are_studio_errors(loa1: Skeleton) -> None:
    with pytest.raises(UsageError):
        Skeleton.standard(3)
    with pytest.raises(UsageError):
        Skeleton.standard(1, scale=0.0)
    with pytest.raises(UnknownJointError, match="r_index1"):
        loa1.index("r_index1")
    with pytest.raises(UnknownSiteError):
        rest_site_position(loa1, "l_elbow_tip")


def test_an_loa2_animation_plays_on_loa1_without_its_fingers(
    loa1: Skeleton, loa2: Skeleton
) -> None:
    mapping = map_to_loa(loa2.names, loa1)
    assert set(mapping.skipped) == set(loa2.names) - set(loa1.names)
    assert {n for n in loa2.names if FINGER.fullmatch(n)} <= set(mapping.skipped)
    assert len(mapping.skipped) == 71 - 18
    # A wave and a walk step on LOA1 joints look the same on both bodies; the fingers drop out.
    rng = np.random.default_rng(5)
    animation = quat.from_axis_angle(rng.normal(size=(10, 71, 3)), 0.0)
    for name in ("r_shoulder", "r_elbow", "l_hip", "r_index2"):
        animation[:, loa2.index(name)] = quat.from_axis_angle(
            rng.normal(size=3), rng.uniform(size=10)
        )
    on_loa1 = loa1.global_transforms(mapping.retarget(animation)).joint_positions
    on_loa2 = loa2.global_transforms(animation).joint_positions
    shared = [loa2.index(n) for n in loa1.names]
    assert np.allclose(on_loa1, on_loa2[:, shared])


def test_hand_head_and_foot_sites_sit_where_the_figure_puts_them(loa2: Skeleton) -> None:
    _, sites = figure("HAnim1SpecificationLOA3Invisible.x3d")
    for paper_name, figure_name in PAPER_SITES.items():
        assert np.allclose(rest_site_position(loa2, paper_name), sites[figure_name]), paper_name
    wrist = loa2.center("r_wrist")
    for name in ("r_metacarpal_pha2", "r_metacarpal_pha5", "r_index_distal_tip"):
        position = rest_site_position(loa2, name)
        assert np.linalg.norm(position - wrist) < 0.2 and position[0] < 0, name
    skull = rest_site_position(loa2, "hanim skull tip")
    assert skull[1] > loa2.center("skullbase")[1] + 0.1
    assert rest_site_position(loa2, "l_forefoot_tip")[2] > loa2.center("l_ankle")[2] + 0.15


def test_sites_ride_on_the_nearest_joint_the_body_has(loa1: Skeleton, loa2: Skeleton) -> None:
    assert site_parent(loa2, "l_index_distal_tip") == "l_index3"
    assert site_parent(loa1, "l_index_distal_tip") == "l_wrist"
    assert site_parent(loa1, "r_forefoot_tip") == "r_midtarsal"
    assert np.allclose(
        rest_site_position(loa1, "l_index_distal_tip"),
        rest_site_position(loa2, "l_index_distal_tip"),
    )


def test_a_pointing_fingertip_follows_the_arm(loa2: Skeleton) -> None:
    angles = np.linspace(0.0, math.pi / 2, 4)
    rotations = loa2.rest_rotations((4,))
    rotations[:, loa2.index("r_shoulder")] = quat.from_axis_angle([1, 0, 0], -angles)
    pose = loa2.global_transforms(rotations)
    tips = site_position(loa2, pose, "r_index_distal_tip")
    shoulder = loa2.center("r_shoulder")
    reach = rest_site_position(loa2, "r_index_distal_tip") - shoulder
    assert tips.shape == (4, 3)
    assert np.allclose(np.linalg.norm(tips - shoulder, axis=1), np.linalg.norm(reach))
    # Swung forward by 90 degrees, the arm points to the front (+Z) at shoulder height.
    assert tips[-1, 2] > shoulder[2] + 0.6 and tips[-1, 1] == pytest.approx(shoulder[1], abs=0.05)


def test_space_sites_surround_the_figure(loa2: Skeleton) -> None:
    root = loa2.center("HumanoidRoot")
    front, back = rest_site_position(loa2, "x_front"), rest_site_position(loa2, "x_back")
    left, right = rest_site_position(loa2, "x_left"), rest_site_position(loa2, "x_right")
    assert front[2] > root[2] + 0.5 and back[2] < root[2] - 0.5
    assert left[0] > 0.5 and right[0] < -0.5
    assert np.allclose(rest_site_position(loa2, "x_bottom"), [root[0], 0.0, root[2]])
    assert rest_site_position(loa2, "x_far_front")[2] > 2.5
    assert rest_site_position(loa2, "x_far_top")[1] > rest_site_position(loa2, "skull_tip")[1]
    assert all(rest_site_position(loa2, n)[1] == 0.0 for n in ("x_front", "x_far_left"))


def test_space_sites_turn_with_the_root_but_stay_on_the_floor(loa1: Skeleton) -> None:
    rotations = loa1.rest_rotations((3,))
    rotations[0, 0] = quat.from_axis_angle([0, 1, 0], math.pi / 2)  # turned to face +X
    rotations[1, 0] = quat.from_axis_angle([1, 0, 0], 0.2)  # pelvis pitched forward
    rotations[2, 0] = quat.from_axis_angle([0, 0, 1], math.pi / 2)  # lying on its side
    pose = loa1.global_transforms(rotations, [[2.0, 0.0, 0.0], [0.0, -0.3, 0.0], [0, 0, 0]])
    front = site_position(loa1, pose, "x_front")
    assert np.allclose(front[0], [2.0 + 0.6, 0.0, 0.0277], atol=1e-9)
    assert np.allclose(front[1], rest_site_position(loa1, "x_front"))
    assert np.allclose(front[2], rest_site_position(loa1, "x_front"))
