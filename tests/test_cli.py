"""The command line of SPEC.md, run as a user runs it: a subprocess, its output and exit code."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import EXAMPLES


def studio(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "studio", *args], capture_output=True, text=True, timeout=60
    )


def test_info_json_of_the_paper_example() -> None:
    run = studio("info", "--json", str(EXAMPLES / "hello_world.eml"))
    assert run.returncode == 0, run.stderr
    info = json.loads(run.stdout)
    tracks = {t["id"]: t for t in info["tracks"]}
    assert info["characters"] == [{"id": "actor", "name": "Actor", "loa": 2, "scale": 1.0}]
    assert {t["kind"] for t in info["tracks"]} == {
        "body",
        "speech",
        "viseme",
        "expression",
        "gesture",
        "camera",
        "light",
        "music",
    }
    assert all(
        t["character"] is None for t in info["tracks"] if t["kind"] in ("camera", "light", "music")
    )

    (voice,) = tracks["actor/speech"]["clips"]
    assert voice["text"] == "Hello world!" and voice["name"] == "Hello world!"
    assert [w["text"] for w in voice["words"]] == ["Hello", "world!"]
    world_start = voice["words"][1]["start"]
    assert voice["marks"] == {"t2": world_start}

    g1, g2 = tracks["actor/gesture"]["clips"]
    assert (g1["time"], g2["time"]) == ("t1-0.1s", "t2")
    assert g1["handedness"] == g2["handedness"] == "right"
    assert voice["start"] - g1["start"] == pytest.approx(0.1)
    assert g2["start"] == pytest.approx(world_start)

    (joy,) = tracks["actor/expression"]["keys"]
    assert (joy["expression"], joy["weight"], joy["time_expr"]) == ("joy", 1.0, "t1")
    assert joy["time"] == pytest.approx(voice["start"])
    assert info["duration"] == pytest.approx(voice["end"])
    assert info["relations"] == [] and info["conflicts"] == []
    # eSpeak NG synthesised the line (through the cache), so its times are not estimates
    assert not any("estimated" in w for w in info["warnings"])


def test_info_text() -> None:
    run = studio("info", str(EXAMPLES / "hello_world.eml"))
    assert run.returncode == 0
    assert "Hello world!" in run.stdout and "actor/gesture" in run.stdout


def test_validate_accepts_every_example() -> None:
    for path in sorted(EXAMPLES.glob("*.eml")):
        run = studio("validate", str(path))
        assert run.returncode == 0, run.stderr
        assert "valid EML project" in run.stdout


def test_validate_reports_each_problem_with_file_line_column(tmp_path: Path) -> None:
    bad = tmp_path / "bad.eml"
    bad.write_text(
        "<eml>\n  <gesture-key time='t9' duration='0.2' handedness='right'/>\n"
        "  <gesture-key time='0' duration='-1' handedness='right'/>\n</eml>\n"
    )
    run = studio("validate", str(bad))
    assert run.returncode == 2
    assert run.stderr.splitlines() == [
        f"{bad}:2:16: unknown time id 't9' (known: none defined)",
        f"{bad}:3:25: 'duration': bad time value '-1': a duration cannot be negative",
    ]
    assert "Traceback" not in run.stderr


def test_not_xml_exits_2_without_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "notes.eml"
    bad.write_text("just some notes\n")
    run = studio("info", "--json", str(bad))
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.startswith(f"{bad}:1:1: not well-formed XML")


def test_usage_errors_exit_2() -> None:
    run = studio("info")
    assert run.returncode == 2 and "usage" in run.stderr.lower()


def test_version() -> None:
    run = studio("--version")
    assert run.returncode == 0 and run.stdout.startswith("studio ")


def test_import_then_pose_json(tmp_path: Path) -> None:
    from tests.conftest import REFERENCE

    nancy = REFERENCE / "animations" / "nancy_h-anim.wrl"
    if not nancy.is_file():
        pytest.skip("shared/reference is not here")
    out = tmp_path / "nancy.eml"
    run = studio("import", str(nancy), "-o", str(out))
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in (tmp_path / "nancy.assets").iterdir()) == [
        "nancy_jump.motion.json",
        "nancy_run.motion.json",
        "nancy_stand.motion.json",
        "nancy_walk.motion.json",
    ]
    info = json.loads(studio("info", "--json", str(out)).stdout)
    (track,) = [t for t in info["tracks"] if t.get("clips") and t["kind"] == "body"]
    assert [c["name"] for c in track["clips"]] == [
        "nancy_stand",
        "nancy_walk",
        "nancy_run",
        "nancy_jump",
    ]
    ends = [(c["start"], c["end"]) for c in track["clips"]]
    assert all(a[1] == pytest.approx(b[0]) for a, b in itertools.pairwise(ends))

    run = studio("pose", str(out), "--time", "1.0", "--json")
    assert run.returncode == 0, run.stderr
    pose = json.loads(run.stdout)
    joints = pose["characters"]["actor"]
    assert pose["time"] == 1.0
    assert len([k for k in joints if k != "face"]) == 71  # every LOA2 joint
    assert len(joints["HumanoidRoot"]["translation"]) == 3
    knee = joints["l_knee"]["rotation"]
    assert len(knee) == 4 and abs(knee[3]) > 0.05  # the walk bends the knee
    assert joints["face"] == {"viseme": {}, "expression": {}}


def test_pose_of_the_paper_example_reports_joy_on_the_face() -> None:
    run = studio("pose", str(EXAMPLES / "hello_world.eml"), "--time", "0.5", "--json")
    assert run.returncode == 0, run.stderr
    face = json.loads(run.stdout)["characters"]["actor"]["face"]
    assert face["expression"] == {"joy": 1.0}


def test_import_of_a_missing_file_exits_2(tmp_path: Path) -> None:
    run = studio("import", str(tmp_path / "none.bvh"), "-o", str(tmp_path / "o.eml"))
    assert run.returncode == 2 and "no such file" in run.stderr


def test_add_creates_the_file_puts_clips_on_their_channels_and_reports_conflicts(
    tmp_path: Path,
) -> None:
    out = tmp_path / "john.eml"
    run = studio("add", str(out), "--character", "John", "--animation", "walk", "--loops", "4")
    assert run.returncode == 0, run.stderr
    run = studio("add", str(out), "--character", "John", "--animation", "wave", "--start", "1")
    assert run.returncode == 0, run.stderr
    info = json.loads(studio("info", "--json", str(out)).stdout)
    tracks = {t["id"]: t for t in info["tracks"]}
    (walk,) = tracks["john/lower_body"]["clips"]
    (wave,) = tracks["john/right_arm"]["clips"]
    assert (walk["name"], walk["loops"], walk["start"]) == ("walk", 4, 0.0)
    assert (wave["name"], wave["start"]) == ("wave", 1.0)
    assert info["characters"] == [{"id": "john", "name": "John", "loa": 2, "scale": 1.0}]
    assert info["conflicts"] == []  # walk holds the right arm at 1: wave takes it over
    run = studio("add", str(out), "--character", "John", "--animation", "point", "--start", "1.2")
    assert run.returncode == 0, run.stderr
    info = json.loads(studio("info", "--json", str(out)).stdout)
    (conflict,) = info["conflicts"]
    assert {conflict["a"], conflict["b"]} == {wave["id"], "c3"}
    assert "r_elbow" in conflict["joints"]
    assert (tmp_path / "john.eml~").exists()  # the previous version is kept


def test_add_an_unknown_animation_suggests_known_ones(tmp_path: Path) -> None:
    run = studio("add", str(tmp_path / "x.eml"), "--character", "John", "--animation", "wlak")
    assert run.returncode == 2
    assert "unknown animation 'wlak'" in run.stderr and "walk" in run.stderr
    assert not (tmp_path / "x.eml").exists()
