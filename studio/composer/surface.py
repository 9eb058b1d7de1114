"""CONFUCIUS' surface transformer: the words, numbers, punctuation and quoted lines of a text
(a quote, "..." or “...”, is one token), and the sentences they make, ending at . ! or ?
outside quotes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

_TOKEN = re.compile(
    r'"(?P<q1>[^"]*)"|\u201c(?P<q2>[^\u201d]*)\u201d|(?P<word>[A-Za-z]+(?:[-\'][A-Za-z]+)*)'
    r"|(?P<num>\d+)|(?P<punct>[.!?,;:])"
)
SENTENCE_END = frozenset(".!?")


@dataclass(frozen=True)
class Token:
    text: str
    kind: str
    """"word", "quote", "number" or "punct"."""
    start: int
    end: int

    @property
    def low(self) -> str:
        return self.text.lower()


def tokenize(text: str) -> list[Token]:
    tokens = []
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup or "word"
        if kind in ("q1", "q2"):
            tokens.append(Token(m.group(kind).strip(), "quote", m.start(), m.end()))
        else:
            tokens.append(Token(m.group(0), kind, m.start(), m.end()))
    return tokens


_SAID = frozenset(
    {"said", "says", "asked", "asks", "replied", "shouted", "whispered", "answered", "cried"}
)


def _quote_ends_sentence(tokens: list[Token], i: int) -> bool:
    """`"Hello!" Mary nodded.`: a quote ending in . ! or ? followed by a capitalised word ends
    the sentence, unless that word's clause says who spoke (`"Hello!" John said.`)."""
    t = tokens[i]
    if t.kind != "quote" or not t.text or t.text[-1] not in SENTENCE_END:
        return False
    following = tokens[i + 1 : i + 3]
    if not following or following[0].kind != "word" or not following[0].text[:1].isupper():
        return False
    if _own_line_follows(tokens, i + 1):
        return True  # `"Are you busy?" She replied "Not at all."`: she says a line of her own
    return not any(f.low in _SAID for f in following)


def _own_line_follows(tokens: list[Token], i: int) -> bool:
    """Whether another quoted line comes before the end of the sentence starting at token i."""
    for t in tokens[i:]:
        if t.kind == "quote":
            return True
        if t.kind == "punct" and t.text in SENTENCE_END:
            return False
    return False


def split_sentences(tokens: list[Token]) -> list[list[Token]]:
    sentences: list[list[Token]] = [[]]
    for i, t in enumerate(tokens):
        sentences[-1].append(t)
        if (t.kind == "punct" and t.text in SENTENCE_END) or _quote_ends_sentence(tokens, i):
            sentences.append([])
    return [s for s in sentences if any(t.kind != "punct" for t in s)]
