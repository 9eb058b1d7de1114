"""Text to timeline: the issue's examples, each checked clip by clip, relation by relation."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from studio.composer.compose import WORDS_META, Composition, compose
from studio.formats.eml.writer import to_bytes
from studio.model.allen import AllenRelation as R
from studio.model.allen import relation_between
from studio.model.content import AnimationContent, SpeechContent
from studio.model.kinds import Expression
from studio.model.markup import layout
from studio.model.project import Clip, ExpressionKey, Project, Relation
from studio.model.schedule import resolve


def composed(text: str, project: Project | None = None) -> tuple[Project, Composition]:
    p = project or Project()
    c = compose(text, p)
    c.macro.do(p)
    return p, c


def clip(p: Project, name: str, character: str | None = None) -> tuple[str, Clip]:
    for t, c in p.clips():
        if c.name == name and (character is None or t.character_id == character):
            return t.id, c
    raise AssertionError(f"no {name} clip")


def related(p: Project, a: str, b: str) -> R:
    s = resolve(p)
    rel = relation_between(s.clip_ranges[a], s.clip_ranges[b])
    assert Relation(a, b, rel) in p.relations or Relation(b, a, rel.inverse) in p.relations
    assert not [w for w in s.warnings if "does not hold" in w.message]
    return rel


def test_wave_while_walking_to_the_door() -> None:
    p, c = composed("John waved while he walked to the door.")
    (walk_track, walk), (wave_track, wave) = clip(p, "walk"), clip(p, "wave")
    assert (walk_track, wave_track) == ("john/lower_body", "john/right_arm")
    (door,) = p.props
    assert door.kind == "door" and door.position[2] > 2.0
    assert walk.loops * 1.21 >= door.position[2] - 0.6 - 1e-6 and walk.loops >= 2
    assert related(p, wave.id, walk.id) is R.DURING
    assert p.meta[WORDS_META + wave.id] == "John waved"
    assert c.problems == []


def test_sit_down_and_then_nod() -> None:
    p, _ = composed("Mary sat down and then she nodded.")
    (t1, sit), (t2, nod) = clip(p, "sit_down"), clip(p, "nod")
    assert (t1, t2) == ("mary/whole_body", "mary/head") and len(p.characters) == 1
    assert related(p, sit.id, nod.id) is R.MEETS


def test_jumped_twice_loops_two() -> None:
    p, _ = composed("John jumped twice.")
    _, jump = clip(p, "jump")
    assert jump.loops == 2 and p.relations == []


def test_slept_until_midnight_loops_and_reports_the_cap() -> None:
    p, c = composed("John slept until midnight.")
    _, sleep = clip(p, "sleep")
    assert sleep.loops == 5
    assert any("until midnight" in m and "caps" in m for m in c.problems)


def test_said_hello_happily() -> None:
    p, _ = composed('John said "Hello world!" happily.')
    track, line = clip(p, "Hello world!")
    assert track == "john/speech" and isinstance(line.content, SpeechContent)
    assert layout(line.content.markup).text == "Hello world!"
    (joy, _) = p.track("john/expression").keys
    assert isinstance(joy, ExpressionKey) and joy.expression is Expression.JOY
    assert resolve(p).key_times[("john/expression", 0)] == resolve(p).clip_ranges[line.id].start_s


def test_pick_up_the_cup_and_drink() -> None:
    p, c = composed("Nancy picked up the cup and drank.")
    (_, pick), (_, drink) = clip(p, "pick_up"), clip(p, "drink")
    assert isinstance(pick.content, AnimationContent) and pick.content.prop == "cup1"
    assert isinstance(drink.content, AnimationContent) and drink.content.prop == "cup1"
    assert p.prop("cup1").kind == "cup"
    assert related(p, pick.id, drink.id) is R.MEETS
    assert any("grip at the handle" in u for u in c.understood)


def test_walk_into_the_house_after_knocking_three_times() -> None:
    p, _ = composed("Mary walked into the house after John knocked on the door three times.")
    (kt, knock), (wt, walk) = clip(p, "knock", "john"), clip(p, "walk", "mary")
    assert (kt, wt, knock.loops) == ("john/right_arm", "mary/lower_body", 3)
    assert related(p, knock.id, walk.id) is R.PRECEDES
    assert sorted(q.kind for q in p.props) == ["door", "house"]


def test_bowed_at_the_same_time() -> None:
    p, _ = composed("John and Mary bowed at the same time.")
    (jt, jb), (mt, mb) = clip(p, "bow", "john"), clip(p, "bow", "mary")
    assert (jt, mt) == ("john/whole_body", "mary/whole_body")
    assert related(p, jb.id, mb.id) in (R.EQUALS, R.STARTS, R.STARTED_BY)
    assert p.characters[0].position != p.characters[1].position


def test_pronouns_follow_gender_and_recency() -> None:
    p, _ = composed("John waved. Mary nodded. He jumped. She bowed.")
    assert clip(p, "jump")[0].startswith("john/") and clip(p, "bow")[0].startswith("mary/")


def test_unknown_verb_reported_rest_composed() -> None:
    p, c = composed("John flibbered. Mary waved.")
    assert any("unknown verb 'flibber'" in m and "closest" in m for m in c.problems)
    assert clip(p, "wave", "mary")


def test_bounded_unrepeatable_for_hours_is_odd() -> None:
    p, c = composed("John entered the house for hours.")
    assert any("is odd" in m and "enter" in m for m in c.problems)
    assert clip(p, "walk")[1].loops >= 1


def test_conflicting_simultaneous_actions_are_sequenced() -> None:
    p, c = composed("John waved while he knocked on the door.")
    assert any("sequenced" in m for m in c.problems)
    s = resolve(p)
    wave, knock = clip(p, "wave")[1], clip(p, "knock")[1]
    assert not s.clip_ranges[wave.id].overlaps(s.clip_ranges[knock.id])


def test_deterministic_and_one_undo_restores() -> None:
    text = "John waved while he walked to the door. Nancy picked up the mug."
    assert to_bytes(composed(text)[0]) == to_bytes(composed(text)[0])
    p = Project()
    before = to_bytes(p)
    c = compose(text, p)
    assert to_bytes(p) == before  # composing changes nothing by itself
    c.macro.do(p)
    c.macro.undo(p)
    assert to_bytes(p) == before


def test_into_appends_after_the_end() -> None:
    p, _ = composed("John jumped.")
    p, _ = composed("John waved.", p)
    s = resolve(p)
    assert s.clip_ranges[clip(p, "wave")[1].id].start_s == pytest.approx(1.6)
    assert len(p.characters) == 1


def studio(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "studio", *args], capture_output=True, text=True, cwd=cwd, timeout=60
    )


def test_cli_compose_then_info(tmp_path: Path) -> None:
    run = studio(
        "compose", "Mary sat down and then she nodded.", "-o", "a.eml", "--no-speech", cwd=tmp_path
    )
    assert run.returncode == 0, run.stderr
    info = json.loads(studio("info", "--json", "a.eml", cwd=tmp_path).stdout)
    tracks = {t["id"]: t for t in info["tracks"]}
    assert tracks["mary/whole_body"]["clips"][0]["name"] == "sit_down"
    assert info["relations"][0]["relation"] == "meets"
    run = studio(
        "compose", "John waved.", "--into", "a.eml", "-o", "b.eml", "--no-speech", cwd=tmp_path
    )
    assert run.returncode == 0, run.stderr
    info = json.loads(studio("info", "--json", "b.eml", cwd=tmp_path).stdout)
    wave = {t["id"]: t for t in info["tracks"]}["john/right_arm"]["clips"][0]
    assert wave["start"] == pytest.approx(2.8)


def test_cli_nothing_usable_exits_2(tmp_path: Path) -> None:
    run = studio("compose", "John flibbered.", "-o", "a.eml", "--no-speech", cwd=tmp_path)
    assert run.returncode == 2 and "unknown verb" in run.stderr
    assert not (tmp_path / "a.eml").exists()


def test_cli_compose_with_speech_lip_syncs(tmp_path: Path) -> None:
    run = studio("compose", 'John shouted "Hello world!"', "-o", "a.eml", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    info = json.loads(studio("info", "--json", "a.eml", cwd=tmp_path).stdout)
    tracks = {t["id"]: t for t in info["tracks"]}
    (line,) = tracks["john/speech"]["clips"]
    assert line["text"] == "Hello world!" and line["audio"].endswith(".wav")
    assert tracks["john/viseme"]["keys"]
