"""The verbs of face and body stories use (issue 14): their inflections, what each shows, and
how the lexicon reads the fields that carry a face (expression, intensity, animation null)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from studio.composer.lexicon import default_lexicon, load_lexicon
from studio.core.errors import UsageError
from studio.engine.library import builtin_library
from studio.model.kinds import Expression

LEMMAS = {
    "smiled": "smile",
    "smiling": "smile",
    "smiles": "smile",
    "hugged": "hug",
    "hugging": "hug",
    "cried": "cry",
    "cries": "cry",
    "crying": "cry",
    "nodded": "nod",
    "frowned": "frown",
    "grinned": "grin",
    "laughed": "laugh",
    "sighed": "sigh",
    "shrugged": "shrug",
    "kissed": "kiss",
    "kisses": "kiss",
    "turned": "turn",
    "pointed": "point",
    "looked": "look",
    "glanced": "glance",
    "stared": "stare",
    "knelt": "kneel",
    "wept": "weep",
    "sobbed": "sob",
}
FACES = {
    "smile": (None, Expression.JOY, 0.7),
    "grin": (None, Expression.JOY, 0.9),
    "beam": (None, Expression.JOY, 0.9),
    "laugh": ("laugh", Expression.JOY, 1.0),
    "giggle": ("laugh", Expression.JOY, 0.7),
    "chuckle": ("laugh", Expression.JOY, 0.6),
    "frown": (None, Expression.ANGER, 0.5),
    "scowl": (None, Expression.ANGER, 0.8),
    "cry": ("cry", Expression.SADNESS, 0.9),
    "weep": ("cry", Expression.SADNESS, 0.9),
    "sob": ("cry", Expression.SADNESS, 0.9),
    "sigh": ("sigh", Expression.SADNESS, 0.4),
}
BODY = {
    # lemma: (animation, valency, path)
    "shrug": ("shrug", 1, None),
    "hug": ("hug", 2, None),
    "embrace": ("hug", 2, None),
    "cuddle": ("hug", 2, None),
    "kiss": ("kiss", 2, None),
    "point at": ("point", 2, "at"),
    "turn to": ("turn", 2, "to"),
    "turn towards": ("turn", 2, "to"),
    "face": ("turn", 2, "to"),
    "turn around": ("turn", 1, None),
    "look at": ("look", 2, "at"),
    "glance at": ("look", 2, "at"),
    "stare at": ("look", 2, "at"),
    "watch": ("look", 2, "at"),
    "kneel": ("kneel_down", 1, None),
    "kneel down": ("kneel_down", 1, None),
}
SPEECH = ["asked", "replied", "answered", "exclaimed", "called", "yelled", "murmured"]
SPEECH += ["whispered", "shouted", "cried"]


@pytest.mark.parametrize(("word", "lemma"), sorted(LEMMAS.items()))
def test_inflected_forms_find_their_lemma(word: str, lemma: str) -> None:
    lex = default_lexicon()
    assert lex.lemma(word) == lemma
    assert lemma in lex.known_lemmas


@pytest.mark.parametrize("lemma", sorted(FACES))
def test_face_verbs_show_their_expression(lemma: str) -> None:
    animation, expression, intensity = FACES[lemma]
    sense = default_lexicon().verbs[lemma]
    assert (sense.animation, sense.expression, sense.intensity) == (
        animation,
        expression,
        intensity,
    )


@pytest.mark.parametrize("lemma", sorted(BODY))
def test_body_verbs_play_their_motion(lemma: str) -> None:
    sense = default_lexicon().verbs[lemma]
    assert (sense.animation, sense.valency, sense.path) == BODY[lemma]
    assert sense.expression is None


def test_every_verb_animation_is_in_the_library() -> None:
    library = builtin_library()
    missing = {
        lemma: s.animation
        for lemma, s in default_lexicon().verbs.items()
        if s.animation is not None and s.animation not in library
    }
    assert missing == {}


def test_older_verbs_keep_their_meaning() -> None:
    verbs = default_lexicon().verbs
    assert verbs["look"].animation == "look_around" and verbs["glance"].animation == "look_around"
    assert verbs["point"].animation == "point" and verbs["point"].path is None
    assert verbs["bow"].animation == "bow" and verbs["nod"].animation == "nod"
    assert verbs["wave"].expression is None and verbs["wave"].intensity is None


@pytest.mark.parametrize("word", SPEECH)
def test_speech_verbs_are_known(word: str) -> None:
    lex = default_lexicon()
    lemma = lex.lemma(word)
    assert lemma is not None and lemma in lex.communication


def test_cry_is_speech_before_a_line_and_crying_without_one() -> None:
    lex = default_lexicon()
    assert lex.action("cry", quoted=True) is None, 'Mary cried "Help!": she calls out'
    crying = lex.action("cry")
    assert crying is not None and crying.animation == "cry"
    assert lex.communication["cry"]["volume"] == "loud"
    # A verb that only acts still acts before a line: 'Tom shrugged "Whatever."'.
    shrug = lex.action("shrug", quoted=True)
    assert shrug is not None and shrug.animation == "shrug"


def _lexicon_with(tmp_path: Path, verbs: dict[str, object]) -> None:
    (tmp_path / "extra.json").write_text(json.dumps({"verbs": verbs}), encoding="utf-8")
    load_lexicon((str(tmp_path),))


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"animation": None}, "shows nothing"),
        ({"animation": None, "expression": "glee"}, "unknown expression 'glee'"),
        ({"animation": None, "expression": "joy", "intensity": 1.5}, "not 0..1"),
        ({"expression": "joy"}, "has no animation"),
    ],
)
def test_a_bad_face_entry_is_reported(
    tmp_path: Path, entry: dict[str, object], message: str
) -> None:
    with pytest.raises(UsageError, match=message):
        _lexicon_with(tmp_path, {"beam": entry})


def test_an_extra_lexicon_adds_a_face_verb(tmp_path: Path) -> None:
    (tmp_path / "extra.json").write_text(
        json.dumps({"verbs": {"pout": {"animation": None, "expression": "sadness"}}}),
        encoding="utf-8",
    )
    lex = load_lexicon((str(tmp_path),))
    pout = lex.verbs["pout"]
    assert pout.animation is None and pout.expression is Expression.SADNESS
    assert pout.intensity is None, "the default intensity applies"
    assert lex.lemma("pouted") == "pout"
