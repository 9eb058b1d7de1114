"""Viseme sets: one table per set from ARPAbet phonemes to the set's mouth shapes.

The phoneme sequence of a line (studio.model.speech_timing) stays the canonical data; a viseme
set is only a way of looking at it. A phoneme that maps to None has no mouth shape of its own
(CONFUCIUS drops consonants): co-articulation carries the neighbouring visemes across it.
Adding a set is adding one `VisemeTable` to `VISEME_TABLES`. docs/face.md explains each row.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from studio.model.kinds import VisemeSet
from studio.model.speech_timing import ARPABET, SILENCE


@dataclass(frozen=True)
class VisemeTable:
    """A viseme set: its mouth shapes, in display order, and which phoneme shows which."""

    name: str
    visemes: tuple[str, ...]
    phonemes: Mapping[str, str | None]
    """ARPAbet (no stress) and `SIL` -> viseme name, or None for "no mouth shape of its own"."""
    source: str = ""

    def __post_init__(self) -> None:
        missing = [p for p in (*ARPABET, SILENCE) if p not in self.phonemes]
        if missing:
            raise ValueError(f"viseme set {self.name} leaves out {', '.join(missing)}")
        unknown = {v for v in self.phonemes.values() if v is not None} - set(self.visemes)
        if unknown:
            raise ValueError(f"viseme set {self.name} maps to unknown {sorted(unknown)}")

    def viseme_of(self, phoneme: str) -> str | None:
        """The viseme `phoneme` shows (stress digits ignored: `AA1` is `AA`)."""
        symbol = normalise_phoneme(phoneme)
        if symbol not in self.phonemes:
            raise ValueError(f"'{phoneme}' is not an ARPAbet phoneme (nor {SILENCE})")
        return self.phonemes[symbol]


def normalise_phoneme(phoneme: str) -> str:
    """`aa1` -> `AA`: upper case, without the CMU dictionary's stress digit."""
    return phoneme.strip().upper().rstrip("012")


def _table(groups: Mapping[str | None, str]) -> dict[str, str | None]:
    """{viseme: "P B M"} -> {"P": viseme, ...}; a phoneme listed twice is a typo."""
    out: dict[str, str | None] = {}
    for viseme, phonemes in groups.items():
        for p in phonemes.split():
            if p in out:
                raise ValueError(f"phoneme {p} is listed twice")
            out[p] = viseme
    return out


# CONFUCIUS Table 7: the MPEG-4 vowel visemes merged by jaw height and lip rounding (Fig. 6's
# cardinal vowel quadrilateral): a = open/mid unrounded (MPEG-4 a and e), i = close spread,
# o = rounded (MPEG-4 q and u). Every consonant, glides W and Y included, is dropped.
MINIMAL = VisemeTable(
    VisemeSet.MINIMAL.value,
    VisemeSet.MINIMAL.visemes,
    _table(
        {
            "a": "AA AE AH AW AY EH ER EY",
            "i": "IH IY",
            "o": "AO OW OY UH UW",
            None: "B CH D DH F G HH JH K L M N NG P R S SH T TH V W Y Z ZH SIL",
        }
    ),
    "CONFUCIUS (Ma & Mc Kevitt), Table 7",
)

# MPEG-4 Table 5 (H-Anim displacers Viseme_pbm ... Viseme_u). Diphthongs take their nucleus
# (first element); ER is r-coloured, so it shows r; glides show the vowel they glide from.
MPEG4 = VisemeTable(
    VisemeSet.MPEG4.value,
    VisemeSet.MPEG4.visemes,
    _table(
        {
            "pbm": "P B M",
            "fv": "F V",
            "th": "TH DH",
            "td": "T D",
            "kg": "K G NG",
            "ts": "CH JH SH ZH",
            "sz": "S Z",
            "nl": "N L",
            "r": "R ER",
            "a": "AA AE AH AW AY",
            "e": "EH EY",
            "i": "IH IY Y",
            "q": "AO OY",
            "u": "UH UW OW W",
            None: "HH SIL",
        }
    ),
    "MPEG-4 FBA visemes, CONFUCIUS Table 5",
)

# The ten mouths of Preston Blair's cartoon chart as Papagayo and Moho name them; the rows are
# Papagayo-NG's CMU conversion, so a MOHO .dat export reads as Papagayo's would.
PRESTON_BLAIR = VisemeTable(
    "preston_blair",
    ("AI", "E", "O", "U", "etc", "L", "WQ", "MBP", "FV", "rest"),
    _table(
        {
            "AI": "AA AE AH AY IH",
            "E": "EH ER EY IY",
            "O": "AO AW OW",
            "U": "UH UW",
            "etc": "CH D DH G HH JH K R S SH T TH Y Z ZH",
            "L": "L N NG",
            "WQ": "OY W",
            "MBP": "B M P",
            "FV": "F V",
            "rest": "SIL",
        }
    ),
    "Preston Blair / Papagayo-NG",
)

VISEME_TABLES: dict[str, VisemeTable] = {t.name: t for t in (MINIMAL, MPEG4, PRESTON_BLAIR)}
"""Every viseme set by name (`VisemeSet` values for the ones a project can choose)."""

NEUTRAL_VISEMES = frozenset({"rest"})
"""Visemes that are the neutral face: a key for one would only say "nothing"."""


def viseme_table(name: str | VisemeSet) -> VisemeTable:
    key = name.value if isinstance(name, VisemeSet) else name
    try:
        return VISEME_TABLES[key]
    except KeyError:
        known = ", ".join(VISEME_TABLES)
        raise ValueError(f"unknown viseme set '{key}' (known: {known})") from None


def visemes_of(phonemes: list[str] | tuple[str, ...], table: VisemeTable) -> list[str | None]:
    """The viseme of each phoneme, in order."""
    return [table.viseme_of(p) for p in phonemes]
