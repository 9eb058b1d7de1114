"""The built-in motion library, checked the way a viewer would see it: by forward kinematics."""

from __future__ import annotations

import numpy as np
import pytest

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton, map_to_loa
from studio.engine.library import builtin_library
from studio.engine.limits import check_limits, standard_limits, to_euler
from studio.engine.motion import LoopMode, Motion

NAMES = [
    "walk",
    "run",
    "jump",
    "wave",
    "sit_down",
    "stand_up",
    "kick",
    "knock",
    "hammer",
    "point",
    "nod",
    "shake_head",
    "scratch_head",
    "pick_up",
    "put_down",
    "put_on",
    "give",
    "push",
    "pull",
    "throw",
    "bow",
    "clap",
    "drink",
    "lie_down",
    "sleep",
    "look_around",
    "stand",
    "turn",
]
RATE_HZ = 60.0
SK2 = Skeleton.standard(2)
SK1 = Skeleton.standard(1)


def frames(motion: Motion) -> np.ndarray:
    return np.arange(0.0, motion.duration_s + 1e-9, 1.0 / RATE_HZ)


def pose(motion: Motion, t: np.ndarray, skeleton: Skeleton = SK2) -> np.ndarray:
    """World joint centres (F, J, 3) of the motion on a skeleton at times t."""
    rotations, translation = motion.sample(t)
    local = map_to_loa(motion.joints, skeleton).retarget(rotations)
    return skeleton.global_transforms(local, translation).joint_positions


def at(positions: np.ndarray, joint: str, skeleton: Skeleton = SK2) -> np.ndarray:
    return positions[..., skeleton.index(joint), :]


@pytest.fixture(scope="module")
def library() -> dict[str, Motion]:
    return dict(builtin_library())


def test_library_has_every_motion(library: dict[str, Motion]) -> None:
    assert set(NAMES) <= set(library)


@pytest.mark.parametrize("name", NAMES)
def test_motion_loads_plays_on_both_loas_and_stays_in_limits(
    library: dict[str, Motion], name: str
) -> None:
    motion = library[name]
    assert set(motion.registration.values()) <= {0, 1, 2}
    assert all(SK2.has(j) for j in [*motion.registration, *motion.joints])
    assert all(j in standard_limits() for j in motion.joints)
    t = frames(motion)
    rotations, _ = motion.sample(t)
    assert check_limits(motion.joints, rotations) == []
    on_loa1 = pose(motion, t, SK1)
    on_loa2 = pose(motion, t, SK2)
    assert np.all(np.isfinite(on_loa1))
    if all(SK1.has(j) for j in motion.joints):  # LOA1 motions land the same on both
        for joint in ("r_wrist", "l_ankle", "skullbase"):
            assert np.allclose(at(on_loa1, joint, SK1), at(on_loa2, joint), atol=1e-6)
    assert on_loa2[..., 1].min() > -0.02, "nothing goes through the floor"


def test_to_euler_inverts_from_euler() -> None:
    angles = np.random.default_rng(1).uniform(-85, 85, (200, 3))
    for order in ("XYZ", "ZXY", "YZX", "XZY"):
        assert np.allclose(to_euler(quat.from_euler(angles, order), order), angles)


def test_limits_catch_a_backward_knee() -> None:
    bent_back = quat.from_euler(np.array([[-20.0, 0.0, 0.0]]), "XYZ")
    violations = check_limits(["l_knee"], bent_back[None])
    assert violations and violations[0].joint == "l_knee" and violations[0].axis == "X"


def test_walk_plants_each_stance_foot_and_advances(library: dict[str, Motion]) -> None:
    walk = library["walk"]
    assert walk.loop is LoopMode.CYCLE and not walk.bounded
    t = frames(walk)
    p = pose(walk, t)
    floor = SK2.center("l_ankle")[1] + 0.005
    down = {}
    for foot in ("l_ankle", "r_ankle"):
        ankle = at(p, foot)
        on = ankle[:, 1] < floor
        down[foot] = on
        edges = np.flatnonzero(np.diff(np.r_[0, on.astype(int), 0]))
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            spot = ankle[start:stop][:, [0, 2]]
            assert np.linalg.norm(spot - spot[0], axis=1).max() < 0.02, f"{foot} slides"
    quarter, three_quarters = len(t) // 4, 3 * len(t) // 4
    assert down["l_ankle"][quarter] and not down["r_ankle"][quarter]
    assert down["r_ankle"][three_quarters] and not down["l_ankle"][three_quarters]
    assert walk.advance_m[2] > 0.8 and abs(walk.advance_m[0]) < 0.02
    travel = at(p, "HumanoidRoot")[-1] - at(p, "HumanoidRoot")[0]
    assert np.allclose(travel, walk.advance_m, atol=1e-3)
    r0, _ = walk.sample(np.array([0.0]))
    r1, _ = walk.sample(np.array([walk.duration_s]))
    assert np.allclose(np.abs(np.sum(r0 * r1, axis=-1)), 1.0, atol=1e-6), "seamless loop"
    knees = to_euler(walk.sample(t)[0][:, walk.joints.index("l_knee")], "XYZ")[:, 0]
    assert knees.min() > -0.5 and knees.max() > 40, "knees flex forward only"


def test_walk_and_wave_merge_as_in_figure_5(library: dict[str, Motion]) -> None:
    walk, wave = library["walk"].registration, library["wave"].registration
    for leg in ("l_hip", "r_hip", "l_knee", "r_knee", "l_ankle", "r_ankle"):
        assert walk[leg] == 2
    for arm in ("r_shoulder", "r_elbow", "r_wrist"):
        assert walk[arm] == 1 and wave[arm] == 2
    assert {j for j, v in wave.items() if v == 2} == {"r_shoulder", "r_elbow", "r_wrist"}


def test_wave_raises_the_hand_above_the_head(library: dict[str, Motion]) -> None:
    wave = library["wave"]
    t = frames(wave)
    p = pose(wave, t)
    above = at(p, "r_wrist")[:, 1] > at(p, "skullbase")[:, 1] + 0.1
    assert above.mean() > 0.5
    elbow = to_euler(wave.sample(t)[0][:, wave.joints.index("r_elbow")], "XYZ")[:, 0]
    assert np.all((-elbow >= -0.5) & (-elbow <= 150)), "the elbow only flexes"


def test_jump_leaves_the_ground_and_lands(library: dict[str, Motion]) -> None:
    jump = library["jump"]
    p = pose(jump, frames(jump))
    feet = [
        SK2.index(j) for j in SK2.names if j[2:] in {"ankle", "subtalar", "midtarsal", "metatarsal"}
    ]
    lowest_foot = p[:, feet, 1].min(axis=1)
    assert lowest_foot.max() > 0.05
    assert lowest_foot[-1] < 0.01


def test_sit_down_ends_on_a_chair(library: dict[str, Motion]) -> None:
    p = pose(library["sit_down"], np.array([library["sit_down"].duration_s]))
    assert 0.4 <= at(p, "sacroiliac")[0, 1] <= 0.55
    thigh = at(p, "l_knee")[0] - at(p, "l_hip")[0]
    assert abs(thigh[1]) < 0.1 * np.linalg.norm(thigh), "thighs level"


@pytest.mark.parametrize("name", ["lie_down", "sleep"])
def test_lying_ends_on_the_back(library: dict[str, Motion], name: str) -> None:
    p = pose(library[name], np.array([library[name].duration_s]))[0]
    assert at(p, "skullbase")[1] < 0.4
    body = at(p, "skullbase") - at(p, "sacroiliac")
    assert abs(body[1]) < 0.25 * np.linalg.norm(body), "body horizontal"


def test_nod_moves_only_the_head_and_neck(library: dict[str, Motion]) -> None:
    nod = library["nod"]
    assert set(nod.joints) <= {"skullbase", "vc4", "vc2", "vc1", "vc3"}
    assert nod.translation is None or np.allclose(nod.translation.values, 0)


def test_clap_brings_the_hands_together(library: dict[str, Motion]) -> None:
    clap = library["clap"]
    p = pose(clap, np.array([0.5, 0.83, 0.35]))
    gap = np.linalg.norm(at(p, "l_wrist") - at(p, "r_wrist"), axis=-1)
    assert gap[0] < 0.1 and gap[1] < 0.1 and gap[2] > 0.25
    assert np.all(at(p, "r_wrist")[:2, 2] > 0.15), "in front of the chest"


def test_look_around_turns_left_then_right(library: dict[str, Motion]) -> None:
    look = library["look_around"]
    rotations, _ = look.sample(np.array([1.3, 2.9]))
    local = map_to_loa(look.joints, SK2).retarget(rotations)
    world = SK2.global_transforms(local).global_rotations[:, SK2.index("skullbase")]
    facing = quat.rotate(world, np.array([0.0, 0.0, 1.0]))
    assert facing[0, 0] > 0.5 and facing[1, 0] < -0.5  # +X is the figure's left
    assert np.all(facing[:, 2] > np.cos(np.deg2rad(85)))


def test_the_library_lists_every_shipped_motion_from_its_header_as_the_full_read_says() -> None:
    """The Library dock lists animations (category, length) without reading their curves; what
    it shows must be what reading the whole file gives."""
    from studio.engine.library import builtin_library

    listed = builtin_library.__wrapped__()  # a fresh library: nothing read yet
    for name in listed:
        summary = listed.summary(name)
        motion = listed[name]
        assert (summary.category, summary.duration_s) == (motion.category, motion.duration_s)
    assert listed.summary("wave").category == "gesture"
