"""The surface transformer and language analysis: sentences, clauses, verbs and adverbials."""

from __future__ import annotations

from studio.composer.lexicon import default_lexicon
from studio.composer.parse import Analyser, tokenize
from studio.model.kinds import Expression


def analyse(text: str):  # type: ignore[no-untyped-def]
    return Analyser(default_lexicon()).sentences(text)


def test_quotes_are_one_token_and_do_not_end_sentences() -> None:
    toks = tokenize('John said "Hello world! Bye." happily.')
    assert [t.kind for t in toks] == ["word", "word", "quote", "word", "punct"]
    assert len(analyse('John said "Hello world! Bye." happily. Mary nodded.')) == 2


def test_inflections_and_particles_lemmatise() -> None:
    lex = default_lexicon()
    assert [lex.lemma(w) for w in ("walked", "walking", "strolls", "nodded", "waved", "slept")] == [
        "walk",
        "walking" and "walk",
        "stroll",
        "nod",
        "wave",
        "sleep",
    ]
    (s,) = analyse("Mary is walking. ")
    assert s.clauses[0].verb == "walk"
    (s,) = analyse("Mary sat down and then she picked up the mug.")
    assert [c.verb for c in s.clauses] == ["sit down", "pick up"]
    assert s.clauses[1].objects[0].head == "mug"
    assert s.links[0].connective == "and then"


def test_connectives_split_clauses_but_coordinated_subjects_do_not() -> None:
    (s,) = analyse("John and Mary bowed at the same time.")
    assert len(s.clauses) == 1 and [m.word for m in s.clauses[0].subjects] == ["John", "Mary"]
    assert s.clauses[0].simultaneous
    (s,) = analyse("Before John left, Mary waved.")
    assert [c.verb for c in s.clauses] == ["wave", "leave"] and s.links[0].connective == "before"


def test_adverbials_repetition_measure_emotion_and_prefix() -> None:
    (s,) = analyse("John knocked on the door three times.")
    c = s.clauses[0]
    assert c.repetition == 3 and c.paths[0][1].head == "door"
    (s,) = analyse("John slept until midnight.")
    assert s.clauses[0].measure == "until midnight" and not s.links
    (s,) = analyse("Mary felt very ill.")
    assert s.clauses[0].emotion == (Expression.SADNESS, 1.0)
    (s,) = analyse("He re-knocked.")
    assert s.clauses[0].re_prefix and s.clauses[0].verb == "knock"


def test_valency_three_and_unknown_verbs() -> None:
    (s,) = analyse("Nancy gave John a loaf of bread.")
    c = s.clauses[0]
    assert c.verb == "give" and c.persons[0].word == "John" and c.objects[0].head == "loaf"
    (s,) = analyse("John flibbered.")
    assert s.clauses[0].verb == "flibber" and not s.clauses[0].known_verb


def test_a_quote_ending_a_sentence_ends_it_and_a_leading_quote_keeps_its_speaker() -> None:
    from studio.composer.compose import compose
    from studio.model.project import Project

    result = compose('John said "Hello!" Mary nodded. "Good night!" John said.', Project())
    project = Project()
    result.macro.do(project)
    speech = {
        t.character_id: [c.name for c in t.clips]
        for t in project.tracks
        if t.kind.value == "speech" and t.clips
    }
    assert speech == {"john": ["Hello!", "Good night!"]}
    assert [c.name for c in project.track("mary/head").clips] == ["nod"]
