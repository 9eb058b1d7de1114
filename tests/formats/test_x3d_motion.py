"""H-Anim motion and skeletons from X3D (XML) files: the reference files, counted against their
own XML, and small files that show each repair, warning and error with its place."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from studio.core.errors import InputError, Problem, Severity
from studio.formats.read import x3d as x3d_motion
from studio.formats.read.x3d import X3dMotionFile

REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference"
JOE = REFERENCE / "animations" / "JoeKick.x3d"
WALK = REFERENCE / "hanim" / "LOA1_WalkAnimation.x3d"
JIN = REFERENCE / "hanim" / "KoreanCharacterMotionAnnexB01Jin.x3d"
HEADER = '<?xml version="1.0" encoding="UTF-8"?>\n'
DOCTYPE = '<!DOCTYPE X3D PUBLIC "ISO//Web3D//DTD X3D 4.0//EN" "https://example.org/x3d-4.0.dtd">\n'


@pytest.fixture
def ref() -> Path:
    if not REFERENCE.is_dir():
        pytest.skip(f"reference files not found at {REFERENCE}")
    return REFERENCE


def xml_of(path: Path) -> etree._Element:
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    return etree.parse(str(path), parser).getroot()


def by_def(root: etree._Element) -> dict[str, etree._Element]:
    return {e.get("DEF"): e for e in root.iter() if isinstance(e.tag, str) and e.get("DEF")}


def joint_routes(root: etree._Element) -> list[etree._Element]:
    """ROUTEs value_changed -> rotation/translation of an HAnimJoint, from an interpolator."""
    defs = by_def(root)
    fields = {"set_rotation", "rotation", "set_translation", "translation"}
    return [
        r
        for r in root.iter("ROUTE")
        if r.get("fromField") == "value_changed"
        and defs[r.get("fromNode")].tag in ("OrientationInterpolator", "PositionInterpolator")
        and defs[r.get("toNode")].tag == "HAnimJoint"
        and r.get("toField") in fields
    ]


def loa1_joints() -> set[str]:
    text = resources.files("studio.data").joinpath("hanim_skeleton.json").read_text("utf-8")
    return {j["name"] for j in json.loads(text)["joints"] if j["loa"] == 1}


def write(tmp_path: Path, scene: str, name: str = "m.x3d") -> Path:
    path = tmp_path / name
    path.write_text(f"{HEADER}{DOCTYPE}<X3D profile='Immersive' version='4.0'>\n<Scene>\n{scene}")
    path.write_text(path.read_text() + "\n</Scene>\n</X3D>\n")
    return path


def kick(tmp_path: Path, interpolator: str, target: str = "set_rotation") -> X3dMotionFile:
    """One knee joint, a 3 s TimeSensor and `interpolator` (DEF Bend) routed to the knee."""
    return x3d_motion.read(
        write(
            tmp_path,
            "<HAnimHumanoid DEF='Joe_Humanoid' version='2.0'>\n"
            "<HAnimJoint DEF='Joe_l_knee' containerField='skeleton' name='l_knee'/>\n"
            "</HAnimHumanoid>\n"
            "<TimeSensor DEF='Bend_Timer' cycleInterval='3' loop='true'/>\n"
            f"{interpolator}\n"
            "<ROUTE fromNode='Bend_Timer' fromField='fraction_changed' toNode='Bend' "
            "toField='set_fraction'/>\n"
            f"<ROUTE fromNode='Bend' fromField='value_changed' toNode='Joe_l_knee' toField='{target}'/>",
        )
    )


def messages(problems: list[Problem]) -> str:
    return "\n".join(p.format() for p in problems)


# -- JoeKick -----------------------------------------------------------------------------------
def test_joe_kicks_with_one_track_per_interpolator_routed_to_a_joint(ref: Path) -> None:
    root = xml_of(JOE)
    motion = x3d_motion.read(JOE)
    (animation,) = motion.animations
    routes = joint_routes(root)
    assert len(animation.tracks) == len(routes) == 95
    rotations = [r for r in routes if r.get("toField").endswith("rotation")]
    assert sum(t.channel == "rotation" for t in animation.tracks) == len(rotations) == 94
    (sensor,) = root.iter("TimeSensor")
    assert animation.cycle_interval_s == float(sensor.get("cycleInterval")) == 3.73
    assert (animation.loop, animation.def_name, animation.name) == (True, "KickTimer", "Kick")
    # 95 OrientationInterpolators in the file; the ball's goes to a Transform, not a joint.
    assert len(list(root.iter("OrientationInterpolator"))) == 95


def test_joe_joint_names_are_the_studios_hanim_1_1_names(ref: Path) -> None:
    (animation,) = x3d_motion.read(JOE).animations
    joints = set(animation.joints())
    assert {"HumanoidRoot", "r_hip", "r_knee", "r_ankle", "l_ankle", "l_wrist", "r_wrist"} <= joints
    assert not joints & {"humanoid_root", "r_talocrural", "l_radiocarpal"}
    assert not any(j.startswith(("Joe_", "hanim_")) for j in joints)
    (root_move,) = [t for t in animation.tracks if t.channel == "translation"]
    assert root_move.joint == "HumanoidRoot"


def test_joe_keys_are_the_files_numbers(ref: Path) -> None:
    element = by_def(xml_of(JOE))["r_ankle_RotationInterpolator"]
    (animation,) = x3d_motion.read(JOE).animations
    (ankle,) = [t for t in animation.tracks if t.joint == "r_ankle"]
    assert ankle.interpolator == "r_ankle_RotationInterpolator"
    np.testing.assert_array_equal(ankle.times, [float(k) for k in element.get("key").split()])
    values = [float(v) for v in element.get("keyValue").split()]
    np.testing.assert_array_equal(ankle.values, np.reshape(values, (-1, 4)))
    assert ankle.location.line == element.sourceline


def test_joe_skeleton_and_its_loa3_joints_each_warned_once(ref: Path) -> None:
    root = xml_of(JOE)
    motion = x3d_motion.read(JOE)
    declared = [j for j in root.iter("HAnimJoint") if j.get("DEF")]
    assert len(motion.joints) == len(declared) == 94
    by_name = {j.name: j for j in motion.joints}
    assert by_name["HumanoidRoot"].parent is None
    assert by_name["r_ankle"].parent == "r_knee" and by_name["l_wrist"].parent == "l_elbow"
    np.testing.assert_array_equal(by_name["l_knee"].center, [0.115, 0.466, 0])
    vt12 = [w for w in motion.warnings if "'vt12'" in w.message]
    (element,) = [j for j in declared if j.get("name") == "vt12"]
    assert len(vt12) == 1 and vt12[0].location.line == element.sourceline
    assert vt12[0].severity is Severity.WARNING and "vt12" in by_name


# -- LOA1 walk (a ProtoDeclare whose interpolators feed <joint>_rotation_changed outputs) ---------
def test_loa1_walk_drives_the_18_loa1_joints_and_the_root_translation(ref: Path) -> None:
    root = xml_of(WALK)
    connects = [c for c in root.iter("connect") if c.get("nodeField") == "value_changed"]
    (walk,) = x3d_motion.read(WALK).animations
    assert len(walk.tracks) == len(connects) == 19
    assert set(walk.joints()) == loa1_joints() and len(loa1_joints()) == 18
    (move,) = [t for t in walk.tracks if t.channel == "translation"]
    assert move.joint == "HumanoidRoot" and move.values.shape == (19, 3)
    # cycleInterval and loop come from the ProtoInterface defaults through IS.
    assert (walk.name, walk.cycle_interval_s, walk.loop) == ("LOA1_WalkAnimation", 2.0, True)


def test_loa1_walk_reports_the_lower_body_output_it_reads_as_sacroiliac(ref: Path) -> None:
    motion = x3d_motion.read(WALK)
    (warning,) = motion.warnings
    (connect,) = [
        c for c in xml_of(WALK).iter("connect") if c.get("protoField", "").startswith("lower_body")
    ]
    assert "lower_body" in warning.message and "sacroiliac" in warning.message
    assert warning.location.line == connect.sourceline
    (hip,) = [t for t in motion.animations[0].tracks if t.joint == "sacroiliac"]
    np.testing.assert_array_equal(hip.times, [0, 0.5, 1])


# -- Korean character: duplicate DEFs, toField='rotation', zero-axis keys -----------------------
def test_jin_reads_with_duplicate_def_and_zero_axis_warnings_at_their_lines(ref: Path) -> None:
    root = xml_of(JIN)
    motion = x3d_motion.read(JIN)
    first, second = [e for e in root.iter() if e.get("DEF") == "Keyframe_HumanoidRoot"]
    (duplicate,) = [w for w in motion.warnings if "DEF 'Keyframe_HumanoidRoot'" in w.message]
    assert duplicate.location.line == second.sourceline
    assert f"line {first.sourceline}:" in duplicate.message
    (animation,) = motion.animations
    zero = [w for w in animation.warnings if "zero-length axis" in w.message]
    driving = {r.get("fromNode") for r in joint_routes(root)}
    all_zero = [
        e
        for e in root.iter("OrientationInterpolator")
        if set(e.get("keyValue").split()) == {"0"} and e.get("DEF") in driving
    ]
    # 13 routed interpolators hold nothing but zeros; both shoulders start and end on 0 0 0 0.
    assert (len(all_zero), len(zero)) == (13, 15)
    assert {w.location.line for w in zero} >= {e.sourceline for e in all_zero}
    assert all(w.location.line > 1 and w.location.column > 1 for w in motion.all_warnings())


def test_jin_rotation_routes_use_the_exposed_field_name(ref: Path) -> None:
    (animation,) = x3d_motion.read(JIN).animations
    # 20 joint ROUTEs; the shadowed PositionInterpolator's one (an orientation sent to
    # translation) is refused with a warning.
    assert len(animation.tracks) == 19 - 1
    assert all(t.channel == "rotation" for t in animation.tracks)
    assert any("translation; the route is not used" in w.message for w in animation.warnings)
    # The file routes its left ankle's keys to both ankles and both midtarsals.
    shared = [t.joint for t in animation.tracks if t.interpolator == "Keyframe_l_talocrural"]
    assert sorted(shared) == ["l_ankle", "l_midtarsal", "r_ankle", "r_midtarsal"]
    np.testing.assert_array_equal(animation.tracks[0].values[0], [0, 0, 1, 0])


def test_figures_without_motion_give_no_animations(ref: Path) -> None:
    for name, joints in (("DiamondManLOA_1.x3d", 20), ("HAnim1SpecificationLOA3Invisible.x3d", 94)):
        motion = x3d_motion.read(REFERENCE / "hanim" / name)
        assert motion.animations == [] and len(motion.joints) == joints
        assert motion.joints[0].name == "HumanoidRoot"


# -- repairs, on small files ---------------------------------------------------------------------
def test_key_and_keyvalue_count_mismatch_is_truncated_with_the_attributes_place(
    tmp_path: Path,
) -> None:
    motion = kick(
        tmp_path, "<OrientationInterpolator DEF='Bend' key='0 0.5 1' keyValue='1 0 0 0 1 0 0 1'/>"
    )
    (animation,) = motion.animations
    (track,) = animation.tracks
    assert (track.joint, len(track.times), animation.cycle_interval_s) == ("l_knee", 2, 3.0)
    (warning,) = animation.warnings
    assert "3 keys but 2 keyValues" in warning.message
    line = Path(motion.name).read_text().splitlines()[8]
    assert (warning.location.line, warning.location.column) == (9, line.index("keyValue") + 1)


def test_keys_out_of_order_are_sorted(tmp_path: Path) -> None:
    motion = kick(
        tmp_path,
        "<OrientationInterpolator DEF='Bend' key='0 1 0.5' "
        "keyValue='1 0 0 0  1 0 0 1  1 0 0 0.5'/>",
        target="rotation",
    )
    (track,) = motion.animations[0].tracks
    np.testing.assert_array_equal(track.times, [0, 0.5, 1])
    np.testing.assert_array_equal(track.values[:, 3], [0, 0.5, 1])
    assert "out of order" in messages(motion.all_warnings())


def test_root_translation_and_a_used_interpolator_make_one_track_each(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "<HAnimHumanoid>\n<HAnimJoint DEF='Joe_humanoid_root' containerField='skeleton'/>\n"
        "</HAnimHumanoid>\n<TimeSensor DEF='Hop'/>\n"
        "<Group><PositionInterpolator DEF='Up' key='0 1' keyValue='0 0 0, 0 0.1 0'/></Group>\n"
        "<Group><PositionInterpolator USE='Up'/></Group>\n"
        "<ROUTE fromNode='Hop' fromField='fraction_changed' toNode='Up' toField='set_fraction'/>\n"
        "<ROUTE fromNode='Up' fromField='value_changed' toNode='Joe_humanoid_root' "
        "toField='set_translation'/>",
    )
    motion = x3d_motion.read(path)
    (animation,) = motion.animations
    (track,) = animation.tracks
    # No `name`: the DEF without its "Joe_" prefix, turned into the 1.1 name.
    assert (track.joint, track.channel, animation.cycle_interval_s) == (
        "HumanoidRoot",
        "translation",
        1.0,
    )
    np.testing.assert_array_equal(track.values, [[0, 0, 0], [0, 0.1, 0]])
    assert [j.name for j in motion.joints] == ["HumanoidRoot"] and motion.warnings == []


def test_routes_to_unknown_nodes_and_unknown_uses_are_warned(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "<Group><Transform USE='Nowhere'/></Group>\n"
        "<ROUTE fromNode='Missing' fromField='fraction_changed' toNode='X' toField='set_fraction'/>",
    )
    motion = x3d_motion.read(path)
    assert motion.animations == [] and motion.joints == []
    first, second = motion.warnings
    assert "USE 'Nowhere'" in first.message and str(first.location).endswith("m.x3d:5:19")
    assert "fromNode 'Missing'" in second.message and second.location.line == 6


def test_an_x3d_namespace_root_is_read(tmp_path: Path) -> None:
    path = tmp_path / "ns.x3d"
    path.write_text(
        "<X3D xmlns='http://www.web3d.org/specifications/x3d-namespace'><Scene>"
        "<HAnimHumanoid><HAnimJoint name='l_talocrural' containerField='skeleton'/></HAnimHumanoid>"
        "</Scene></X3D>"
    )
    assert [j.name for j in x3d_motion.read(path).joints] == ["l_ankle"]


# -- errors --------------------------------------------------------------------------------------
def test_malformed_xml_is_an_input_error_with_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "broken.x3d"
    path.write_text(f"{HEADER}<X3D>\n<Scene>\n  <Group></Transform>\n</Scene></X3D>\n")
    with pytest.raises(InputError) as caught:
        x3d_motion.read(path)
    (problem,) = caught.value.problems
    assert (problem.location.file, problem.location.line) == (str(path), 4)
    assert problem.location.column > 1 and "not XML" in problem.message


def test_a_root_other_than_x3d_is_an_input_error_at_the_root(tmp_path: Path) -> None:
    path = tmp_path / "eml.x3d"
    path.write_text(f"{HEADER}\n  <eml><Scene/></eml>\n")
    with pytest.raises(
        InputError, match=r"eml\.x3d:3:3: not an X3D file: the root element is <eml>"
    ):
        x3d_motion.read(path)


def test_vrml_text_is_not_xml(tmp_path: Path) -> None:
    path = tmp_path / "nancy.x3d"
    path.write_text("#VRML V2.0 utf8\nDEF A Transform {}\n")
    with pytest.raises(InputError, match=r"nancy\.x3d:1:1: not XML: .*VRML97"):
        x3d_motion.read(path)


def test_a_doctype_with_an_internal_subset_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "bomb.x3d"
    path.write_text(f'{HEADER}<!DOCTYPE X3D [ <!ENTITY a "aaaa"> ]>\n<X3D><Scene/></X3D>\n')
    with pytest.raises(InputError, match=r"bomb\.x3d:2:1: .*DOCTYPE"):
        x3d_motion.read(path)


def test_an_external_dtd_is_never_read(tmp_path: Path) -> None:
    (tmp_path / "local.dtd").write_text('<!ENTITY secret "LEAKED">')
    path = tmp_path / "dtd.x3d"
    path.write_text(
        f'<!DOCTYPE X3D SYSTEM "{(tmp_path / "local.dtd").as_uri()}">\n'
        "<X3D><Scene><WorldInfo title='&secret;'/></Scene></X3D>\n"
    )
    source = x3d_motion.parse_xml(path.read_bytes(), str(path))
    assert b"LEAKED" not in etree.tostring(source.root)


def test_a_file_with_no_scene_or_a_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "empty.x3d"
    path.write_text("<X3D><head/></X3D>")
    motion = x3d_motion.read(path)
    assert motion.animations == [] and "no <Scene>" in motion.warnings[0].message
    with pytest.raises(InputError, match="no such file"):
        x3d_motion.read(tmp_path / "absent.x3d")
