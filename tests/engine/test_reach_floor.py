"""Picking a cup up off the floor and putting it back down: the squat brings the hand to the
cup's handle, so the cup waits on the floor until the hand is there and goes into it without a
jump, and goes back down onto the floor without a drop; the squat keeps the feet planted, the
body balanced over them, and ends standing."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from studio.composer.compose import compose
from studio.engine.evaluate import BLEND_S, Evaluator
from studio.engine.grasp import site_transform
from studio.engine.humanoid import PoseResult, Skeleton
from studio.engine.library import builtin_library
from studio.engine.limits import check_limits
from studio.engine.motion import Motion
from studio.engine.prop_motion import GRASP_EVENTS, prop_transforms, release_point
from studio.engine.props import catalogue, rest_transform
from studio.engine.sites import site_position
from studio.model.content import AnimationContent
from studio.model.project import Project

RATE_HZ = 60.0
SK = Skeleton.standard(2)
HANDLE = catalogue()["cup"].site(catalogue()["cup"].grasp("pick_up").site)
MASS = (
    # (from, to, fraction of body mass, where its centre lies from `from`): Winter's table.
    *((f"{s}_shoulder", f"{s}_elbow", 0.028, 0.436) for s in "lr"),
    *((f"{s}_elbow", f"{s}_wrist", 0.016, 0.43) for s in "lr"),
    *((f"{s}_wrist", f"{s}_metacarpal_pha2_pt", 0.006, 0.5) for s in "lr"),
    *((f"{s}_hip", f"{s}_knee", 0.100, 0.433) for s in "lr"),
    *((f"{s}_knee", f"{s}_ankle", 0.0465, 0.433) for s in "lr"),
    *((f"{s}_ankle", f"{s}_forefoot_tip", 0.0145, 0.5) for s in "lr"),
    ("sacroiliac", "vt1", 0.497, 0.5),
    ("skullbase", "skull_tip", 0.081, 0.5),
)


@dataclass(frozen=True)
class Played:
    """A composed sentence evaluated at 60 fps: the cup, the grip site, the grasp events."""

    project: Project
    ev: Evaluator
    times: np.ndarray
    cup: np.ndarray  # (F, 3) the cup's origin
    grip: np.ndarray  # (F, 3) the right grip site
    events: dict[str, float]  # animation -> when its hand takes or lets go

    def at(self, t: float) -> int:
        return int(np.argmin(np.abs(self.times - t)))


def _play(text: str) -> Played:
    p = Project()
    composition = compose(text, p)
    composition.macro.do(p)
    assert composition.problems == []
    ev = Evaluator(p)
    times = np.arange(0.0, ev.schedule.duration_s + 1e-9, 1.0 / RATE_HZ)
    cup = np.array([prop_transforms(ev, t)["cup1"].translation for t in times])
    grip = np.array([_grip(ev, t) for t in times])
    events = {}
    for _, clip in p.clips():
        content = clip.content
        if isinstance(content, AnimationContent) and content.animation in GRASP_EVENTS:
            span = ev.schedule.clip_ranges[clip.id]
            fraction = GRASP_EVENTS[content.animation][1]
            events[content.animation] = span.start_s + fraction * span.duration_s
    return Played(p, ev, times, cup, grip, events)


def _grip(ev: Evaluator, t: float) -> np.ndarray:
    pose = ev.pose("mary", t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    return site_transform(pose.skeleton, posed, "r_metacarpal_pha2").translation


def _jumps(cup: np.ndarray) -> np.ndarray:
    """How far the cup moves from each frame to the next (m)."""
    steps: np.ndarray = np.linalg.norm(np.diff(cup, axis=0), axis=1)
    return steps


@pytest.fixture(scope="module")
def picked() -> Played:
    return _play("Mary picked up the cup.")


@pytest.fixture(scope="module")
def put_back() -> Played:
    return _play("Mary picked up the cup and put it down.")


def test_the_cup_waits_on_the_floor_until_the_hand_is_at_its_handle(picked: Played) -> None:
    cup = next(x for x in picked.project.props if x.id == "cup1")
    handle = rest_transform(cup).apply(HANDLE)
    grasp_s = picked.events["pick_up"]
    before = picked.times < grasp_s - 1e-6
    np.testing.assert_allclose(picked.cup[before], np.broadcast_to(cup.position, (before.sum(), 3)))
    # At the grasp the hand is at the handle, which sits 5 cm above the floor: no jump up.
    assert np.linalg.norm(_grip(picked.ev, grasp_s) - handle) < 0.02
    assert picked.grip[:, 1].min() == pytest.approx(HANDLE[1], abs=0.01)
    # The hand comes down onto the handle: within 2 cm of it for a while before the grasp.
    near = np.linalg.norm(picked.grip - handle, axis=1) < 0.02
    assert near[picked.at(grasp_s - 0.1) : picked.at(grasp_s) + 1].all()


def test_the_cup_rises_with_the_hand_without_a_jump(picked: Played) -> None:
    # The clip's last BLEND_S eases the figure back to rest, hand and cup with it: the engine's
    # ease at the end of a project, not the pick-up.
    playing = picked.times <= picked.ev.schedule.duration_s - BLEND_S
    assert _jumps(picked.cup[playing]).max() < 0.03
    grasp = picked.at(picked.events["pick_up"])
    assert picked.cup[grasp + 60 :][:, 1].min() > 0.5, "carried up, off the floor"


def test_put_down_sets_the_cup_back_on_the_floor_without_a_drop(put_back: Played) -> None:
    assert _jumps(put_back.cup).max() < 0.03  # the whole scene: up, carried, down, left
    release_s = put_back.events["put_down"]
    rests = prop_transforms(put_back.ev, put_back.ev.schedule.duration_s + 1.0)["cup1"]
    assert rests.translation[1] == pytest.approx(0.0, abs=1e-9)
    held = prop_transforms(put_back.ev, release_s - 1e-3)["cup1"]
    assert np.linalg.norm(held.translation - rests.translation) < 0.02
    assert np.linalg.norm(put_back.grip[put_back.at(release_s)] - rests.apply(HANDLE)) < 0.02
    cup = next(x for x in put_back.project.props if x.id == "cup1")
    assert np.linalg.norm(rests.translation - np.asarray(cup.position)) < 0.02, "where it stood"
    after = put_back.times > release_s + 1e-6
    assert np.abs(put_back.cup[after] - rests.translation).max() < 1e-9
    assert put_back.cup[:, 1].min() > -0.005, "never through the floor"


def _posed(motion: Motion) -> PoseResult:
    t = np.arange(0.0, motion.duration_s + 1e-9, 1.0 / RATE_HZ)
    rotations, translation = motion.sample(t)
    local = SK.rest_rotations((len(t),))
    local[:, [SK.index(j) for j in motion.joints]] = rotations
    return SK.global_transforms(local, translation)


def _point(posed: PoseResult, name: str) -> np.ndarray:
    if SK.has(name):
        at: np.ndarray = posed.joint_positions[..., SK.index(name), :]
        return at
    site: np.ndarray = site_position(SK, posed, name)
    return site


def _centre_of_mass(posed: PoseResult) -> np.ndarray:
    total = sum(
        m * (_point(posed, a) + f * (_point(posed, b) - _point(posed, a))) for a, b, m, f in MASS
    )
    return np.asarray(total) / sum(m for _, _, m, _ in MASS)


@pytest.mark.parametrize("name", ["pick_up", "put_down"])
def test_the_squat_keeps_its_feet_balance_and_limits_and_ends_standing(name: str) -> None:
    motion = builtin_library()[name]
    t = np.arange(0.0, motion.duration_s + 1e-9, 1.0 / RATE_HZ)
    rotations, _ = motion.sample(t)
    assert check_limits(motion.joints, rotations) == []
    posed = _posed(motion)
    start = posed.joint_positions[0]
    # Feet planted and flat: heel, ankle and toe tip of each foot stay where they stood.
    for s in "lr":
        for part in (f"{s}_ankle", f"{s}_calcaneous_post_pt", f"{s}_forefoot_tip"):
            track = _point(posed, part)
            assert np.linalg.norm(track - track[0], axis=-1).max() < 0.01, part
    # Balanced: the centre of mass stays over the feet, heel to toe and side to side.
    com = _centre_of_mass(posed)
    heels = max(_point(posed, f"{s}_calcaneous_post_pt")[0, 2] for s in "lr")
    toes = min(_point(posed, f"{s}_forefoot_tip")[0, 2] for s in "lr")
    assert np.all((com[:, 2] > heels) & (com[:, 2] < toes))
    feet_x = sorted(_point(posed, f"{s}_ankle")[0, 0] for s in "lr")
    assert np.all((com[:, 0] > feet_x[0]) & (com[:, 0] < feet_x[1]))
    # A real squat: the hips come down near knee height; and it ends standing as it began.
    hips = posed.joint_positions[:, SK.index("l_hip"), 1]
    assert hips.min() < start[SK.index("l_knee"), 1]
    end = posed.joint_positions[-1]
    for joint in ("HumanoidRoot", "l_hip", "l_knee", "r_knee", "skullbase"):
        np.testing.assert_allclose(end[SK.index(joint)], start[SK.index(joint)], atol=1e-3)


def test_the_release_point_is_on_the_floor_and_put_on_still_over_a_table() -> None:
    library = builtin_library()
    down = release_point(library["put_down"], SK)
    on = release_point(library["put_on"], SK)
    assert down[1] == pytest.approx(HANDLE[1], abs=0.01)
    assert on[1] > 0.7
