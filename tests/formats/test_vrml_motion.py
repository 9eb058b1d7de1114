"""H-Anim motion and skeletons taken from the reference worlds, and the repairs it warns about."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from studio.core.errors import Severity
from studio.formats.read import vrml97
from studio.formats.read.humanoid_motion import (
    VrmlAnimation,
    extract_humanoid_motion,
    humanoid_joints,
)

REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference"
NANCY = REFERENCE / "animations" / "nancy_h-anim.wrl"
JOINT_PROTO = (
    "#VRML V2.0 utf8\n"
    'PROTO Joint [ exposedField SFString name "" exposedField SFRotation rotation 0 0 1 0\n'
    "  exposedField SFVec3f translation 0 0 0 exposedField SFVec3f center 0 0 0\n"
    "  exposedField MFNode children [] ] { Transform { children IS children } }\n"
)


@pytest.fixture
def ref() -> Path:
    if not REFERENCE.is_dir():
        pytest.skip(f"reference worlds not found at {REFERENCE}")
    return REFERENCE


def motion_of(body: str) -> list[VrmlAnimation]:
    return extract_humanoid_motion(vrml97.parse(JOINT_PROTO + body, "m.wrl"))


def one_animation(
    interpolator: str, keys: str, values: str, target: str = "set_rotation"
) -> VrmlAnimation:
    (animation,) = motion_of(
        'DEF hanim_l_knee Joint { name "l_knee" }\n'
        "DEF Bend_Time TimeSensor { cycleInterval 3 loop TRUE }\n"
        f"DEF Bend {interpolator} {{\n  key [ {keys} ]\n  keyValue [ {values} ]\n}}\n"
        "ROUTE Bend_Time.fraction_changed TO Bend.set_fraction\n"
        f"ROUTE Bend.value_changed TO hanim_l_knee.{target}\n"
    )
    return animation


# -- Nancy ------------------------------------------------------------------------------------
def test_nancy_has_stand_walk_run_and_jump_with_their_cycles(ref: Path) -> None:
    animations = extract_humanoid_motion(vrml97.read(NANCY))
    assert [a.name for a in animations] == ["Stand", "Walk", "Run", "Jump"]
    assert [a.def_name for a in animations] == ["Stand_Time", "Walk_Time", "Run_Time", "Jump_Time"]
    assert [a.cycle_interval_s for a in animations] == [0.01, 2.0, 1.0, 2.0]
    assert [a.loop for a in animations] == [False, True, True, False]
    # Every one of the file's 72 interpolators feeds exactly one joint channel.
    assert [len(a.tracks) for a in animations] == [18, 18, 18, 18]
    assert all(a.warnings == [] for a in animations)


def test_each_nancy_animation_moves_all_17_joints_and_the_root_translation(ref: Path) -> None:
    for animation in extract_humanoid_motion(vrml97.read(NANCY)):
        rotations = {t.joint for t in animation.tracks if t.channel == "rotation"}
        translations = [t.joint for t in animation.tracks if t.channel == "translation"]
        assert len(rotations) == 17 and "sacroiliac" in rotations and "skullbase" in rotations
        assert translations == ["HumanoidRoot"]


def test_nancy_walk_hip_keys_are_the_files_numbers(ref: Path) -> None:
    walk = extract_humanoid_motion(vrml97.read(NANCY))[1]
    (hip,) = [t for t in walk.tracks if t.joint == "r_hip"]
    assert hip.interpolator == "r_hipRotInterp_BasicWalk"
    np.testing.assert_array_equal(
        hip.times, [0, 0.125, 0.2083, 0.2917, 0.375, 0.5, 0.6667, 0.7917, 0.9167, 1]
    )
    assert hip.values.shape == (10, 4)
    np.testing.assert_array_equal(hip.values[0], [-0.5831, 0.03511, 0.8116, 0.1481])
    (root,) = [t for t in walk.tracks if t.channel == "translation"]
    assert root.values.shape == (19, 3)
    np.testing.assert_array_equal(root.values[1], [0, -0.003858, 0])


def test_nancy_prototypes_carries_the_same_motion(ref: Path) -> None:
    plain = extract_humanoid_motion(vrml97.read(NANCY))
    translated = extract_humanoid_motion(
        vrml97.read(REFERENCE / "animations" / "NancyPrototypes.wrl")
    )
    assert [a.name for a in translated] == ["Stand", "Walk", "Run", "Jump"]
    # The translator wrote cycleInterval 0.01 as the float32 value 0.009999999776482582.
    assert translated[0].cycle_interval_s == pytest.approx(0.01, rel=1e-6)
    for a, b in zip(plain, translated, strict=True):
        for ta, tb in zip(a.tracks, b.tracks, strict=True):
            assert (ta.joint, ta.channel) == (tb.joint, tb.channel)
            np.testing.assert_allclose(ta.times, tb.times)
            np.testing.assert_allclose(ta.values, tb.values)


def test_nancy_skeleton_has_17_joints_with_parents_and_centers(ref: Path) -> None:
    joints = {j.name: j for j in humanoid_joints(vrml97.read(NANCY))}
    assert len(joints) == 17
    assert joints["HumanoidRoot"].parent is None
    assert joints["l_knee"].parent == "l_hip" and joints["skullbase"].parent == "vc4"
    np.testing.assert_array_equal(joints["l_hip"].center, [0.122, 0.888271, -0.0693267])


# -- dork and SphereMan ------------------------------------------------------------------------
def test_dork_waves_its_right_arm(ref: Path) -> None:
    scene = vrml97.read(REFERENCE / "animations" / "dork-proto.wrl")
    (wave,) = extract_humanoid_motion(scene)
    assert (wave.def_name, wave.name, wave.cycle_interval_s, wave.loop) == (
        "hanim_wave_time",
        "wave",
        2.0,
        False,
    )
    assert wave.joints() == ["r_elbow", "r_shoulder"]
    shoulder = next(t for t in wave.tracks if t.joint == "r_shoulder")
    np.testing.assert_array_equal(shoulder.times, [0, 0.2, 0.4, 0.5, 0.6, 0.8, 1])
    np.testing.assert_array_equal(shoulder.values[:, 3], [0, -1, -2, -3, -2, -1, 0])


def test_dork_has_41_joints_named_without_the_hanim_prefix(ref: Path) -> None:
    joints = humanoid_joints(vrml97.read(REFERENCE / "animations" / "dork-proto.wrl"))
    names = [j.name for j in joints]
    assert len(joints) == 41 and len(set(names)) == 41
    assert names[0] == "HumanoidRoot" and not any(n.startswith("hanim_") for n in names)
    by_name = {j.name: j for j in joints}
    assert by_name["r_pinky2"].parent == "r_pinky1"


def test_sphereman_has_77_joints_with_limits(ref: Path) -> None:
    joints = {
        j.name: j for j in humanoid_joints(vrml97.read(REFERENCE / "hanim" / "SphereMan_1.1.wrl"))
    }
    assert len(joints) == 77
    assert joints["sacroiliac"].parent == "HumanoidRoot"
    assert joints["sacroiliac"].ulimit == (1.570797,) * 3
    assert joints["sacroiliac"].llimit == (-1.570797,) * 3
    np.testing.assert_array_equal(joints["sacroiliac"].translation, [0, 1.063043, 0])


# -- repairs, each with a warning at its place --------------------------------------------------
def test_a_zero_axis_rotation_key_becomes_the_identity_with_a_warning() -> None:
    animation = one_animation("OrientationInterpolator", "0, 0.5, 1", "1 0 0 0.5, 0 0 0 1, 1 0 0 0")
    (track,) = animation.tracks
    np.testing.assert_array_equal(track.values[1], [0, 0, 1, 0])
    np.testing.assert_array_equal(track.values[0], [1, 0, 0, 0.5])
    (warning,) = animation.warnings
    assert warning.severity is Severity.WARNING
    assert warning.format() == (
        "m.wrl:9:3: warning: Bend: 1 keyValue rotation(s) (index 1) have a zero-length axis; "
        "the identity rotation is used for them"
    )


def test_keys_out_of_order_are_sorted_with_a_warning() -> None:
    animation = one_animation(
        "PositionInterpolator", "0, 1, 0.5", "0 0 0, 1 1 1, 2 2 2", "set_translation"
    )
    (track,) = animation.tracks
    assert track.channel == "translation"
    np.testing.assert_array_equal(track.times, [0, 0.5, 1])
    np.testing.assert_array_equal(track.values[:, 0], [0, 2, 1])
    assert [w.format() for w in animation.warnings] == [
        "m.wrl:8:3: warning: Bend: keys out of order (key 2 is 0.5 after 1); the keys are sorted"
    ]


def test_more_keys_than_values_uses_the_pairs_with_a_warning() -> None:
    animation = one_animation("OrientationInterpolator", "0, 0.5, 1", "1 0 0 0.5, 1 0 0 1, 1 0")
    (track,) = animation.tracks
    assert track.values.shape == (2, 4) and track.times.tolist() == [0, 0.5]
    assert [w.format() for w in animation.warnings] == [
        "m.wrl:9:3: warning: Bend: keyValue has 10 numbers, not a multiple of 4; the last 2 are ignored",
        "m.wrl:9:3: warning: Bend: 3 keys but 2 keyValues; only the first 2 pairs are used",
    ]


def test_a_rotation_sent_to_a_translation_is_not_a_track() -> None:
    animation = one_animation(
        "OrientationInterpolator", "0, 1", "1 0 0 0, 1 0 0 1", "set_translation"
    )
    assert animation.tracks == []
    assert [w.message for w in animation.warnings] == [
        "ROUTE sends a OrientationInterpolator's value (rotation) to hanim_l_knee.set_translation; "
        "the route is not used"
    ]


def test_exposed_field_targets_and_def_name_fallback() -> None:
    (animation,) = motion_of(
        "DEF hanim_r_wrist Joint {}\nDEF Clock TimeSensor {}\n"
        "DEF Twist OrientationInterpolator { key [ 0 1 ] keyValue [ 0 1 0 0, 0 1 0 1 ] }\n"
        "ROUTE Clock.fraction_changed TO Twist.set_fraction\n"
        "ROUTE Twist.value_changed TO hanim_r_wrist.rotation\n"
    )
    assert (animation.name, animation.cycle_interval_s, animation.loop) == ("Clock", 1.0, False)
    assert [(t.joint, t.channel) for t in animation.tracks] == [("r_wrist", "rotation")]


def test_a_time_sensor_that_moves_no_joint_gives_no_animation() -> None:
    assert (
        motion_of(
            "DEF Fade_Time TimeSensor {}\nDEF Fade ScalarInterpolator { key [ 0 1 ] keyValue [ 0 1 ] }\n"
            "DEF M Material {}\nROUTE Fade_Time.fraction_changed TO Fade.set_fraction\n"
            "ROUTE Fade.value_changed TO M.set_transparency\n"
        )
        == []
    )
