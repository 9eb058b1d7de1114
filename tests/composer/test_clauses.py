"""Sentences of several clauses: fronted subordinate clauses ("While John walked, he said ..."),
"until", "set ... down / on ...", commas, speakers after their lines, and connectives the
composer cannot show. Each clause becomes its clips, related as Table 1 of the CONFUCIUS paper
(docs/composer.md) says, the relation holding on the resolved schedule; what cannot be used is
in the composition's problems, never dropped without a word."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from studio.composer.compose import Composition, compose
from studio.composer.lexicon import default_lexicon
from studio.composer.parse import Analyser
from studio.core.time import TIME_TOLERANCE_S, TimeRange
from studio.model.allen import AllenRelation as R
from studio.model.allen import relation_between
from studio.model.content import AnimationContent, SpeechContent
from studio.model.kinds import Expression
from studio.model.markup import layout
from studio.model.project import Clip, ExpressionKey, Project, Relation
from studio.model.schedule import resolve


def composed(text: str) -> tuple[Project, Composition]:
    p = Project()
    c = compose(text, p)
    c.macro.do(p)
    return p, c


def clips(p: Project) -> list[tuple[str, str]]:
    """(track, name) of every clip, a line by its text, in time order."""
    s = resolve(p)
    found = [(s.clip_ranges[c.id].start_s, t.id, _name(c)) for t, c in p.clips()]
    return [(track, name) for _, track, name in sorted(found)]


def _name(c: Clip) -> str:
    return layout(c.content.markup).text if isinstance(c.content, SpeechContent) else c.name


def clip(p: Project, name: str, character: str | None = None) -> Clip:
    for t, c in p.clips():
        if _name(c) == name and (character is None or t.character_id == character):
            return c
    raise AssertionError(f"no {name} clip")


def span(p: Project, c: Clip) -> TimeRange:
    return resolve(p).clip_ranges[c.id]


def related(p: Project, a: Clip, b: Clip) -> R:
    """The relation of a to b on the resolved schedule, which the project must constrain and
    which must hold there."""
    s = resolve(p)
    rel = relation_between(s.clip_ranges[a.id], s.clip_ranges[b.id])
    assert Relation(a.id, b.id, rel) in p.relations or Relation(b.id, a.id, rel.inverse) in (
        p.relations
    ), f"{a.id} {rel} {b.id} is not among {p.relations}"
    assert not [w.message for w in s.warnings if "does not hold" in w.message]
    return rel


def nothing_dropped(text: str, c: Composition) -> None:
    """Every clause of the text is in a composed clip's words or named in a problem."""
    for sentence in Analyser(default_lexicon()).sentences(text):
        for clause in sentence.clauses:
            shown = any(m.words == clause.text for m in c.clips)
            told = any(clause.text in m for m in c.problems)
            assert shown or told, f"'{clause.text}' is neither composed nor reported"


# -- fronted subordinate clauses -------------------------------------------------------------


def test_while_john_walked_he_said_hello_there() -> None:
    text = 'While John walked, he said "Hello there."'
    p, c = composed(text)
    assert clips(p) == [("john/lower_body", "walk"), ("john/speech", "Hello there.")]
    walk, line = clip(p, "walk"), clip(p, "Hello there.")
    assert related(p, line, walk) is R.DURING
    assert walk.loops >= 2  # the walk loops to cover the line
    assert [ch.id for ch in p.characters] == ["john"]
    assert c.problems == []
    nothing_dropped(text, c)


def test_when_mary_arrived_john_waved() -> None:
    p, c = composed("When Mary arrived, John waved.")
    assert sorted(clips(p)) == [("john/right_arm", "wave"), ("mary/lower_body", "walk")]
    wave, walk = clip(p, "wave"), clip(p, "walk")
    assert related(p, wave, walk) in (R.STARTS, R.STARTED_BY)
    assert span(p, wave).start_s == pytest.approx(span(p, walk).start_s)
    assert c.problems == []


def test_after_john_sat_down_he_said_hi() -> None:
    p, c = composed('After John sat down, he said "Hi."')
    assert clips(p) == [("john/whole_body", "sit_down"), ("john/speech", "Hi.")]
    line, sit = clip(p, "Hi."), clip(p, "sit_down")
    assert related(p, line, sit) is R.PRECEDED_BY
    assert c.problems == []


@pytest.mark.parametrize("text", ["Before Mary left, she waved.", "Before she left, Mary waved."])
def test_before_mary_left_she_waved(text: str) -> None:
    p, c = composed(text)
    made = clips(p)
    # She waves, then leaves the room (made for her to leave) through its door: turns and walks.
    assert made[0] == ("mary/right_arm", "wave")
    assert {name for _, name in made[1:]} == {"turn", "walk"}
    assert related(p, clip(p, "wave"), clip(p, "turn")) is R.PRECEDES
    assert [ch.id for ch in p.characters] == ["mary"]
    assert c.problems == []


def test_a_fronted_clause_without_a_comma_still_ends_where_the_main_clause_starts() -> None:
    p, c = composed("When Mary arrived John waved.")
    assert sorted(clips(p)) == [("john/right_arm", "wave"), ("mary/lower_body", "walk")]
    assert related(p, clip(p, "wave"), clip(p, "walk")) in (R.STARTS, R.STARTED_BY)
    assert c.problems == []


def test_a_fronted_line_ending_in_a_comma_ends_its_clause() -> None:
    p, c = composed('When John said "Go," Mary ran.')
    assert sorted(clips(p)) == [("john/speech", "Go"), ("mary/lower_body", "run")]
    run, line = clip(p, "run"), clip(p, "Go")
    assert related(p, run, line) in (R.STARTS, R.STARTED_BY)
    assert c.problems == []


@pytest.mark.parametrize(
    "text", ["As soon as Mary arrived, John waved.", "Once Mary arrived, John waved."]
)
def test_as_soon_as_and_once_start_the_main_clause_as_the_other_ends(text: str) -> None:
    p, c = composed(text)
    # Mary comes in through the door of a room (turns and walks); John waves as she arrives.
    made = clips(p)
    assert ("john/right_arm", "wave") in made
    assert {name for track, name in made if track.startswith("mary/")} == {"turn", "walk"}
    arrived = max(
        (cl for t, cl in p.clips() if t.character_id == "mary"),
        key=lambda cl: resolve(p).clip_ranges[cl.id].end_s,
    )
    assert related(p, clip(p, "wave"), arrived) is R.MET_BY
    assert sorted(ch.id for ch in p.characters) == ["john", "mary"]  # "Once" is nobody
    assert c.problems == []


def test_they_in_the_main_clause_are_the_subjects_of_the_fronted_one() -> None:
    p, c = composed("When John and Mary arrived, they bowed.")
    names = sorted(clips(p))
    assert names == [
        ("john/lower_body", "walk"),
        ("john/whole_body", "bow"),
        ("mary/lower_body", "walk"),
        ("mary/whole_body", "bow"),
    ]
    # A bow and a walk both hold the whole body: sequenced, and said so.
    assert any("sequenced" in m for m in c.problems)
    assert related(p, clip(p, "bow", "john"), clip(p, "walk", "john")) is R.MEETS


# -- until ---------------------------------------------------------------------------------------


def test_john_walked_until_he_said_stop() -> None:
    p, c = composed('John walked until he said "Stop."')
    assert clips(p) == [("john/lower_body", "walk"), ("john/speech", "Stop.")]
    walk, line = clip(p, "walk"), clip(p, "Stop.")
    assert related(p, walk, line) is R.FINISHED_BY
    assert span(p, walk).end_s == pytest.approx(span(p, line).end_s, abs=TIME_TOLERANCE_S)
    assert c.problems == []


def test_until_a_long_line_the_walk_loops_to_end_with_it() -> None:
    text = 'John walked until he said "Stop right there, you have walked far enough for today."'
    p, c = composed(text)
    walk, line = clip(p, "walk"), clip(p, text.split('"')[1])
    assert related(p, walk, line) is R.FINISHED_BY
    assert walk.loops >= 3 and span(p, walk).duration_s > span(p, line).duration_s
    assert c.problems == []


@pytest.mark.parametrize(
    "text", ["John walked until Mary arrived.", "John kept walking until Mary waved."]
)
def test_until_another_event_the_activity_outlasts_it_and_ends_with_it(text: str) -> None:
    p, c = composed(text)
    walk = clip(p, "walk", "john")
    other = next(x for t, x in p.clips() if t.character_id == "mary")
    assert related(p, walk, other) is R.FINISHED_BY
    assert walk.loops == 2
    assert c.problems == []


def test_a_fronted_until() -> None:
    p, c = composed('Until John said "Stop," Mary walked.')
    assert related(p, clip(p, "walk", "mary"), clip(p, "Stop", "john")) is R.FINISHED_BY
    assert c.problems == []


def test_until_on_a_motion_that_cannot_last_is_reported() -> None:
    line = "I will be back in a little while, wait for me here please."
    p, c = composed(f'John sat down until Mary said "{line}"')
    sit, said = clip(p, "sit_down"), clip(p, line)
    assert related(p, sit, said) is R.FINISHES  # what holds, and it is said why
    assert any("cannot last until" in m and "sit_down" in m for m in c.problems)


def test_until_midnight_stays_a_measure() -> None:
    p, c = composed("John slept until midnight.")
    assert clips(p) == [("john/whole_body", "sleep")] and p.relations == []
    assert any("'until midnight' loops sleep" in m for m in c.problems)


def test_studio_info_reports_the_until_relation_holding(tmp_path: Path) -> None:
    """Composed with speech, on the line's real length, which `studio info` reports."""
    out = tmp_path / "x.eml"
    text = 'John walked until he said "Stop."'
    run = subprocess.run(
        [sys.executable, "-m", "studio", "compose", text, "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == 0, run.stderr
    info = subprocess.run(
        [sys.executable, "-m", "studio", "info", "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    summary = json.loads(info.stdout)
    spans = {
        c["id"]: TimeRange(c["start"], c["end"] - c["start"])
        for t in summary["tracks"]
        for c in t.get("clips", [])
    }
    (rel,) = summary["relations"]
    assert rel["relation"] == "finished_by"
    assert relation_between(spans[rel["a"]], spans[rel["b"]]).value == "finished_by"
    assert not [w for w in summary["warnings"] if "relation" in w]


# -- set ------------------------------------------------------------------------------------------


def _prop_of(c: Clip) -> str | None:
    assert isinstance(c.content, AnimationContent)
    return c.content.prop


def test_mary_set_the_cup_down() -> None:
    p, c = composed("Mary set the cup down.")
    assert clips(p) == [("mary/whole_body", "put_down")]
    assert _prop_of(clip(p, "put_down")) == "cup1"
    assert c.problems == []


@pytest.mark.parametrize(
    "text",
    [
        "Mary picked up the cup. She set it on the table.",
        "Mary picked up the cup and set it down on the table.",
        "Mary picked the cup up and set it on the table.",
    ],
)
def test_set_it_on_the_table_puts_it_on_the_table(text: str) -> None:
    p, c = composed(text)
    assert clips(p) == [
        ("mary/whole_body", "pick_up"),
        ("mary/lower_body", "walk"),
        ("mary/whole_body", "put_on"),
    ]
    pick, walk, put = clip(p, "pick_up"), clip(p, "walk"), clip(p, "put_on")
    assert _prop_of(pick) == _prop_of(put) == "cup1"
    assert sorted(x.kind for x in p.props) == ["cup", "table"]
    assert related(p, pick, walk) is R.MEETS and related(p, walk, put) is R.MEETS
    assert c.problems == []


@pytest.mark.parametrize("text", ["John set off.", "John set out towards the door."])
def test_set_off_still_leaves(text: str) -> None:
    p, c = composed(text)
    assert clips(p) == [("john/lower_body", "walk")]
    assert not any(isinstance(x.content, AnimationContent) and x.content.prop for _, x in p.clips())
    assert c.problems == []


@pytest.mark.parametrize("text", ["Mary set the table.", "John set the alarm off."])
def test_other_uses_of_set_are_reported_not_guessed(text: str) -> None:
    p, c = composed(text)
    assert clips(p) == []
    (problem,) = c.problems
    assert f"'{text[:-1]}'" in problem and "'set' is understood only as" in problem
    assert "'set ... on ...'" in problem and "'set down'" in problem and "'set off'" in problem


def test_a_particle_verb_without_its_particle_says_which_it_knows() -> None:
    p, c = composed("John shook hands with Mary.")
    assert clips(p) == []
    assert any("'shook' is understood only as 'shake head'" in m for m in c.problems)


# -- other sentences of the same shape ----------------------------------------------------------


def test_a_comma_list_of_actions_is_a_sequence() -> None:
    text = "John stood up, waved and left."
    p, c = composed(text)
    made = clips(p)
    assert made[:2] == [("john/whole_body", "stand_up"), ("john/right_arm", "wave")]
    assert {name for _, name in made[2:]} == {"turn", "walk"}  # out through the room's door
    up, wave, leave = clip(p, "stand_up"), clip(p, "wave"), clip(p, "turn")
    assert related(p, up, wave) is R.MEETS and related(p, wave, leave) is R.MEETS
    assert c.problems == []
    nothing_dropped(text, c)


@pytest.mark.parametrize(
    ("text", "rel"),
    [
        ("John waved, Mary nodded.", R.MEETS),
        ("John waved but Mary nodded.", R.MEETS),
        ("John waved because Mary nodded.", R.MET_BY),
    ],
)
def test_two_people_joined_by_a_comma_but_or_because(text: str, rel: R) -> None:
    p, c = composed(text)
    assert sorted(clips(p)) == [("john/right_arm", "wave"), ("mary/head", "nod")]
    assert related(p, clip(p, "wave"), clip(p, "nod")) is rel
    assert c.problems == []


def test_said_john_after_his_line() -> None:
    p, c = composed('"Hello," said John.')
    assert clips(p) == [("john/speech", "Hello")]
    assert c.problems == []


def test_a_line_split_by_its_speaker_is_one_line() -> None:
    p, c = composed('"Hello," said John, "how are you?"')
    assert clips(p) == [("john/speech", "Hello, how are you?")]
    assert c.problems == []


def test_a_line_ending_in_a_comma_then_another_clause() -> None:
    p, c = composed('John said "Go," Mary ran.')
    assert clips(p) == [("john/speech", "Go"), ("mary/lower_body", "run")]
    assert related(p, clip(p, "Go"), clip(p, "run")) is R.MEETS
    assert c.problems == []


def test_an_opening_adverb_is_not_a_character() -> None:
    p, c = composed("Suddenly, John waved. Yesterday Mary nodded.")
    assert clips(p) == [("john/right_arm", "wave"), ("mary/head", "nod")]
    assert sorted(ch.id for ch in p.characters) == ["john", "mary"]
    assert c.problems == []


def test_a_manner_word_before_the_verb_colours_it() -> None:
    p, c = composed("Mary waved and then she happily nodded.")
    assert clips(p) == [("mary/right_arm", "wave"), ("mary/head", "nod")]
    joy = p.track("mary/expression").keys[0]
    assert isinstance(joy, ExpressionKey) and joy.expression is Expression.JOY
    assert c.problems == []


@pytest.mark.parametrize(
    ("text", "kept", "word"),
    [
        ("John waved or nodded.", ("john/right_arm", "wave"), "'or'"),
        ("If Mary waves, John nods.", ("john/head", "nod"), "'if'"),
    ],
)
def test_a_connective_it_cannot_show_is_reported_with_its_clause(
    text: str, kept: tuple[str, str], word: str
) -> None:
    p, c = composed(text)
    assert clips(p) == [kept]
    assert [ch.id for ch in p.characters] == ["john"]
    (problem,) = c.problems
    assert word in problem and "left out" in problem
    nothing_dropped(text, c)


def test_an_unknown_verb_after_and_is_reported_as_a_verb() -> None:
    text = "John looked at Mary and flibbered."
    p, c = composed(text)
    # He turns to her first (she stands beside him), then looks.
    assert clips(p) == [("john/lower_body", "turn"), ("john/head", "look")]
    assert any("unknown verb" in m and "'flibbered'" in m for m in c.problems)
    nothing_dropped(text, c)


@pytest.mark.parametrize(
    "text",
    [
        'While John walked, he said "Hello there."',
        "When Mary arrived, John waved.",
        'After John sat down, he said "Hi."',
        "Before Mary left, she waved.",
        'John walked until he said "Stop."',
        "Mary set the cup down.",
        "Mary set the table.",
        "John set off.",
        "John waved, Mary nodded.",
        "John waved to Mary and Sue.",
        "Mary waved back.",
        "John, who was tired, sat down.",
        'Mary said "Hi, John," and waved.',
        "Before leaving, John waved.",
    ],
)
def test_every_clause_is_composed_or_reported(text: str) -> None:
    _, c = composed(text)
    nothing_dropped(text, c)
