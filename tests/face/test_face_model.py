"""The face model: each expression moves what Table 6 says, visemes shape the mouth, a smile
does not close a speaking mouth, and far away the face stays still."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest

from studio.face.expressions import ATOMIC_PARTS, VISEME_POSES, FaceRegion
from studio.face.model import FaceLod, FaceModel, face_model
from studio.face.visemes import VISEME_TABLES
from studio.model.kinds import Expression
from tools.make_face_model import build_face_model_data, dumps_face_model

Pose = dict[str, float]


@pytest.fixture(scope="module")
def face() -> FaceModel:
    return face_model()


def moved(face: FaceModel, region: str, visemes: Pose | None = None, expressions: Pose | None = None, viseme_set: str = "minimal") -> np.ndarray:  # fmt: skip
    """Mean displacement (x, y, z) of a region's vertices."""
    d = face.displacements(visemes or {}, expressions or {}, viseme_set)
    return np.asarray(d[face.regions[region]].mean(axis=0))


def shape(face: FaceModel, visemes: Pose, expressions: Pose | None = None, viseme_set: str = "minimal") -> np.ndarray:  # fmt: skip
    return face.vertices(visemes, expressions or {}, viseme_set)


def mouth_opening_m(v: np.ndarray, face: FaceModel) -> float:
    r = face.regions
    return float((v[r["upper_lip_line"], 1] - v[r["lower_lip_line"], 1]).mean())


def mouth_width_m(v: np.ndarray, face: FaceModel) -> float:
    return float(v[face.regions["lip_corner_l"][0], 0] - v[face.regions["lip_corner_r"][0], 0])


def test_the_mesh_is_a_low_poly_head_around_skullbase(face: FaceModel) -> None:
    assert 300 <= len(face.rest) <= 1000
    assert face.triangles.min() >= 0 and face.triangles.max() < len(face.rest)
    low, high = face.rest.min(axis=0), face.rest.max(axis=0)
    assert -0.12 < low[1] < -0.08 and 0.1 < high[1] < 0.14  # chin to crown, metres
    assert high[2] > 0.05  # the face looks along +Z
    nose_tip = face.rest[face.regions["nose"]].max(axis=0)[2]
    assert nose_tip == pytest.approx(high[2])


def test_the_eyes_are_left_at_plus_x(face: FaceModel) -> None:
    assert face.rest[face.regions["eye_l"], 0].mean() > 0.02
    assert face.rest[face.regions["eye_r"], 0].mean() < -0.02


def test_the_stored_json_is_what_the_generator_builds() -> None:
    text = resources.files("studio.data").joinpath("face_model.json").read_text("utf-8")
    stored, built = json.loads(text), build_face_model_data()
    assert stored.keys() == built.keys()
    for key in ("triangles", "regions", "visemes", "expressions", "lod_distance_m"):
        assert stored[key] == built[key], key
    assert np.allclose(stored["vertices"], built["vertices"], atol=2e-5)
    for name, a in built["atomic"].items():
        assert stored["atomic"][name]["indices"] == a["indices"], name
        assert np.allclose(stored["atomic"][name]["offsets"], a["offsets"], atol=2e-5), name


def test_the_tool_writes_the_stored_file_byte_for_byte() -> None:
    # The data is built by tools/make_face_model.py, never at run time: the studio only reads it.
    text = resources.files("studio.data").joinpath("face_model.json").read_text("utf-8")
    assert dumps_face_model(build_face_model_data()) == text


def test_every_viseme_of_every_set_and_every_expression_has_a_pose(face: FaceModel) -> None:
    for name, table in VISEME_TABLES.items():
        assert set(face.visemes[name]) == set(table.visemes), name
    assert set(face.expressions) == {e.value for e in Expression}
    for pose in [*face.expressions.values(), *(p for s in VISEME_POSES.values() for p in s.values())]:  # fmt: skip
        assert set(pose) <= set(ATOMIC_PARTS)
        assert all(0.0 < w <= 1.0 for w in pose.values())
    assert set(face.atomic) == set(ATOMIC_PARTS)


def test_joy_pulls_the_mouth_corners_up_and_back(face: FaceModel) -> None:
    for corner, ear in (("lip_corner_l", 1.0), ("lip_corner_r", -1.0)):
        dx, dy, dz = moved(face, corner, expressions={"joy": 1.0})
        assert dy > 0.003 and dz < -0.002 and dx * ear > 0  # up, back, towards the ear
    assert moved(face, "cheek_l", expressions={"joy": 1.0})[1] > 0


def test_sadness_raises_the_inner_brows_and_lowers_the_corners(face: FaceModel) -> None:
    sad = {"sadness": 1.0}
    assert moved(face, "brow_inner_l", expressions=sad)[1] > 0.003
    assert moved(face, "brow_inner_l", expressions=sad)[1] > moved(face, "brow_outer_l", expressions=sad)[1]  # fmt: skip
    assert moved(face, "lip_corner_l", expressions=sad)[1] < -0.002
    assert moved(face, "upper_lid_l", expressions=sad)[1] < 0  # eyes slightly closed


def test_anger_lowers_the_inner_brows_and_draws_them_together(face: FaceModel) -> None:
    v0, v1 = face.rest, shape(face, {}, {"anger": 1.0})
    for side in ("l", "r"):
        inner = face.regions[f"brow_inner_{side}"]
        assert (v1[inner, 1] - v0[inner, 1]).mean() < -0.002
        assert np.abs(v1[inner, 0]).mean() < np.abs(v0[inner, 0]).mean() - 0.001
    assert moved(face, "upper_lid_l", expressions={"anger": 1.0})[1] > 0  # eyes wide open


def test_fear_raises_the_brows_and_opens_the_eyes(face: FaceModel) -> None:
    for region in ("brow_inner_l", "brow_outer_r", "upper_lid_l"):
        assert moved(face, region, expressions={"fear": 1.0})[1] > 0.001, region


def test_disgust_raises_the_upper_lip(face: FaceModel) -> None:
    assert moved(face, "upper_lip", expressions={"disgust": 1.0})[1] > 0.003
    assert moved(face, "nose", expressions={"disgust": 1.0})[1] > 0


def test_surprise_raises_the_brows_and_opens_the_jaw(face: FaceModel) -> None:
    surprised = shape(face, {}, {"surprise": 1.0})
    assert moved(face, "brow_outer_l", expressions={"surprise": 1.0})[1] > 0.003
    assert moved(face, "jaw", expressions={"surprise": 1.0})[1] < -0.005
    assert mouth_opening_m(surprised, face) > 0.006


def test_viseme_a_opens_the_jaw_more_than_i(face: FaceModel) -> None:
    a, i = shape(face, {"a": 1.0}), shape(face, {"i": 1.0})
    assert mouth_opening_m(a, face) > mouth_opening_m(i, face) + 0.005
    assert mouth_opening_m(face.rest, face) == pytest.approx(0.0)


def test_viseme_o_narrows_the_mouth_and_i_widens_it(face: FaceModel) -> None:
    rest = mouth_width_m(face.rest, face)
    assert mouth_width_m(shape(face, {"o": 1.0}), face) < rest - 0.01
    assert mouth_width_m(shape(face, {"i": 1.0}), face) > rest + 0.005


def test_a_smile_does_not_close_an_open_a(face: FaceModel) -> None:
    a = mouth_opening_m(shape(face, {"a": 1.0}), face)
    assert mouth_opening_m(shape(face, {"a": 1.0}, {"joy": 1.0}), face) >= a - 1e-9
    assert mouth_opening_m(shape(face, {"a": 1.0}, {"anger": 1.0}), face) >= a - 1e-9
    joy_a = shape(face, {"a": 1.0}, {"joy": 1.0})
    assert joy_a[face.regions["lip_corner_l"][0], 1] > shape(face, {"a": 1.0})[face.regions["lip_corner_l"][0], 1]  # fmt: skip


def test_speech_closes_the_lips_for_p_b_m_even_when_surprised(face: FaceModel) -> None:
    pbm = shape(face, {"pbm": 1.0}, {"surprise": 1.0}, viseme_set="mpeg4")
    assert mouth_opening_m(pbm, face) == pytest.approx(0.0, abs=1e-4)
    assert moved(face, "brow_outer_l", {"pbm": 1.0}, {"surprise": 1.0}, "mpeg4")[1] > 0.003


def test_visemes_never_move_the_brows_or_eyes(face: FaceModel) -> None:
    upper = [n for n, p in ATOMIC_PARTS.items() if p is FaceRegion.UPPER_FACE]
    for set_name, poses in VISEME_POSES.items():
        for viseme in poses:
            params = face.parameters({viseme: 1.0}, {}, set_name)
            assert not set(params) & set(upper), (set_name, viseme)


def test_unknown_names_are_clear_errors(face: FaceModel) -> None:
    with pytest.raises(ValueError, match="unknown viseme 'pbm'"):
        face.displacements({"pbm": 1.0}, {})  # not a viseme of the minimal set
    with pytest.raises(ValueError, match="unknown expression"):
        face.displacements({}, {"boredom": 1.0})
    with pytest.raises(ValueError, match="unknown viseme set"):
        face.displacements({}, {}, "klingon")


def test_far_away_the_face_is_not_animated(face: FaceModel) -> None:
    assert face.lod(2.0) is FaceLod.FULL
    assert face.lod(face.lod_distance_m + 0.1) is FaceLod.NONE
    far = face.vertices({"a": 1.0}, {"joy": 1.0}, distance_m=face.lod_distance_m + 5)
    near = face.vertices({"a": 1.0}, {"joy": 1.0}, distance_m=3.0)
    assert np.array_equal(far, face.rest)
    assert not np.array_equal(near, face.rest)


def test_a_dense_field_is_a_morph_target(face: FaceModel) -> None:
    field = face.field("jaw_open")
    assert field.shape == face.rest.shape
    assert np.allclose(face.displacements({}, {}) + 0.5 * field, 0.5 * field)
    assert field[face.regions["upper_lid_l"]].any() == False  # noqa: E712 - jaw moves no lid
