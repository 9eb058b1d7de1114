"""Props and the root in world coordinates, through the command line (SPEC.md): `studio info`
lists each prop's place, `studio pose` where every prop is at a time and who holds it, and the
HumanoidRoot with the character's position and heading."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from lxml import etree

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.library import builtin_library
from studio.engine.prop_motion import GRASP_EVENTS
from tests.test_cli import studio

Json = dict[str, Any]
HAND_REACH_M = 0.15
"""A carried cup's origin (its base) lies this close to the wrist of the hand holding it."""


def _compose(tmp_path: Path, text: str, name: str) -> Path:
    out = tmp_path / f"{name}.eml"
    run = studio("compose", text, "-o", str(out), "--no-speech")
    assert run.returncode == 0, run.stderr
    return out


def _info(path: Path) -> Json:
    run = studio("info", "--json", str(path))
    assert run.returncode == 0, run.stderr
    info: Json = json.loads(run.stdout)
    return info


def _pose(path: Path, t: float) -> Json:
    run = studio("pose", str(path), "--time", f"{t:.4f}", "--json")
    assert run.returncode == 0, run.stderr
    pose: Json = json.loads(run.stdout)
    return pose


def _clip(info: Json, animation: str) -> Json:
    (clip,) = [c for t in info["tracks"] for c in t.get("clips", []) if c["name"] == animation]
    return clip


def _joint_position(joints: Json, name: str) -> np.ndarray:
    """World position of a joint centre, by forward kinematics over the reported rotations
    (the standard LOA2 figure): the root's world placement, the rest local to their parents."""
    skeleton = Skeleton.standard(2)
    local = np.array([quat.from_vrml_rotation(joints[j]["rotation"]) for j in skeleton.names])
    posed = skeleton.global_transforms(local, joints["HumanoidRoot"]["translation"])
    position: np.ndarray = posed.joint_positions[skeleton.index(name)]
    return position


def _set(path: Path, character: str, **attributes: str) -> None:
    """Change a character's attributes in the project file, as a user editing it would."""
    tree = etree.parse(str(path))
    (element,) = tree.xpath("//character[@id=$id]", id=character)
    for key, value in attributes.items():
        element.set(key, value)
    tree.write(str(path), xml_declaration=True, encoding="UTF-8")


def test_info_gives_each_prop_its_place_and_heading(tmp_path: Path) -> None:
    path = _compose(tmp_path, "John picked up the cup. He walked to the door.", "walk")
    info = _info(path)
    props = {p["id"]: p for p in info["props"]}
    assert {p["kind"] for p in props.values()} >= {"cup", "door"}
    for p in props.values():
        assert len(p["position"]) == 3 and all(isinstance(v, float) for v in p["position"])
        assert isinstance(p["heading"], int | float)
    cup = next(p for p in props.values() if p["kind"] == "cup")
    at_start = _pose(path, 0.0)["props"][cup["id"]]
    assert at_start["translation"] == pytest.approx(cup["position"], abs=1e-6)
    text = studio("info", str(path)).stdout
    assert f"{cup['id']} (cup) at (" in text and "facing" in text


def test_the_cup_waits_at_its_place_then_rides_in_johns_hand_on_the_walk(tmp_path: Path) -> None:
    path = _compose(tmp_path, "John picked up the cup. He walked to the door.", "walk")
    info = _info(path)
    cup = next(p for p in info["props"] if p["kind"] == "cup")
    pick, walk = _clip(info, "pick_up"), _clip(info, "walk")

    before = _pose(path, pick["start"] + 0.1)["props"][cup["id"]]
    assert before["held_by"] is None
    assert before["translation"] == pytest.approx(cup["position"], abs=1e-6)
    axis, angle = np.array(before["rotation"][:3]), before["rotation"][3]
    turn = quat.from_axis_angle(axis, angle)
    expected = quat.from_axis_angle([0.0, 1.0, 0.0], math.radians(cup["heading"]))
    assert abs(float(np.dot(turn, expected))) == pytest.approx(1.0, abs=1e-5)

    for t in (walk["start"] + 0.3 * (walk["end"] - walk["start"]), walk["end"] - 0.1):
        pose = _pose(path, t)
        held = pose["props"][cup["id"]]
        assert held["held_by"] == "john"
        wrist = _joint_position(pose["characters"]["john"], "r_wrist")
        assert np.linalg.norm(np.array(held["translation"]) - wrist) < HAND_REACH_M
    # He carried it: it is far from where it stood, as far as he walked.
    moved_m = np.linalg.norm(np.array(held["translation"]) - np.array(cup["position"]))
    assert moved_m > 1.0
    text = studio("pose", str(path), "--time", f"{walk['end'] - 0.1:.3f}").stdout
    assert f"prop {cup['id']}: at (" in text and "held by john" in text


def test_the_humanoid_root_is_placed_and_turned_in_the_world(tmp_path: Path) -> None:
    path = tmp_path / "turned.eml"
    run = studio("add", str(path), "--character", "John", "--animation", "walk", "--loops", "2")
    assert run.returncode == 0, run.stderr
    _set(path, "john", position="2 0 1", heading="90")
    walk = _clip(_info(path), "walk")

    root = _pose(path, 0.0)["characters"]["john"]["HumanoidRoot"]
    # The translation field of the root, as the VRML export writes it: 0 high at rest.
    assert root["translation"] == pytest.approx([2.0, 0.0, 1.0], abs=1e-3)
    assert root["rotation"][:3] == pytest.approx([0.0, 1.0, 0.0], abs=1e-3)
    assert root["rotation"][3] == pytest.approx(math.pi / 2, abs=1e-3)
    joints = _pose(path, 0.0)["characters"]["john"]
    hip_m = _joint_position(joints, "HumanoidRoot")
    # Facing +x at heading 90: the figure's left (its own +x) is the world's -z.
    assert _joint_position(joints, "l_hip")[2] < hip_m[2] - 0.05
    assert 0.7 < hip_m[1] < 1.2

    end = _pose(path, walk["end"])["characters"]["john"]["HumanoidRoot"]["translation"]
    assert end[0] > 2.5 and end[2] == pytest.approx(1.0, abs=0.1)  # walked along +x

    # A clip that turns him (EML `turn`) turns the reported root too: 90 + 90 degrees.
    tree = etree.parse(str(path))
    (clip,) = tree.xpath("//animation[@id=$id]", id=walk["id"])
    clip.set("turn", "90")
    tree.write(str(path), xml_declaration=True, encoding="UTF-8")
    turned = _pose(path, walk["end"] + 1.0)["characters"]["john"]["HumanoidRoot"]["rotation"]
    assert turned[3] == pytest.approx(math.pi, abs=1e-3)
    assert abs(turned[1]) == pytest.approx(1.0, abs=1e-3)


def _add_clip(path: Path, character: str, animation: str, start_s: float, prop: str) -> str:
    """`studio add` the clip, then name the prop it handles in the file, as a user would."""
    run = studio(
        "add", str(path), "--character", character, "--animation", animation,
        "--start", f"{start_s:.4f}",
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    clip_id = run.stdout.split(" as ")[1].split()[0]
    tree = etree.parse(str(path))
    (element,) = tree.xpath("//animation[@id=$id]", id=clip_id)
    element.set("prop", prop)
    tree.write(str(path), xml_declaration=True, encoding="UTF-8")
    return clip_id


def _release_s(info: Json) -> float:
    give = _clip(info, "give")
    return float(give["start"] + GRASP_EVENTS["give"][1] * (give["end"] - give["start"]))


def _in_hand(pose: Json, prop: str, character: str) -> bool:
    held = pose["props"][prop]
    wrist = _joint_position(pose["characters"][character], "r_wrist")
    distance_m = float(np.linalg.norm(np.array(held["translation"]) - wrist))
    return bool(held["held_by"] == character and distance_m < HAND_REACH_M)


def test_as_composed_the_cup_goes_from_johns_hand_into_marys(tmp_path: Path) -> None:
    path = _compose(tmp_path, "John picked up the cup. He gave it to Mary.", "give")
    info = _info(path)
    cup = next(p for p in info["props"] if p["kind"] == "cup")["id"]
    release_s = _release_s(info)
    assert _in_hand(_pose(path, release_s - 0.3), cup, "john")
    for t in (release_s + 0.5, info["duration"] + 1.0):
        assert _in_hand(_pose(path, t), cup, "mary")
    text = studio("pose", str(path), "--time", f"{release_s + 0.5:.3f}").stdout
    assert f"prop {cup}: at (" in text and "held by mary" in text


def test_taken_from_his_hand_before_he_lets_go_the_cup_stays_in_hers(tmp_path: Path) -> None:
    path = _compose(tmp_path, "John picked up the cup.", "early")
    info = _info(path)
    cup = next(p for p in info["props"] if p["kind"] == "cup")["id"]
    _add_clip(path, "John", "give", _clip(info, "pick_up")["end"], cup)
    release_s = _release_s(_info(path))
    # Mary, in front of him, takes hold 0.2 s before his give would let go.
    receive_s = builtin_library()["receive"].duration_s * GRASP_EVENTS["receive"][1]
    _add_clip(path, "Mary", "receive", release_s - 0.2 - receive_s, cup)
    _set(path, "mary", position="0 0 0.9", heading="180")
    assert _in_hand(_pose(path, release_s - 0.3), cup, "john")
    for t in (release_s - 0.1, release_s + 0.1, release_s + 2.0):
        assert _in_hand(_pose(path, t), cup, "mary"), "his release cannot drop it from her hand"


def test_a_give_nobody_takes_leaves_the_cup_where_john_let_go(tmp_path: Path) -> None:
    path = _compose(tmp_path, "John picked up the cup.", "alone")
    info = _info(path)
    cup = next(p for p in info["props"] if p["kind"] == "cup")
    _add_clip(path, "John", "give", _clip(info, "pick_up")["end"], cup["id"])
    release_s = _release_s(_info(path))
    assert _pose(path, release_s - 0.1)["props"][cup["id"]]["held_by"] == "john"
    first, later = (_pose(path, t)["props"][cup["id"]] for t in (release_s + 0.1, release_s + 3))
    assert first["held_by"] is None and later["held_by"] is None
    assert first["translation"] == pytest.approx(later["translation"], abs=1e-6)
    assert first["translation"][1] > 0.5  # let go at the height of the offering hand
