"""The VRML97 export: H-Anim humanoids, one master clock, readable DEF names and ROUTEs."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from studio.cli import main
from studio.core.time import TimeExpr
from studio.edit import AddCharacter, AddProp, InsertClip, Macro
from studio.formats import eml
from studio.model.content import AnimationContent, CameraShotContent, SpeechContent
from studio.model.kinds import PropClass, ShotDistance
from studio.model.markup import Markup
from studio.model.project import Character, Clip, Project, Prop

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"


def composed_project(folder: Path) -> Path:
    """John walks and waves, Mary nods, John picks up a cup, both speak (then `studio speak`)."""
    p = Project(title="Composed")
    anim = AnimationContent
    Macro(
        "compose",
        [
            AddCharacter(Character("john", "John")),
            AddCharacter(Character("mary", "Mary", position=(1.2, 0.0, 0.0))),
            AddProp(Prop("cup1", "cup", PropClass.SMALL, "", (0.25, 0.8, 0.45))),
            InsertClip("john/lower_body", Clip("c1", TimeExpr.at(0), anim("walk"), 1.2, 2)),
            InsertClip("john/right_arm", Clip("c2", TimeExpr.at(0.5), anim("wave"), 1.5)),
            InsertClip(
                "john/right_arm", Clip("c3", TimeExpr.at(2.6), anim("pick_up", prop="cup1"), 1.5)
            ),
            InsertClip("mary/head", Clip("c4", TimeExpr.at(1.0), anim("nod"), 1.0)),
            InsertClip(
                "john/speech",
                Clip("s1", TimeExpr.at(0.2), SpeechContent(Markup.plain("Hello Mary"))),
            ),
            InsertClip(
                "mary/speech", Clip("s2", TimeExpr.at(2.0), SpeechContent(Markup.plain("Hi John")))
            ),
            InsertClip(
                "camera",
                Clip("cam1", TimeExpr.at(0), CameraShotContent("john", ShotDistance.LONG), 4.5),
            ),
        ],
    ).do(p)
    path = folder / "composed.eml"
    eml.write(p, path)
    assert main(["speak", str(path)]) == 0
    return path


def export(project: Path, out: Path, *extra: str) -> str:
    assert main(["export", str(project), "--vrml", str(out), *extra]) == 0
    return out.read_text("utf-8")


@pytest.fixture(scope="module")
def composed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return composed_project(tmp_path_factory.mktemp("composed"))


def test_a_world_declares_the_hanim_protos_and_names_joints_by_hanim(tmp_path: Path) -> None:
    text = export(EXAMPLES / "walk_and_wave.eml", tmp_path / "w.wrl")
    assert text.startswith("#VRML V2.0 utf8\n# John waves while he walks to the door")
    for proto in ("Humanoid", "Joint", "Segment", "Site", "Displacer"):
        assert f"PROTO {proto} [" in text
    assert "DEF hanim_l_knee Joint {" in text and 'name "l_knee"' in text
    assert "DEF hanim_r_shoulder_rotation OrientationInterpolator" in text


def test_one_master_clock_drives_every_interpolator_one_route_per_line(tmp_path: Path) -> None:
    text = export(EXAMPLES / "walk_and_wave.eml", tmp_path / "w.wrl")
    assert len(re.findall(r"\bTimeSensor\b", text)) == 1
    assert "DEF Clock TimeSensor { cycleInterval 4.8 loop FALSE startTime 0 }" in text
    routes = [line for line in text.splitlines() if line.startswith("ROUTE")]
    interpolators = re.findall(r"DEF (\S+) \w+Interpolator", text)
    assert len(routes) == 2 * len(interpolators)
    for name in interpolators:
        assert f"ROUTE Clock.fraction_changed TO {name}.set_fraction" in routes
    assert all(line.count("ROUTE") == 1 for line in routes)


def test_still_joints_get_no_keys_and_indentation_is_two_spaces(tmp_path: Path) -> None:
    text = export(EXAMPLES / "walk_and_wave.eml", tmp_path / "w.wrl")
    # The walk and the wave never move the fingers: no interpolator for them.
    assert "hanim_l_index3_rotation" not in text
    for line in text.splitlines():
        indent = len(line) - len(line.lstrip(" "))
        assert indent % 2 == 0


def test_the_face_morphs_when_the_character_speaks(composed: Path, tmp_path: Path) -> None:
    text = export(composed, tmp_path / "c.wrl")
    assert "DEF john_face_mouth_morph CoordinateInterpolator" in text
    assert "ROUTE john_face_mouth_morph.value_changed TO john_face_mouth_points.set_point" in text
    assert "DEF john_hanim_l_knee Joint" in text and "DEF mary_hanim_l_knee Joint" in text
    assert "DEF mary_hanim_skullbase_rotation OrientationInterpolator" in text  # the nod


def test_the_cup_moves_after_the_pick_up_and_speech_is_started_in_time(
    composed: Path, tmp_path: Path
) -> None:
    text = export(composed, tmp_path / "c.wrl")
    assert "DEF prop_cup1_translation PositionInterpolator" in text
    clips = re.findall(r'AudioClip \{ url "([^"]+)" startTime ([\d.]+) \}', text)
    assert [float(t) for _, t in clips] == [0.2, 2.0]
    assert all((tmp_path / url).is_file() for url, _ in clips)


def test_an_unknown_prop_is_a_box_and_a_missing_audio_a_warning(
    composed: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = composed.read_text("utf-8").replace('kind="cup"', 'kind="teleporter"')
    broken = composed.parent / "broken.eml"  # beside the project, so s2.wav is found
    broken.write_text(text.replace("composed.assets/s1.wav", "missing/s1.wav"), "utf-8")
    out = export(broken, tmp_path / "b.wrl")
    err = capsys.readouterr().err
    assert "no geometry for kind 'teleporter'" in err
    assert "missing/s1.wav is missing" in err
    assert "geometry Box { size 0.3 0.3 0.3 }" in out
    assert out.count("AudioClip") == 1


def test_a_path_that_cannot_be_written_is_exit_2_and_leaves_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "nope" / "w.wrl"
    assert main(["export", str(EXAMPLES / "hello_world.eml"), "--vrml", str(target)]) == 2
    assert "cannot write" in capsys.readouterr().err
    readonly = tmp_path / "ro"
    readonly.mkdir()
    readonly.chmod(0o500)
    try:
        code = main(
            ["export", str(EXAMPLES / "hello_world.eml"), "--vrml", str(readonly / "w.wrl")]
        )
        if code == 0:  # root writes anywhere: nothing to check
            return
        assert code == 2 and list(readonly.iterdir()) == []
    finally:
        readonly.chmod(0o700)


def test_a_conflict_is_reported_and_exported_merged(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    p = Project(title="Conflict")
    Macro(
        "conflict",
        [
            AddCharacter(Character("ann", "Ann")),
            InsertClip("ann/right_arm", Clip("a1", TimeExpr.at(0), AnimationContent("wave"), 2.0)),
            InsertClip(
                "ann/upper_body", Clip("a2", TimeExpr.at(0.5), AnimationContent("point"), 2.0)
            ),
        ],
    ).do(p)
    path = tmp_path / "conflict.eml"
    eml.write(p, path)
    text = export(path, tmp_path / "c.wrl")
    err = capsys.readouterr().err
    assert re.search(r"clips a[12] and a[12] both drive .*r_shoulder", err)
    assert "exported as the engine merges them" in err
    assert "hanim_r_shoulder_rotation" in text
