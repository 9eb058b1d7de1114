"""The VRML97 reader against the reference H-Anim worlds, and its errors and warnings by place."""

from __future__ import annotations

import gzip
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from studio.core.errors import InputError, Severity
from studio.formats.read import vrml97
from studio.formats.read.vrml97 import VrmlScene

REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference"
HEADER = "#VRML V2.0 utf8\n"


@pytest.fixture
def ref() -> Path:
    if not REFERENCE.is_dir():
        pytest.skip(f"reference worlds not found at {REFERENCE}")
    return REFERENCE


def world(body: str) -> VrmlScene:
    return vrml97.parse(HEADER + body, "t.wrl")


def error_of(body: str, header: str = HEADER) -> str:
    with pytest.raises(InputError) as caught:
        vrml97.parse(header + body, "t.wrl")
    assert len(caught.value.problems) == 1
    return caught.value.problems[0].format()


def warnings_of(scene: VrmlScene) -> list[str]:
    assert all(w.severity is Severity.WARNING for w in scene.warnings)
    return [w.format() for w in scene.warnings]


# -- the reference worlds -------------------------------------------------------------------
def test_nancy_has_its_sensors_routes_joints_and_protos(ref: Path) -> None:
    scene = vrml97.read(ref / "animations" / "nancy_h-anim.wrl")
    assert len(scene.find("TimeSensor")) == 4
    assert len(scene.routes) == 162
    assert len(scene.find("Joint")) == 17
    assert (
        len(scene.find("OrientationInterpolator")) + len(scene.find("PositionInterpolator")) == 72
    )
    assert set(scene.protos) == {"Joint", "Segment", "Humanoid"}
    assert scene.warnings == []


def test_nancy_use_is_the_defined_node_and_iteration_visits_each_once(ref: Path) -> None:
    scene = vrml97.read(ref / "animations" / "nancy_h-anim.wrl")
    humanoid = scene.defs["Humanoid"]
    joints = humanoid.nodes("joints")
    assert joints[0] is scene.defs["hanim_HumanoidRoot"]
    assert [j.string("name") for j in joints][:3] == ["HumanoidRoot", "sacroiliac", "l_hip"]
    nodes = list(scene.iter_nodes())
    assert len(nodes) == len({id(n) for n in nodes})
    assert humanoid in nodes and scene.defs["Walk_Time"] in nodes


def test_a_joint_that_omits_a_field_gets_the_proto_default(ref: Path) -> None:
    scene = vrml97.read(ref / "animations" / "nancy_h-anim.wrl")
    l_hip = scene.defs["hanim_l_hip"]
    assert "translation" not in l_hip.fields
    assert l_hip.proto is scene.protos["Joint"]
    assert l_hip.get("translation") == (0.0, 0.0, 0.0)
    assert l_hip.get("scale") == (1.0, 1.0, 1.0)
    assert l_hip.get("center") == (0.122, 0.888271, -0.0693267)
    assert scene.protos["Joint"].declaration("stiffness") is not None
    assert l_hip.get("stiffness") == [0.0, 0.0, 0.0]


def test_nancy_route_keeps_its_place_and_nodes(ref: Path) -> None:
    path = ref / "animations" / "nancy_h-anim.wrl"
    scene = vrml97.read(path)
    lines = path.read_text().splitlines()
    first = lines.index("ROUTE HudProx.position_changed TO HudXform.set_translation") + 1
    route = scene.routes[0]
    assert (route.location.line, route.location.column) == (first, 1)
    assert route.from_node is scene.defs["HudProx"] and route.from_field == "position_changed"
    assert route.to_node is scene.defs["HudXform"] and route.to_field == "set_translation"


def test_nancy_prototypes_keeps_each_proto_with_its_own_defs(ref: Path) -> None:
    scene = vrml97.read(ref / "animations" / "NancyPrototypes.wrl")
    assert set(scene.protos) == {"Displacer", "Humanoid", "Joint", "Segment", "Site"}
    joint = scene.protos["Joint"]
    assert "JointTransform" in joint.defs and "JointTransform" not in scene.defs
    body = joint.body[0]
    assert body.type_name == "Transform" and body.is_links["children"] == "children"
    assert [d.name for d in joint.interface if d.kind == "eventIn"] == [
        "addChildren",
        "removeChildren",
    ]
    assert len(scene.find("Joint")) == 17 and len(scene.routes) == 162
    assert scene.warnings == []


def test_dork_is_gzipped_and_has_41_joints(ref: Path) -> None:
    path = ref / "animations" / "dork-proto.wrl"
    assert path.read_bytes()[:2] == b"\x1f\x8b"
    scene = vrml97.read(path)
    assert len(scene.find("Joint")) == 41
    assert scene.defs["hanim_HumanoidRoot"].string("name") == "hanim_HumanoidRoot"
    assert len(scene.routes) == 46
    # The right eye's pupil reuses the left one's DEF name: legal VRML, worth a warning.
    assert warnings_of(scene) == [
        f"{path}:308:19: warning: DEF hanim_l_pupil_pos again: later USEs and ROUTEs mean this node"
    ]


def test_sphereman_has_the_full_hanim_hierarchy(ref: Path) -> None:
    scene = vrml97.read(ref / "hanim" / "SphereMan_1.1.wrl")
    assert len(scene.find("Joint")) == 77
    sacroiliac = scene.defs["hanim_sacroiliac"]
    assert sacroiliac.get("ulimit") == [1.570797] * 3
    info = scene.defs["SphereMan"].get("info")
    assert isinstance(info, list) and "Body Height : 1.750000 m" in str(info[-1])


def test_a_wrl_gz_file_reads_like_the_plain_one(tmp_path: Path) -> None:
    path = tmp_path / "box.wrl.gz"
    path.write_bytes(gzip.compress((HEADER + "DEF B Box { size 1 2 3 }\n").encode()))
    assert vrml97.read(path).defs["B"].get("size") == (1.0, 2.0, 3.0)


# -- values -----------------------------------------------------------------------------------
def test_values_numbers_strings_booleans_lists_and_null() -> None:
    scene = world(
        "DEF S Switch { whichChoice 0x1F choice [ Shape { geometry NULL } ] }\n"
        "DEF M Material { shininess 1.5e-1 diffuseColor .5 -2 +3 }\n"
        'DEF W WorldInfo { title "say \\"hi\\" \\\\ ok" info [ "a", "b" ] }\n'
        'DEF N NavigationInfo { headlight FALSE type [ "WALK" ] avatarSize [ 0.25, 1.6, 0.75 ] }\n'
    )
    assert scene.defs["S"].get("whichChoice") == 31.0
    assert scene.defs["S"].nodes("choice")[0].fields == {"geometry": None}
    assert scene.defs["M"].get("shininess") == 0.15
    assert scene.defs["M"].get("diffuseColor") == (0.5, -2.0, 3.0)
    assert scene.defs["W"].get("title") == 'say "hi" \\ ok'
    assert scene.defs["W"].get("info") == ["a", "b"]
    assert scene.defs["N"].get("headlight") is False
    assert scene.defs["N"].get("avatarSize") == [0.25, 1.6, 0.75]


def test_names_may_hold_dashes_and_routes_use_them() -> None:
    scene = world(
        "DEF hanim-l-hip Transform {}\nDEF my-timer TimeSensor {}\n"
        "DEF rot-1 OrientationInterpolator {}\n"
        "ROUTE my-timer.fraction_changed TO rot-1.set_fraction\n"
        "ROUTE rot-1.value_changed TO hanim-l-hip.set_rotation\n"
    )
    assert [(r.from_node.def_name, r.to_node.def_name) for r in scene.routes] == [
        ("my-timer", "rot-1"),
        ("rot-1", "hanim-l-hip"),
    ]


def test_script_keeps_its_declarations() -> None:
    scene = world(
        "DEF T Transform {}\n"
        "DEF S Script {\n  eventIn SFFloat set_fraction\n  eventOut SFRotation value_changed\n"
        '  field SFNode target USE T\n  field MFFloat weights [ 1 2 ]\n  url "javascript: function set_fraction(f) {}"\n}\n'
    )
    script = scene.defs["S"]
    assert [(d.kind, d.type_name, d.name) for d in script.script_interface] == [
        ("eventIn", "SFFloat", "set_fraction"),
        ("eventOut", "SFRotation", "value_changed"),
        ("field", "SFNode", "target"),
        ("field", "MFFloat", "weights"),
    ]
    assert script.get("target") is scene.defs["T"]
    assert script.get("weights") == [1.0, 2.0]
    assert str(script.get("url")).startswith("javascript:")


def test_externproto_is_kept_as_a_declaration() -> None:
    scene = world(
        "EXTERNPROTO Joint [ exposedField SFVec3f center eventIn SFRotation set_rotation ]\n"
        '  [ "joint.wrl#Joint", "http://example.org/joint.wrl#Joint" ]\n'
        "DEF J Joint { center 1 2 3 }\n"
    )
    decl = scene.protos["Joint"]
    assert decl.external and decl.urls == ["joint.wrl#Joint", "http://example.org/joint.wrl#Joint"]
    assert scene.defs["J"].proto is decl and scene.warnings == []


@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), max_size=20))
def test_any_list_of_written_floats_reads_back_exactly(values: list[float]) -> None:
    text = ", ".join(repr(v) for v in values)
    node = world(f"DEF C Coordinate {{ point [ {text} ] }}").defs["C"]
    assert node.get("point") == values


# -- errors at the offending token ------------------------------------------------------------
def test_a_file_without_the_header_is_refused_at_1_1() -> None:
    message = error_of("Group {}\n", header="")
    assert message.startswith("t.wrl:1:1: not a VRML97 file")


def test_a_vrml_1_file_is_named_as_such() -> None:
    message = error_of("Separator {}\n", header="#VRML V1.0 ascii\n")
    assert message.startswith("t.wrl:1:1: this is a VRML 1.0 file")


def test_an_unclosed_brace_is_reported_where_it_opens() -> None:
    message = error_of("Group {\n  children [\n    Shape { }\n  ]\n")
    assert message == (
        "t.wrl:2:7: this '{' (node Group) is never closed: the file ends before its '}'"
    )


def test_an_extra_closing_brace_is_reported_where_it_is() -> None:
    assert error_of("Group { }\n}\n") == "t.wrl:3:1: this '}' closes nothing: no '{' or '[' is open"


def test_a_proto_body_cannot_use_a_def_from_outside() -> None:
    assert error_of("DEF M Material {}\nPROTO P [] { Shape { appearance USE M } }\n") == (
        "t.wrl:3:37: USE of 'M' inside PROTO P: DEFs outside its body are not visible"
    )


def test_routes_and_protos_may_sit_inside_a_node_body() -> None:
    scene = world(
        "DEF G Group {\n  children [ DEF T TimeSensor {} DEF I ScalarInterpolator {} ]\n"
        "  ROUTE T.fraction_changed TO I.set_fraction\n  PROTO Local [] { Group {} }\n}\n"
    )
    assert [(r.from_node.def_name, r.to_node.def_name) for r in scene.routes] == [("T", "I")]
    assert "Local" in scene.protos


def test_an_unterminated_string_is_reported_at_its_quote() -> None:
    assert error_of('WorldInfo { title "Nancy }\n') == (
        "t.wrl:2:19: unterminated string: no closing '\"'"
    )


def test_use_of_an_undefined_name_is_reported_at_the_name() -> None:
    assert error_of("Group { children [ USE Missing ] }\n") == (
        "t.wrl:2:24: USE of undefined name 'Missing' (no DEF before it)"
    )


def test_a_field_without_a_value_is_reported_at_what_follows() -> None:
    assert error_of("Transform {\n  translation\n  rotation 0 1 0 1 }\n") == (
        "t.wrl:4:3: expected a value for field 'translation', found 'rotation'"
    )


def test_is_outside_a_proto_body_is_an_error() -> None:
    assert error_of("Transform { rotation IS rotation }\n") == (
        "t.wrl:2:25: IS can only be used inside a PROTO body"
    )


def test_a_stray_character_is_reported() -> None:
    assert error_of("Group { 'children' }\n") == 't.wrl:2:9: unexpected character "\'"'


def test_a_truncated_gzip_file_is_refused(tmp_path: Path) -> None:
    packed = gzip.compress((HEADER + "Group { children [ Shape {} ] }\n" * 200).encode())
    path = tmp_path / "cut.wrl"
    path.write_bytes(packed[: len(packed) // 2])
    with pytest.raises(InputError) as caught:
        vrml97.read(path)
    assert caught.value.lines() == [
        f"{path}:1:1: the gzip data is truncated: it ends before the end of the compressed world"
    ]


def test_a_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        vrml97.read(tmp_path / "absent.wrl")


# -- warnings -----------------------------------------------------------------------------------
def test_a_route_to_nowhere_is_a_warning_and_is_dropped() -> None:
    scene = world("DEF T TimeSensor {}\nROUTE T.fraction_changed TO Nowhere.set_fraction\n")
    assert scene.routes == []
    assert warnings_of(scene) == [
        "t.wrl:3:29: warning: ROUTE names 'Nowhere', which no DEF names; ROUTE ignored"
    ]


def test_a_route_to_an_event_a_proto_lacks_is_a_warning() -> None:
    scene = world(
        "PROTO Joint [ exposedField SFRotation rotation 0 0 1 0 ] { Group {} }\n"
        "DEF J Joint {}\nDEF R OrientationInterpolator {}\n"
        "ROUTE R.value_changed TO J.set_rotation\nROUTE R.value_changed TO J.set_rotaton\n"
    )
    assert [r.to_field for r in scene.routes] == ["set_rotation"]
    assert warnings_of(scene) == [
        "t.wrl:6:28: warning: Joint has no eventIn 'set_rotaton'; ROUTE ignored"
    ]


def test_an_unknown_node_type_is_a_warning_once_and_still_read() -> None:
    scene = world("DEF A HAnimThing { size 2 }\nHAnimThing {}\n")
    assert scene.defs["A"].get("size") == 2.0
    assert warnings_of(scene) == [
        "t.wrl:2:7: warning: unknown node type 'HAnimThing' (not VRML97, no PROTO)"
    ]


def test_a_proto_type_is_not_unknown_and_its_field_names_are_checked() -> None:
    scene = world('PROTO Site [ field SFString name "" ] { Group {} }\nSite { nmae "x" }\n')
    assert warnings_of(scene) == ["t.wrl:3:8: warning: Site has no field 'nmae'"]
