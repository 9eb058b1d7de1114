"""SABLE markup as SSML: word marks numbered as layout() numbers words, SABLE mapped, text escaped."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from hypothesis import given
from hypothesis import strategies as st

from studio.model.markup import Markup, MarkupElement, MarkupNode, layout
from studio.speech.ssml import markup_to_ssml, speakable, word_mark_index


def el(tag: str, *children: MarkupNode, **attrs: str) -> MarkupElement:
    return MarkupElement(tag, tuple(attrs.items()), tuple(children))


HELLO_WORLD = Markup(
    (el("div", "Hello", el("emph", el("tm", name="t2", event="onStart"), "world!")),)
)


def marks(ssml: str) -> list[str]:
    return re.findall(r'<mark name="([^"]*)"/>', ssml)


def spoken(ssml: str) -> str:
    return " ".join("".join(ET.fromstring(ssml).itertext()).split())


def test_hello_world_has_a_mark_before_each_word_and_the_marker_before_world() -> None:
    doc = markup_to_ssml(HELLO_WORLD)
    assert marks(doc.text) == ["w:0", "t2", "w:1"]
    assert spoken(doc.text) == "Hello world!"  # the words stay apart across </emph>
    assert '<emphasis level="moderate">' in doc.text
    assert doc.text.startswith("<speak><s>")
    assert doc.word_count == 2
    assert doc.warnings == ()


def test_text_is_escaped_and_still_well_formed() -> None:
    doc = markup_to_ssml(Markup(('Tom & Jerry <3 "quotes"',)))
    assert spoken(doc.text) == 'Tom & Jerry <3 "quotes"'
    assert marks(doc.text) == ["w:0", "w:1", "w:2", "w:3", "w:4"]


def test_sable_prosody_breaks_and_voices_map_onto_ssml() -> None:
    markup = Markup(
        (
            el("emph", "very", level="strong"),
            el("break", msec="500"),
            el("break", level="large"),
            el("rate", "fast", speed="+50%"),
            el("pitch", "low", base="-20%"),
            el("volume", "loud", level="loud"),
            el("div", "para", type="paragraph"),
            el("speaker", "she", gender="female", age="child"),
            el("language", "ola", code="pt"),
        )
    )
    text = markup_to_ssml(markup).text
    ET.fromstring(text)
    for expected in (
        '<emphasis level="strong">',
        '<break time="500ms"/>',
        '<break time="600ms"/>',
        '<prosody rate="150%">',
        '<prosody pitch="80%">',
        '<prosody volume="loud">',
        "<p>",
        '<voice gender="female" age="8">',
        '<voice xml:lang="pt">',
    ):
        assert expected in text


def test_an_unknown_element_keeps_its_text_and_warns_with_its_tag() -> None:
    doc = markup_to_ssml(Markup(("say", el("whisper", "softly", "now"))))
    assert spoken(doc.text) == "say softly now"
    assert any("<whisper>" in w for w in doc.warnings)
    assert doc.word_count == 3


def test_pron_sub_speaks_the_alias_and_its_words_share_it() -> None:
    doc = markup_to_ssml(Markup(("see", el("pron", "Dr. Who", sub="Doctor Who"), "now")))
    assert spoken(doc.text) == "see Doctor Who now"
    assert marks(doc.text) == ["w:0", "w:1", "w:2", "w:3"]
    assert doc.shared_words == ((1, 2),)


def test_emoji_and_control_characters_are_dropped_with_a_warning() -> None:
    doc = markup_to_ssml(Markup(("Hi \U0001f642 there\x07!",)))
    assert "\U0001f642" not in doc.text and "\x07" not in doc.text
    assert doc.word_count == 3  # the emoji still counts as a word, as layout() says
    assert any("U+1F642" in w for w in doc.warnings)
    assert speakable("caf\u00e9 \u20ac5") == ("caf\u00e9 \u20ac5", "")


def test_word_mark_names_are_recognised() -> None:
    assert word_mark_index("w:12") == 12
    assert word_mark_index("t2") is None
    assert word_mark_index("w:x") is None


_WORD = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), min_size=1, max_size=8)
_TAGS = st.sampled_from(["emph", "div", "rate", "pitch", "volume", "speaker", "sayas", "bc", "zzz"])


def _trees() -> st.SearchStrategy[MarkupNode]:
    leaves = st.one_of(
        _WORD,
        st.builds(lambda n: el("tm", name=f"m{n}", event="onStart"), st.integers(0, 9)),
        st.builds(lambda: el("break", msec="100")),
    )
    return st.recursive(
        leaves, lambda kids: st.builds(lambda t, c: el(t, *c), _TAGS, st.lists(kids, max_size=3))
    )


@given(st.lists(_trees(), max_size=6))
def test_every_word_of_the_layout_gets_its_mark_in_order(nodes: list[MarkupNode]) -> None:
    markup = Markup(tuple(nodes))
    doc = markup_to_ssml(markup)
    ET.fromstring(doc.text)  # always well-formed XML
    words = [m for m in marks(doc.text) if word_mark_index(m) is not None]
    assert words == [f"w:{i}" for i in range(len(layout(markup).words))]
    assert doc.word_count == len(layout(markup).words)
