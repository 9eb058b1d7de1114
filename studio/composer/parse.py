"""CONFUCIUS' language analysis, as a small deterministic rule-based analyser over the surface
transformer's tokens and sentences (studio.composer.surface): clauses joined by temporal
connectives, and per clause its subjects, verb (lemma and particle), objects, prepositional
phrases and adverbials.

Nothing here knows the project: names and pronouns stay words until studio.composer.semantics
resolves them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from studio.composer.lexicon import Lexicon, guess_lemma
from studio.composer.surface import SENTENCE_END, Token, split_sentences, tokenize
from studio.model.kinds import Expression

_SUBORDINATORS = frozenset(
    {"before", "after", "when", "whenever", "while", "whilst", "as", "until", "till", "since"}
)
_SUBORDINATORS |= {"as soon as", "during", "once", "because", "if", "unless"}
_OBJECT_PRONOUNS = frozenset({"him", "her", "them", "his", "their", "its"})


@dataclass(frozen=True)
class Mention:
    """A word that names a character: a proper name or a pronoun."""

    word: str
    pronoun: bool = False


@dataclass(frozen=True)
class NounPhrase:
    head: str
    words: str


@dataclass
class Clause:
    text: str
    subjects: list[Mention] = field(default_factory=list)
    verb: str | None = None
    """The lemma (particle included: "pick up"), or the guessed lemma of an unknown verb."""
    verb_word: str = ""
    known_verb: bool = False
    re_prefix: bool = False
    objects: list[NounPhrase] = field(default_factory=list)
    persons: list[Mention] = field(default_factory=list)
    """Characters after the verb: the recipient of "gave John a loaf", the object of "pushed Mary"."""
    paths: list[tuple[str, NounPhrase]] = field(default_factory=list)
    quote: str | None = None
    emotion: tuple[Expression, float] | None = None
    repetition: int | None = None
    measure: str | None = None
    simultaneous: bool = False


@dataclass(frozen=True)
class Link:
    """Clause `a` stands in the connective's relation to clause `b` ("a while b")."""

    a: int
    b: int
    connective: str


@dataclass
class Sentence:
    text: str
    clauses: list[Clause]
    links: list[Link]
    lead: str | None = None
    """A connective opening the sentence ("Meanwhile", "Then"): how it follows the one before."""
    fronted: bool = False
    """The last clause is a subordinate one that opens the sentence ("While John walked, he
    said ..."): it is placed against the main clause, but read first (for pronouns)."""

    @property
    def text_order(self) -> list[int]:
        """The clauses in the order the text has them."""
        n = len(self.clauses)
        return [n - 1, *range(n - 1)] if self.fronted else list(range(n))


def _match(lex: Lexicon, words: list[str], i: int, phrases: object) -> str | None:
    """The longest phrase (up to four words) of `phrases` starting at word i."""
    for n in (4, 3, 2, 1):
        cand = " ".join(words[i : i + n])
        if len(words[i : i + n]) == n and cand in phrases:  # type: ignore[operator]
            return cand
    return None


class Analyser:
    """Sentences of a text, analysed with one lexicon."""

    def __init__(self, lex: Lexicon) -> None:
        self.lex = lex
        self.connectives = {**lex.connectives, **lex.unsupported_connectives}

    # -- word classes -----------------------------------------------------------------------
    def is_name(self, t: Token, first: bool) -> bool:
        if t.kind != "word" or not t.text[0].isupper():
            return False
        low, lex = t.low, self.lex
        if low in lex.names:
            return True
        if low in lex.pronouns or lex.listed("determiners", low) or lex.connective(low):
            return False
        if lex.listed("time_words", low):
            return False
        if first:
            known = lex.lemma(low) is not None or low in lex.emotions
            return not known and not lex.listed("ignored_adverbs", low)
        return True

    def is_verb(self, low: str) -> bool:
        lemma = self.lex.lemma(low)
        return lemma is not None and lemma in self.lex.known_lemmas

    def starts_clause(self, toks: list[Token], i: int) -> bool:
        if i >= len(toks) or toks[i].kind != "word":
            return False
        low = toks[i].low
        if low in self.lex.pronouns and self.lex.pronouns[low] != "none":
            return low not in _OBJECT_PRONOUNS
        # "and smiled": a past form the lexicon lacks is still a verb, to report as unknown.
        past = low.endswith("ed") and len(low) > 4 and toks[i].text.islower()
        unknown_past = past and self.lex.lemma(low) is None and low not in self.lex.emotions
        return (
            self.is_name(toks[i], False)
            or unknown_past
            or (self.is_verb(low) and not self.lex.listed("time_words", low))
        )

    def subject_at(self, toks: list[Token], i: int) -> bool:
        """Whether word i can be a subject: a name or a subject pronoun."""
        if i >= len(toks) or toks[i].kind != "word":
            return False
        low = toks[i].low
        if low in self.lex.pronouns:
            return self.lex.pronouns[low] != "none" and low not in _OBJECT_PRONOUNS
        return self.is_name(toks[i], False)

    def clause_ahead(self, toks: list[Token], i: int) -> bool:
        """Whether a clause starts at token i: its subjects (if any), then a verb."""
        rest, lex = toks[i:], self.lex
        k = self._subject_end(rest)
        while k < len(rest) and (
            lex.listed("ignored_adverbs", rest[k].low)
            or rest[k].low in lex.emotions
            or rest[k].low in lex.intensity
        ):
            k += 1
        return k < len(rest) and rest[k].kind == "word" and self.is_verb(rest[k].low)

    def _says(self, t: Token) -> bool:
        lemma = self.lex.lemma(t.low) if t.kind == "word" else None
        return lemma is not None and lemma in self.lex.communication

    # -- sentences -----------------------------------------------------------------------------
    def sentences(self, text: str) -> list[Sentence]:
        return [self.sentence(text, s) for s in split_sentences(tokenize(text))]

    def sentence(self, text: str, toks: list[Token]) -> Sentence:
        surface = text[toks[0].start : toks[-1].end]
        words = [t.low if t.kind == "word" else "\0" for t in toks]
        lead = _match(self.lex, words, 0, self.connectives)
        body, subordinate = toks, None
        if lead is not None:
            n = len(lead.split())
            split = self._fronted(toks, n) if lead in _SUBORDINATORS else None
            if split is not None:
                subordinate, body = toks[n : split[0]], toks[split[1] :]
            else:
                body = toks[n + 1 :] if n < len(toks) and toks[n].text == "," else toks[n:]
        parts = self.split_clauses(body)
        clauses = [self.clause(text, p) for p, _ in parts]
        links = [Link(k - 1, k, conn) for k, (_, conn) in enumerate(parts) if conn is not None]
        if subordinate is not None and lead is not None:
            conn, lead = lead, None
            clauses.append(self.clause(text, subordinate))
            links.append(Link(0, len(clauses) - 1, conn))
        return Sentence(surface, clauses, links, lead, fronted=subordinate is not None)

    def _fronted(self, toks: list[Token], n: int) -> tuple[int, int] | None:
        """Where the subordinate clause opening a sentence (after its connective, n words) ends
        and the main clause starts: at the first comma after its verb, or after a line ending in
        one ('When John said "Go," Mary ran'), else where a subject and its verb begin ("When
        Mary arrived John waved"). None: there is no main clause."""
        for j in range(n + 1, len(toks) - 1):
            t = toks[j]
            if t.text == "," and self._has_verb_word(toks[n:j]):
                return j, j + 1
            line = t.kind == "quote" and t.text.endswith(",")
            if line and self._has_verb_word(toks[n:j]) and self.clause_ahead(toks, j + 1):
                return j + 1, j + 1
        for j in range(n + 1, len(toks)):
            if (
                self.subject_at(toks, j)
                and self._has_verb_word(toks[n:j])
                and self.clause_ahead(toks, j)
            ):
                return j, j
        return None

    def split_clauses(self, toks: list[Token]) -> list[tuple[list[Token], str | None]]:
        """Clauses and the connective before each (None for the first)."""
        words = [t.low if t.kind == "word" else "\0" for t in toks]
        parts: list[tuple[list[Token], str | None]] = [([], None)]
        i = 0
        while i < len(toks):
            conn = _match(self.lex, words, i, self.connectives)
            current = parts[-1][0]
            if conn is not None and self._has_verb(current):
                n = len(conn.split())
                j = i + n + (1 if i + n < len(toks) and toks[i + n].text == "," else 0)
                # "John waved to Mary and Sue": a name with no verb of its own is no clause.
                people = self.subject_at(toks, j) and not self.clause_ahead(toks, j)
                if self.starts_clause(toks, j) and not people:
                    parts.append(([], conn))
                    i = j
                    continue
            # "John stood up, waved and left", 'John said "Go," Mary ran': a comma before a
            # clause of its own (a verb, or a subject and a verb) joins like "and".
            comma = toks[i].text == ","
            if comma and self._has_verb_word(current) and self.clause_ahead(toks, i + 1):
                parts.append(([], ","))
                i += 1
                continue
            if toks[i].text in SENTENCE_END:
                i += 1
                continue
            current.append(toks[i])
            i += 1
            line = toks[i - 1].kind == "quote" and toks[i - 1].text.endswith(",")
            if line and self._has_verb_word(current[:-1]) and self.clause_ahead(toks, i):
                parts.append(([], ","))
        return [(p, c) for p, c in parts if p]

    def _has_verb_word(self, toks: list[Token]) -> bool:
        """Whether the part has a verb the lexicon knows, or a line (not just "Suddenly,")."""
        rest = toks[self._subject_end(toks) :]
        return any(t.kind == "quote" or (t.kind == "word" and self.is_verb(t.low)) for t in rest)

    def _has_verb(self, toks: list[Token]) -> bool:
        k = self._subject_end(toks)
        return any(t.kind in ("word", "quote") for t in toks[k:])

    def _subject_end(self, toks: list[Token]) -> int:
        k = 0
        while k < len(toks):
            t = toks[k]
            if (t.kind == "word" and (self.is_name(t, k == 0) or t.low in self.lex.pronouns)) or (
                t.low in ("and", ",") and k > 0
            ):
                k += 1
            else:
                break
        while k > 0 and toks[k - 1].low in ("and", ","):
            k -= 1
        return k

    # -- clauses -------------------------------------------------------------------------------
    def clause(self, text: str, toks: list[Token]) -> Clause:
        c = Clause(text[toks[0].start : toks[-1].end] if toks else "")
        if toks and toks[0].kind == "quote":
            # `"Good night!" John said` is `John said "Good night!"`, and so is
            # `"Good night!" said John`.
            toks = [*toks[1:], toks[0]]
            if len(toks) > 2 and self._says(toks[0]) and self.subject_at(toks, 1):
                toks = [toks[1], toks[0], *toks[2:]]
        toks = self._opening(c, toks)
        k = self._subject_end(toks)
        c.subjects = [
            Mention(t.text, t.low in self.lex.pronouns)
            for t in toks[:k]
            if t.kind == "word" and t.low != "and"
        ]
        k = self._verb(c, toks, k)
        self._rest(c, toks, k)
        return c

    def _opening(self, c: Clause, toks: list[Token]) -> list[Token]:
        """The clause after the adverbs opening it ("Suddenly, John waved", "Yesterday John
        waved", "Happily, Mary nodded": the feeling is kept)."""
        lex = self.lex
        k = 0
        while k < len(toks) - 1 and toks[k].kind in ("word", "punct"):
            low = toks[k].low
            if low in lex.emotions and not self.is_name(toks[k], True):
                c.emotion = (lex.emotions[low], lex.default_intensity)
            elif not (
                low == "," or lex.listed("ignored_adverbs", low) or lex.listed("time_words", low)
            ):
                break
            k += 1
        return toks[k:]

    def _verb(self, c: Clause, toks: list[Token], k: int) -> int:
        lex = self.lex
        while k < len(toks) and toks[k].kind == "word":
            lemma = lex.lemma(toks[k].low)
            nxt = toks[k + 1].low if k + 1 < len(toks) else ""
            aux = lemma is not None and lex.listed("auxiliaries", lemma)
            if aux and nxt == "to":
                k += 2
            elif (
                (aux and nxt and self.is_verb(nxt) and lex.lemma(nxt) not in ("be",))
                or toks[k].low == "to"
                or lex.listed("ignored_adverbs", toks[k].low)
            ):
                k += 1
            elif toks[k].low in lex.emotions and nxt and self.is_verb(nxt):
                # "she happily nodded": the manner word before the verb.
                c.emotion = (lex.emotions[toks[k].low], lex.default_intensity)
                k += 1
            else:
                break
        if k >= len(toks) or toks[k].kind != "word":
            return k
        word = toks[k].low
        c.verb_word = toks[k].text
        lemma = lex.lemma(word)
        if lemma is None or lemma not in lex.known_lemmas:
            bare = word[3:] if word.startswith("re-") else word[2:] if word.startswith("re") else ""
            again = lex.lemma(bare) if bare else None
            if again is not None and again in lex.verbs:
                lemma, c.re_prefix = again, True
        c.known_verb = lemma is not None and lemma in lex.known_lemmas
        c.verb = lemma if c.known_verb else guess_lemma(word)
        return self._particle(c, toks, k + 1)

    def _particle(self, c: Clause, toks: list[Token], k: int) -> int:
        words = [t.low if t.kind == "word" else "\0" for t in toks]
        for skip in (0, 1):
            j = k + skip
            if j < len(words) and (skip == 0 or self.lex.listed("determiners", words[k])):
                longer = f"{c.verb} {words[j]}"
                if longer in self.lex.verbs:
                    c.verb, c.verb_word = longer, f"{c.verb_word} {toks[j].text}"
                    c.known_verb = True
                    return j + 1
        return k

    def _rest(self, c: Clause, toks: list[Token], k: int) -> None:
        lex = self.lex
        words = [t.low if t.kind == "word" else "\0" for t in toks]
        weight: float | None = None
        separable = self._separable(c)
        lines: list[Token] = []
        while k < len(toks):
            t = toks[k]
            if t.kind == "quote":
                lines.append(t)
                k += 1
                continue
            if words[k] in separable and (c.objects or c.persons):
                # The particle after the object: "set the cup down", "picked it up".
                c.verb, c.verb_word = f"{c.verb} {words[k]}", f"{c.verb_word} {t.text}"
                c.known_verb, separable = True, frozenset()
                k += 1
                continue
            counted = t.kind == "number" or words[k] in lex.numbers
            if counted and words[k + 1 : k + 2] == ["times"]:
                c.repetition = int(t.text) if t.kind == "number" else lex.numbers[words[k]]
                k += 2
                continue
            found = self._phrase(c, words, k)
            if found:
                k += found
                continue
            if words[k] in ("at", "for") and _match(lex, words, k, ("at the same time",)):
                c.simultaneous = True
                k += 4
                continue
            intensity = _match(lex, words, k, lex.intensity)
            if intensity is not None and k + len(intensity.split()) < len(words):
                after = words[k + len(intensity.split())]
                if after in lex.emotions:
                    weight = lex.intensity[intensity]
                    k += len(intensity.split())
                    continue
            if words[k] in lex.emotions:
                c.emotion = (lex.emotions[words[k]], weight or lex.default_intensity)
                k += 1
                continue
            k = self._argument(c, toks, words, k, separable)
        if lines:
            # A line split by its speaker ('"Hello," said John, "how are you?"') is one line;
            # the comma that hands it back to the narration is not said.
            text = " ".join(t.text for t in sorted(lines, key=lambda t: t.start))
            c.quote = text.removesuffix(",").rstrip() or text

    def _separable(self, c: Clause) -> frozenset[str]:
        """The particles that may follow this verb's object: those of its particle verbs that
        take an object ("set ... down"; not "set off", which takes none)."""
        if c.verb is None or " " in c.verb:
            return frozenset()
        senses = ((p, self.lex.verbs.get(f"{c.verb} {p}")) for p in self.lex.words["particles"])
        return frozenset(p for p, s in senses if s is not None and s.valency >= 2)

    def _phrase(self, c: Clause, words: list[str], k: int) -> int:
        lex = self.lex
        rep = _match(lex, words, k, lex.repetition)
        if rep is not None:
            c.repetition = lex.repetition[rep]
            return len(rep.split())
        measure = _match(lex, words, k, lex.words.get("measures", frozenset()))
        if measure is not None:
            c.measure = measure
            extra = 1 if measure == "every" and k + 1 < len(words) else 0
            return len(measure.split()) + extra
        if words[k] == "at" and _match(lex, words, k, ("at the same time",)):
            c.simultaneous = True
            return 4
        return 0

    def _argument(
        self, c: Clause, toks: list[Token], words: list[str], k: int, stops: frozenset[str]
    ) -> int:
        lex = self.lex
        prep = _match(lex, words, k, lex.prepositions)
        start = k + (len(prep.split()) if prep else 0)
        if start < len(toks) and toks[start].kind == "word":
            t = toks[start]
            person = lex.pronouns.get(t.low, "none") != "none" or self.is_name(t, False)
            if person and t.low not in ("his", "their", "its"):
                c.persons.append(Mention(t.text, t.low in lex.pronouns))
                return start + 1
        np, end = self._noun_phrase(toks, words, start, stops)
        if np is None:
            return max(end, k + 1)
        if prep is not None and lex.prepositions[prep] != "with":
            c.paths.append((lex.prepositions[prep], np))
        else:
            c.objects.append(np)
        return end

    def _noun_phrase(
        self, toks: list[Token], words: list[str], k: int, stops: frozenset[str] = frozenset()
    ) -> tuple[NounPhrase | None, int]:
        lex = self.lex
        taken: list[str] = []
        j = k
        while j < len(toks) and toks[j].kind in ("word", "number"):
            w = words[j]
            stop = (w in lex.prepositions and w != "of") or w in lex.emotions or w == "and"
            counted = (w in lex.numbers or w.isdigit()) and words[j + 1 : j + 2] == ["times"]
            if stop or counted or lex.connective(w) or self._phrase(Clause(""), words, j):
                break
            if lex.listed("ignored_adverbs", w) or w in stops:
                if taken:
                    break
                return None, j + 1  # "waved back", "walked away, slowly": no object
            taken.append(toks[j].text)
            j += 1
        nouns = [w for w in taken if not lex.listed("determiners", w.lower())]
        if not nouns:
            return None, j
        low = [w.lower() for w in nouns]
        head = low[: low.index("of")][-1] if "of" in low[1:] else low[-1]
        return NounPhrase(head, " ".join(taken)), j
