"""The example projects: each is loaded, validated, evaluated, rendered and exported, and shows
what it is there to show (projects_example/*.eml; docs/architecture.md lists them)."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from studio.cli import main
from studio.cli.engine_cmds import pose_json
from studio.engine.prop_motion import prop_transforms
from studio.engine.props import catalogue
from studio.formats import eml
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.png import decode_png
from tests.conftest import EXAMPLES

NAMES = ("hello_world", "walk_and_wave", "dialogue", "director", "props", "imported_cmu_walk")
Json = dict[str, Any]


def info_of(path: Path, capsys: pytest.CaptureFixture[str]) -> Json:
    capsys.readouterr()
    assert main(["info", "--json", str(path)]) == 0
    info: Json = json.loads(capsys.readouterr().out)
    return info


def tracks(info: Json, kind: str) -> list[Json]:
    return [t for t in info["tracks"] if t["kind"] == kind]


def clips(info: Json, kind: str) -> list[Json]:
    return [c for t in tracks(info, kind) for c in t.get("clips", [])]


def test_every_example_is_here_and_tested() -> None:
    assert sorted(p.stem for p in EXAMPLES.glob("*.eml")) == sorted(NAMES)


def test_the_examples_generated_audio_is_small() -> None:
    wavs = list(EXAMPLES.glob("*.assets/*.wav"))
    assert wavs and sum(w.stat().st_size for w in wavs) < 1_000_000


@pytest.mark.parametrize("name", NAMES)
def test_the_example_loads_and_validates_without_a_warning(
    name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = EXAMPLES / f"{name}.eml"
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr()
    assert "valid EML project" in out.out and out.err == ""
    info = info_of(path, capsys)
    assert info["warnings"] == [] and info["conflicts"] == []
    assert info["duration"] > 1.0 and info["characters"]


@pytest.mark.parametrize("name", NAMES)
def test_the_example_evaluates_to_finite_poses_that_move(name: str) -> None:
    result = eml.read(EXAMPLES / f"{name}.eml")
    _, _, schedule = load_spoken(str(EXAMPLES / f"{name}.eml"))
    times = np.linspace(0.0, schedule.duration_s, 4)
    poses = [pose_json(result, float(t), schedule)["characters"] for t in times]
    for pose in poses:
        for joints in pose.values():
            for name_, joint in joints.items():
                if name_ == "face":
                    continue
                assert all(math.isfinite(v) for v in joint["rotation"]), name_
    assert poses[1] != poses[2]  # something moves: a limb, the face or the root


@pytest.mark.parametrize("name", NAMES)
def test_the_example_renders_a_picture(name: str, tmp_path: Path) -> None:
    from studio.preview.renderer import PreviewUnavailable, headless_context

    try:
        headless_context().release()
    except PreviewUnavailable as e:
        pytest.skip(str(e))
    out = tmp_path / "frame.png"
    path = EXAMPLES / f"{name}.eml"
    _, _, schedule = load_spoken(str(path))
    # A quarter in: in walk_and_wave John later walks up to the door, which then stands between
    # him and the director's camera and fills the frame.
    t = schedule.duration_s / 4
    assert (
        main(["render", str(path), "--time", f"{t:.3f}", "-o", str(out), "--size", "160x120"]) == 0
    )
    image = decode_png(out.read_bytes()).astype(np.int64)
    assert image.shape == (120, 160, 3)
    background = np.median(image.reshape(-1, 3), axis=0)
    figure = np.abs(image - background).sum(axis=-1) > 40
    assert 0.005 < figure.mean() < 0.9  # a figure on a background, not an empty frame


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, Path]]:
    folder = tmp_path_factory.mktemp("examples")
    out = {}
    for name in NAMES:
        wrl, x3d = folder / f"{name}.wrl", folder / f"{name}.x3d"
        assert (
            main(["export", str(EXAMPLES / f"{name}.eml"), "--vrml", str(wrl), "--x3d", str(x3d)])
            == 0
        )
        out[name] = (wrl, x3d)
    return out


@pytest.mark.parametrize("name", NAMES)
def test_the_example_exports_worlds_tovrmlx3d_reads_without_a_warning(
    exported: dict[str, tuple[Path, Path]], name: str
) -> None:
    wrl, x3d = exported[name]
    assert wrl.read_text("utf-8").startswith("#VRML V2.0 utf8")
    assert "<X3D" in x3d.read_text("utf-8")
    if shutil.which("tovrmlx3d") is None:
        pytest.skip("tovrmlx3d not installed (packaging/debian-packages.txt: view3dscene)")
    from tests.test_viewer import problems

    assert problems(wrl, "--encoding", "classic", "--no-x3d-extensions") == ""
    assert problems(x3d, "--encoding", "xml", "--no-x3d-extensions") == ""


@pytest.mark.skipif(
    any(shutil.which(t) is None for t in ("view3dscene", "xvfb-run")),
    reason="view3dscene or xvfb-run not installed",
)
def test_view3dscene_shows_the_imported_walk(
    exported: dict[str, tuple[Path, Path]], tmp_path: Path
) -> None:
    from tests.test_viewer import figure_box, screenshot

    wrl, _ = exported["imported_cmu_walk"]
    left, top, right, bottom = figure_box(screenshot(wrl, 2.0, tmp_path / "walk.png"))
    assert bottom - top > 30 and right - left > 5  # one screenshot: view3dscene is slow on LOA2


def test_dialogue_two_speakers_with_lip_sync_and_emotions(
    capsys: pytest.CaptureFixture[str],
) -> None:
    info = info_of(EXAMPLES / "dialogue.eml", capsys)
    speech = clips(info, "speech")
    assert {t["character"] for t in tracks(info, "speech") if t["clips"]} == {"mary", "john"}
    for clip in speech:
        assert (EXAMPLES / clip["audio"]).is_file() and clip["words"]
    visemes = [k for t in tracks(info, "viseme") for k in t["keys"]]
    assert len({k["viseme"] for k in visemes}) >= 3
    shown = {k["expression"] for t in tracks(info, "expression") for k in t["keys"]}
    assert {"joy", "sadness", "surprise"} <= shown
    result = eml.read(EXAMPLES / "dialogue.eml")
    first = speech[0]
    word = first["words"][0]
    face = pose_json(result, (word["start"] + word["end"]) / 2)["characters"]
    speaker = next(t["character"] for t in tracks(info, "speech") if first in t["clips"])
    assert max(face[speaker]["face"]["viseme"].values(), default=0.0) > 0.2  # the lips move


def test_director_changes_shots_lights_and_music_with_emotion(
    capsys: pytest.CaptureFixture[str],
) -> None:
    info = info_of(EXAMPLES / "director.eml", capsys)
    shots = clips(info, "camera")
    assert len(shots) >= 4 and all(s["rule"] for s in shots)
    assert len({(s["shot"], s["angle"]) for s in shots}) >= 3
    assert len({s["target"] for s in shots}) == 2
    keys = [c for c in clips(info, "light") if c["role"] == "key"]
    assert len({tuple(c["color"]) for c in keys}) >= 3
    music = clips(info, "music")
    assert len({m["piece"] for m in music}) >= 2 and music[0]["valence"] == "positive"


def test_props_the_cup_goes_with_the_hand(capsys: pytest.CaptureFixture[str]) -> None:
    path = EXAMPLES / "props.eml"
    info = info_of(path, capsys)
    assert {p["kind"] for p in info["props"]} == {"cup", "table"}
    assert [c["name"] for c in clips(info, "body")] == ["pick_up", "put_on", "walk"]
    result, _, schedule = load_spoken(str(path))
    ev = evaluator_for(result, schedule)
    start = prop_transforms(ev, 0.0)["cup1"].translation
    end = prop_transforms(ev, schedule.duration_s)["cup1"].translation
    assert np.linalg.norm(np.asarray(end) - np.asarray(start)) > 2.0  # carried to the table
    table = next(p for p in result.project.props if p.id == "table1")
    top = catalogue()["table"].top_surface()
    assert top is not None and abs(end[1] - top.height_m) < 0.01  # on its top, not the floor
    assert top.covers(np.asarray(end) - np.asarray(table.position))


def test_imported_cmu_walk_walks_forward(capsys: pytest.CaptureFixture[str]) -> None:
    path = EXAMPLES / "imported_cmu_walk.eml"
    info = info_of(path, capsys)
    (clip,) = clips(info, "body")
    assert clip["name"] == "cmu_12_01_walk"
    assert (EXAMPLES / "imported_cmu_walk.assets" / "cmu_12_01_walk.motion.json").is_file()
    result = eml.read(path)
    roots = [
        pose_json(result, t)["characters"]["actor"]["HumanoidRoot"]["translation"]
        for t in (0.0, info["duration"])
    ]
    assert np.linalg.norm(np.subtract(roots[1], roots[0])[[0, 2]]) > 1.0
