"""The composer's language knowledge: the verb lexicon and the closed word classes, read from the
JSON files of studio/data/lexicon/ (and any folder named in $STUDIO_LEXICON), merged in order.

Each file is an object of sections (`verbs`, `inflections`, `communication`, `emotions`,
`connectives`, `hypernyms`, `places`, `names`, ...); a later file adds to and overrides the
sections of an earlier one, entry by entry. docs/composer.md describes every section.
"""

from __future__ import annotations

import difflib
import functools
import json
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

from studio.core.errors import UsageError
from studio.model.kinds import Expression

LEXICON_ENV = "STUDIO_LEXICON"
"""Environment variable: extra lexicon folders (os.pathsep-separated), read after the built-in."""

_MERGED: tuple[str, ...] = ("verbs", "inflections", "communication", "emotions", "intensity")
_MERGED += ("connectives", "repetition", "numbers", "prepositions", "hypernyms", "places")
_MERGED += ("names", "pronouns", "unsupported_connectives")
_LISTS: tuple[str, ...] = ("measures", "time_words", "auxiliaries", "determiners", "particles")
_LISTS += ("copulas", "ignored_adverbs", "nonprops")


@dataclass(frozen=True)
class VerbSense:
    """What an action verb shows: a library animation and how it takes its objects, and the
    face it puts on (smile, frown, laugh); a face-only verb has no animation."""

    lemma: str
    animation: str | None
    valency: int = 1
    path: str | None = None
    purpose: str | None = None
    bounded: bool | None = None
    repeatable: bool | None = None
    loops: int = 1
    needs: str | None = None
    """A path role ("on") without which the bare verb is not understood: "set it on the table"
    is a put, "set the table" is not."""
    expression: Expression | None = None
    """The facial expression the verb shows (smile: joy, frown: anger), if any."""
    intensity: float | None = None
    """How strongly (0..1) it shows `expression`; None: the lexicon's default intensity."""


@dataclass(frozen=True)
class Lexicon:
    verbs: Mapping[str, VerbSense]
    """Every lemma (synonyms included), with particles spelt with a space: "pick up"."""
    inflections: Mapping[str, str]
    communication: Mapping[str, Mapping[str, str]]
    emotions: Mapping[str, Expression]
    intensity: Mapping[str, float]
    default_intensity: float
    connectives: Mapping[str, str]
    repetition: Mapping[str, int]
    numbers: Mapping[str, int]
    prepositions: Mapping[str, str]
    hypernyms: Mapping[str, str]
    places: Mapping[str, str]
    names: Mapping[str, str]
    pronouns: Mapping[str, str]
    words: Mapping[str, frozenset[str]] = field(default_factory=dict)
    """The plain word lists: measures, time_words, auxiliaries, determiners, particles, ..."""
    unsupported_connectives: Mapping[str, str] = field(default_factory=dict)
    """Connectives the composer cannot show ("or", "if"), with what they express, so that the
    clause they bring is reported rather than read as an object."""

    def listed(self, name: str, word: str) -> bool:
        return word in self.words.get(name, frozenset())

    @functools.cached_property
    def phrasal_heads(self) -> frozenset[str]:
        """The verbs of the particle verbs ("pick" of "pick up"): known words, though only their
        particle makes them mean something ("picked the cup up")."""
        return frozenset(v.split()[0] for v in self.verbs if " " in v)

    @functools.cached_property
    def known_lemmas(self) -> frozenset[str]:
        extra = set(self.communication) | set(self.words.get("copulas", ()))
        extra |= self.phrasal_heads
        return frozenset(set(self.verbs) | extra | set(self.words.get("auxiliaries", ())))

    def phrasal_uses(self, head: str) -> list[str]:
        """How the lexicon knows `head`: its particle verbs, and the bare verb with what it
        needs ("set ... on ..."), for messages."""
        uses = sorted(v for v in self.verbs if v.startswith(head + " "))
        sense = self.verbs.get(head)
        if sense is not None and sense.needs is not None:
            uses.insert(0, f"{head} ... {sense.needs} ...")
        return uses

    def action(self, lemma: str, quoted: bool = False) -> VerbSense | None:
        """The action `lemma` shows, or None. A verb that is also a communication verb ("cry")
        is speech when a quoted line follows it ('Mary cried "Help!"': no crying motion) and
        an action when none does ("Mary cried")."""
        if quoted and lemma in self.communication:
            return None
        return self.verbs.get(lemma)

    def connective(self, phrase: str) -> bool:
        return phrase in self.connectives or phrase in self.unsupported_connectives

    def lemma(self, word: str) -> str | None:
        """The known lemma of an inflected form (walked, walking, strolls -> walk), or None."""
        w = word.lower()
        if w in self.inflections:
            return self.inflections[w]
        for candidate in inflection_candidates(w):
            if candidate in self.known_lemmas:
                return candidate
        return None

    def closest_verbs(self, word: str, n: int = 3) -> list[str]:
        pool = sorted({*self.verbs, *self.communication})
        return difflib.get_close_matches(word, pool, n=n, cutoff=0.5)


def inflection_candidates(word: str) -> list[str]:
    """Possible lemmas of a regular form, most likely first (nodded -> nod, waved -> wave)."""
    out = [word]
    for suffix in ("ing", "ed", "es", "s"):
        if word.endswith(suffix) and len(word) > len(suffix) + 1:
            stem = word[: -len(suffix)]
            out += [stem, stem + "e"]
            if len(stem) > 2 and stem[-1] == stem[-2]:
                out.append(stem[:-1])
            if suffix in ("ed", "es") and stem.endswith("i"):
                out.append(stem[:-1] + "y")
    if word.endswith("ied"):
        out.append(word[:-3] + "y")
    return out


def guess_lemma(word: str) -> str:
    """A regular-looking lemma for a verb nobody knows (flibbered -> flibber), for messages."""
    w = word.lower()
    for suffix in ("ing", "ed", "s"):
        if w.endswith(suffix) and len(w) > len(suffix) + 2:
            return w[: -len(suffix)]
    return w


def _face(lemma: str, entry: Mapping[str, Any]) -> tuple[Expression | None, float | None]:
    """A verb entry's expression and intensity, checked."""
    name, intensity = entry.get("expression"), entry.get("intensity")
    try:
        expression = None if name is None else Expression(name)
    except ValueError:
        known = ", ".join(e.value for e in Expression)
        raise UsageError(
            f"lexicon: verb {lemma!r}: unknown expression {name!r} (known: {known})"
        ) from None
    if intensity is not None and (
        isinstance(intensity, bool)
        or not isinstance(intensity, int | float)
        or not 0.0 <= intensity <= 1.0
    ):
        raise UsageError(f"lexicon: verb {lemma!r}: intensity {intensity!r} is not 0..1")
    return expression, None if intensity is None else float(intensity)


def _sense(lemma: str, entry: Mapping[str, Any]) -> VerbSense:
    if "animation" not in entry:
        raise UsageError(f"lexicon: verb {lemma!r} has no animation (null for a face-only verb)")
    animation = entry["animation"]
    expression, intensity = _face(lemma, entry)
    if animation is None and expression is None:
        raise UsageError(f"lexicon: verb {lemma!r} shows nothing (no animation, no expression)")
    return VerbSense(
        lemma,
        None if animation is None else str(animation),
        valency=int(entry.get("valency", 1)),
        path=entry.get("path"),
        purpose=entry.get("purpose"),
        bounded=entry.get("bounded"),
        repeatable=entry.get("repeatable"),
        loops=int(entry.get("loops", 1)),
        needs=entry.get("needs"),
        expression=expression,
        intensity=intensity,
    )


def _senses(raw: Mapping[str, Any]) -> dict[str, VerbSense]:
    senses: dict[str, VerbSense] = {}
    for lemma, entry in raw.items():
        base = _sense(lemma, entry)
        for name in [lemma, *entry.get("synonyms", ())]:
            senses.setdefault(name, base if name == lemma else replace(base, lemma=name))
        senses[lemma] = base
    return senses


def merge_sections(documents: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """Sections of several lexicon files, later entries overriding earlier ones."""
    merged: dict[str, Any] = {name: {} for name in _MERGED}
    merged.update({name: [] for name in _LISTS})
    merged["default_intensity"] = 0.8
    for doc in documents:
        for name in _MERGED:
            merged[name].update(doc.get(name, {}))
        for name in _LISTS:
            merged[name] += [w for w in doc.get(name, ()) if w not in merged[name]]
        merged["default_intensity"] = float(
            doc.get("default_intensity", merged["default_intensity"])
        )
    return merged


def build(sections: Mapping[str, Any]) -> Lexicon:
    emotions = {}
    for word, name in sections["emotions"].items():
        try:
            emotions[word] = Expression(name)
        except ValueError:
            raise UsageError(
                f"lexicon: emotion word {word!r}: unknown expression {name!r}"
            ) from None
    return Lexicon(
        verbs=_senses(sections["verbs"]),
        inflections=dict(sections["inflections"]),
        communication={k: dict(v) for k, v in sections["communication"].items()},
        emotions=emotions,
        intensity={k: float(v) for k, v in sections["intensity"].items()},
        default_intensity=float(sections["default_intensity"]),
        connectives=dict(sections["connectives"]),
        repetition={k: int(v) for k, v in sections["repetition"].items()},
        numbers={k: int(v) for k, v in sections["numbers"].items()},
        prepositions=dict(sections["prepositions"]),
        hypernyms=dict(sections["hypernyms"]),
        places=dict(sections["places"]),
        names=dict(sections["names"]),
        pronouns=dict(sections["pronouns"]),
        words={name: frozenset(sections[name]) for name in _LISTS},
        unsupported_connectives=dict(sections["unsupported_connectives"]),
    )


def _builtin_documents() -> list[dict[str, Any]]:
    folder = resources.files("studio.data").joinpath("lexicon")
    names = sorted(e.name for e in folder.iterdir() if e.name.endswith(".json"))
    return [json.loads(folder.joinpath(n).read_text("utf-8")) for n in names]


def _folder_documents(folder: Path) -> list[dict[str, Any]]:
    docs = []
    for path in sorted(folder.glob("*.json")):
        try:
            docs.append(json.loads(path.read_text("utf-8")))
        except (OSError, json.JSONDecodeError) as e:
            raise UsageError(f"{path}: not a lexicon file ({e})") from None
    return docs


@functools.cache
def load_lexicon(extra: tuple[str, ...] = ()) -> Lexicon:
    """The built-in lexicon plus the files in `extra` folders (read once per set of folders)."""
    docs = _builtin_documents()
    for folder in extra:
        docs += _folder_documents(Path(folder))
    return build(merge_sections(docs))


def default_lexicon() -> Lexicon:
    """The built-in lexicon extended by the folders of $STUDIO_LEXICON."""
    env = os.environ.get(LEXICON_ENV, "")
    return load_lexicon(tuple(p for p in env.split(os.pathsep) if p))
