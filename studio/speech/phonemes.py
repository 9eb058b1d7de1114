"""eSpeak NG's phoneme mnemonics (the names its PHONEME events carry) mapped onto ARPAbet.

The table covers every phoneme of the tables eSpeak NG 1.51's English voices use: `base1`,
`consonants`, `en` and the dialect tables `en-n`, `en-rp`, `en-sc`, `en-us`, `en-us-nyc`, `en-wi`,
`en-wm` (read from the compiled `espeak-ng-data/phontab`), and so everything those voices emit
for English text (tests/speech/test_phonemes.py synthesises a long varied text in every installed
English voice and fails on a name missing here). One eSpeak phoneme may stand for two ARPAbet
ones (`aI@` in "fire" is `AY ER`, as the CMU dictionary spells it); the synthesis splits its
time evenly between them. Stress (`'`, `,`, `%`, `=`) and virtual phonemes map to nothing;
pauses map to `SIL`.
"""

from __future__ import annotations

from studio.model.speech_timing import ARPABET, SILENCE

_VOWELS: dict[str, tuple[str, ...]] = {
    # schwas and reduced vowels
    "@": ("AH",), "@-": ("AH",), "@2": ("AH",), "@5": ("AH",), "@#": ("AH",),
    "a#": ("AH",), "a#2": ("AH",), "V": ("AH",),
    "@L": ("AH", "L"),  # syllabic l, "little": L IH T AH L
    "3": ("ER",), "3:": ("ER",), "VR": ("ER",), "IR": ("ER",),  # Scottish "word", "bird"
    # front vowels
    "a": ("AE",), "a2": ("AE",), "aa": ("AE",), "a/": ("AE",),  # "bath" as America says it
    "E": ("EH",), "E#": ("EH",), "E2": ("EH",), "e#": ("EH",), "e": ("EH",),
    "e:": ("EY",), "eI": ("EY",),
    "I": ("IH",), "I#": ("IH",), "I2": ("IH",), "I2#": ("IH",),
    "i": ("IY",), "i:": ("IY",),
    # back vowels
    "A:": ("AA",), "A#": ("AA",), "A~": ("AA",), "0": ("AA",), "0#": ("AA",), "02": ("AA",),
    "O": ("AO",), "O:": ("AO",), "O2": ("AO",), "O~": ("AO",),
    "o": ("OW",), "o:": ("OW",), "oU": ("OW",), "oU#": ("OW",),
    "U": ("UH",), "u": ("UW",), "u:": ("UW",),
    # diphthongs, and the r-coloured vowels of non-rhotic voices, as the CMU dictionary has them
    "aI": ("AY",), "aI2": ("AY",), "aU": ("AW",), "OI": ("OY",),
    "aI@": ("AY", "ER"), "aI3": ("AY", "ER"), "aU@": ("AW", "ER"),
    "A@": ("AA", "R"), "O@": ("AO", "R"), "o@": ("AO", "R"), "e@": ("EH", "R"),
    "i@": ("IH", "R"), "i@3": ("IH", "R"), "U@": ("UH", "R"),
    # syllabic consonants of base1
    "m-": ("AH", "M"), "n-": ("AH", "N"), "N-": ("AH", "NG"), "l-": ("AH", "L"),
    "r-": ("R",),  # the linking r of "far away" in the English tables
}  # fmt: skip

_CONSONANTS: dict[str, tuple[str, ...]] = {
    "p": ("P",), "p-": ("P",), "ph": ("P",), "b": ("B",),
    "t": ("T",), "t-": ("T",), "t#": ("T",), "t2": ("T",), "?": ("T",),  # flap, glottal stop
    "d": ("D",), "d#": ("D",),
    "t[": ("TH",), "d[": ("DH",),  # the dental stops Caribbean English has for "th"
    "k": ("K",), "k-": ("K",), "kh": ("K",), "k#": ("K",), "c": ("K",), "c2": ("K",),
    "q": ("K",), "x": ("K",),  # "loch", "Bach": K in the CMU dictionary
    "g": ("G",), "Q": ("G",), "Q^": ("G",), "Q\"": ("G",),
    "tS": ("CH",), "tS;": ("CH",), "dZ": ("JH",), "dZ;": ("JH",), "J": ("JH",),
    "ts": ("T", "S"), "dz": ("D", "Z"),
    "f": ("F",), "v": ("V",), "v#": ("V",), "B": ("V",),
    "T": ("TH",), "D": ("DH",),
    "s": ("S",), "s2": ("S",), "s.": ("S",), "s;": ("S",),
    "z": ("Z",), "z#": ("Z",), "z/2": ("Z",), "z.": ("Z",), "z;": ("Z",),
    "S": ("SH",), "S;": ("SH",), "Z": ("ZH",), "Z;": ("ZH",),
    "h": ("HH",), "C": ("HH",), "X": ("HH",), "#X1": ("HH",),
    "m": ("M",), "n": ("N",), "n.": ("N",), "n^": ("N",), "N": ("NG",),
    "l": ("L",), "l/": ("L",), "l/2": ("L",), "l/3": ("L",), "l^": ("L",), "l.": ("L",),
    "l#": ("L",), "L": ("L",), "L/": ("L",),
    "r": ("R",), "r/": ("R",), "r.": ("R",), "r\"": ("R",), "R": ("R",), "R2": ("R",),
    "R3": ("R",), "**": ("R",),
    "j": ("Y",), "J^": ("Y",), "w": ("W",), "w#": ("W",),
    ";": ("Y",),  # the glide eSpeak puts between "the" and a vowel: "the apple"
}  # fmt: skip

PAUSES = frozenset({"_", "_:", "_!", "_|", "_::", "_^_", "_X1", "_;_", "||"})
"""eSpeak's pauses (`_^_` is a language switch, silent)."""

_SILENT = frozenset({"%", "%%", ",", ",,", "'", "''", "=", "'!", ":", "-", "*", "1"})
_SILENT_VIRTUAL = frozenset({"#@", "#a", "#e", "#i", "#o", "#u"})

ESPEAK_TO_ARPABET: dict[str, tuple[str, ...]] = {
    **_VOWELS,
    **_CONSONANTS,
    **dict.fromkeys(PAUSES, (SILENCE,)),
    **dict.fromkeys(_SILENT | _SILENT_VIRTUAL, ()),
}
"""Every English eSpeak NG phoneme mnemonic: its ARPAbet phonemes (SIL for a pause, () for none)."""

_STRESS_MARKS = "',%="


def to_arpabet(mnemonic: str) -> tuple[str, ...] | None:
    """The ARPAbet phonemes for an eSpeak mnemonic, stress and length marks aside; None if unknown."""
    found = ESPEAK_TO_ARPABET.get(mnemonic)
    if found is not None:
        return found
    bare = mnemonic.strip(_STRESS_MARKS)
    if not bare:
        return ()
    found = ESPEAK_TO_ARPABET.get(bare)
    if found is None and bare.endswith(":"):
        found = ESPEAK_TO_ARPABET.get(bare.rstrip(":"))
    return found


def is_pause(mnemonic: str) -> bool:
    return to_arpabet(mnemonic) == (SILENCE,)


def _check_table() -> None:
    allowed = {*ARPABET, SILENCE}
    bad = {k: v for k, v in ESPEAK_TO_ARPABET.items() if not set(v) <= allowed}
    if bad:
        raise AssertionError(f"phoneme table maps onto non-ARPAbet symbols: {bad}")


_check_table()
