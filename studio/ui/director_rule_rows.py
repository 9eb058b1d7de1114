"""The director's rules table (studio/data/director_rules.json) as rows a person edits: where
each value is, how it reads, how it is typed. No Qt here: studio/ui/director_rules.py shows the
rows, studio/ui/director_rule_edits.py makes the project override an edit calls for.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from typing import Any

from studio.director.rules import default_table
from studio.model.kinds import CameraAngle, Emotion, ShotDistance, Valence

RulePath = tuple[str, ...]


class RuleKind(Enum):
    CHOICE = "choice"
    """One of `RuleRow.choices` (a camera angle)."""
    NUMBER = "number"
    COLOR = "color"
    """[r, g, b], each 0-1; typed as "r, g, b" or "#rrggbb"."""
    MODES = "modes"
    """A list of music modes ("major", "minor"); empty: any."""


@dataclass(frozen=True)
class RuleRow:
    """One editable entry of the table: where it is (`path`), how it reads and is typed."""

    path: RulePath
    """Keys into the table; a distance row is ("distance", shot)."""
    label: str
    kind: RuleKind
    tip: str
    choices: tuple[str, ...] = ()
    low: float = 0.0
    high: float = 1.0
    step: float = 0.05

    @property
    def name(self) -> str:
        """How messages and undo labels name the rule: "angle.fear", "timing.min_shot_s"."""
        return ".".join(self.path)


@dataclass(frozen=True)
class RuleGroup:
    title: str
    tip: str
    rows: tuple[RuleRow, ...]


ANGLES = tuple(a.value for a in CameraAngle)
MODE_CHOICES = ("major", "minor", "major, minor", "any")
SHOT_WORDS = {
    ShotDistance.EXTREME_CLOSE_UP.value: "extreme close-up",
    ShotDistance.CLOSE_UP.value: "close-up",
    ShotDistance.MEDIUM.value: "medium shot",
    ShotDistance.LONG.value: "long shot",
}
CLOSENESS = {s.value: i for i, s in enumerate(ShotDistance)}
"""Long 0 … extreme close-up 3: a closer shot needs a higher intensity."""

# (label, tip, low, high, step) of the numbers; any other number in the defaults gets a plain row.
NUMBERS: dict[RulePath, tuple[str, str, float, float, float]] = {
    ("emotion_threshold",): (
        "emotion threshold",
        "Below it a point of interest is neutral",
        0,
        1,
        0.05,
    ),
    ("mood", "time_constant_s"): (
        "mood time constant (s)",
        "How slowly the mood (running average of valence) follows the emotions",
        0,
        120,
        0.5,
    ),
    ("mood", "valence_threshold"): (
        "mood valence threshold",
        "A mood above it is positive, below minus it negative, else neutral",
        0,
        1,
        0.05,
    ),
    ("timing", "sample_hz"): (
        "samples per second",
        "How often the director looks at the priorities",
        1,
        100,
        1,
    ),
    ("timing", "settle_s"): (
        "settle (s)",
        "What opens a span is decided this far into it",
        0,
        10,
        0.1,
    ),
    ("timing", "min_shot_s"): ("shortest shot (s)", "A shot lasts at least this long", 0, 60, 0.5),
    ("timing", "switch_margin"): (
        "switch margin",
        "A challenger takes the focus when its priority beats the focus by this much",
        0,
        1,
        0.05,
    ),
    ("timing", "light_min_cue_s"): (
        "shortest light cue (s)",
        "At most one light cue this often",
        0,
        60,
        0.5,
    ),
    ("timing", "light_step"): (
        "light step",
        "A new light cue when the filmed emotion's intensity moves this much",
        0,
        1,
        0.05,
    ),
    ("timing", "music_min_segment_s"): (
        "shortest music (s)",
        "The music changes at most this often",
        0,
        120,
        1,
    ),
    ("timing", "music_fade_s"): (
        "music fade (s)",
        "Each piece fades in and out over this time",
        0,
        30,
        0.5,
    ),
    ("timing", "dialogue_gap_s"): (
        "dialogue gap (s)",
        "Lines at most this far apart make one stretch of speech",
        0,
        30,
        0.5,
    ),
    ("priority", "scenery"): (
        "scenery",
        "The scenery's constant priority (the lowest base)",
        0,
        10,
        0.05,
    ),
    ("priority", "character"): ("character", "Every character's base priority", 0, 10, 0.05),
    ("priority", "speaking"): ("speaking", "Added while the character speaks", 0, 10, 0.05),
    ("priority", "emotion"): (
        "emotion",
        "Times the character's strongest emotion's intensity, added",
        0,
        10,
        0.05,
    ),
    ("priority", "dialogue_bonus"): (
        "dialogue bonus",
        "A dialogue's priority over its highest participant's",
        0,
        10,
        0.05,
    ),
    ("brightness", "key_base"): (
        "key light base",
        "The key light's intensity when nothing is felt",
        0,
        1,
        0.05,
    ),
    ("brightness", "key_gain"): (
        "key light gain",
        "Times the intensity: brighter for pleasant, darker for unpleasant emotions",
        0,
        1,
        0.05,
    ),
    ("brightness", "fill_ratio"): (
        "fill ratio",
        "The fill light's intensity, as a share of the key's",
        0,
        1,
        0.05,
    ),
    ("brightness", "back"): ("back light", "The back light's intensity", 0, 1, 0.05),
    ("brightness", "fill_tint"): (
        "fill tint",
        "How far the fill light's colour goes towards the key's",
        0,
        1,
        0.05,
    ),
}


def _number_row(path: RulePath) -> RuleRow:
    label, tip, low, high, step = NUMBERS.get(path, (path[-1], path[-1], 0, 1000, 0.1))
    return RuleRow(path, label, RuleKind.NUMBER, tip, (), low, high, step)


def _numbers(defaults: Mapping[str, Any], section: str) -> tuple[RuleRow, ...]:
    return tuple(_number_row((section, k)) for k in defaults.get(section, {}))


def rule_groups(table: Mapping[str, Any]) -> list[RuleGroup]:
    """The rows of `table` (the effective one: its distance rows are the ones it lists), the four
    mappings first, then the numbers."""
    defaults = default_table()
    emotions = [e.value for e in Emotion]
    angle_tip = "low: the point looks powerful; high: small and isolated; eye: neutral"
    angles = (
        *(
            RuleRow(
                ("angle", e), e, RuleKind.CHOICE, f"The camera angle for {e}: {angle_tip}", ANGLES
            )
            for e in emotions
        ),
        RuleRow(
            ("default_angle",),
            "any other emotion, and neutral",
            RuleKind.CHOICE,
            f"The angle of the emotions the rows above leave out: {angle_tip}",
            ANGLES,
        ),
    )
    shots = [str(r.get("shot")) for r in table.get("distance", []) if isinstance(r, Mapping)]
    distances = tuple(
        RuleRow(
            ("distance", s),
            f"{SHOT_WORDS.get(s, s)} from",
            RuleKind.NUMBER,
            f"The strongest emotion's intensity (0-1) from which the {SHOT_WORDS.get(s, s)} is "
            "chosen; a closer shot needs a higher intensity",
        )
        for s in shots
    )
    colours = (
        *(
            RuleRow(("color", e), e, RuleKind.COLOR, f"The key light's colour at full {e}")
            for e in emotions
        ),
        RuleRow(
            ("neutral_color",), "neutral", RuleKind.COLOR, "The light's colour when nothing is felt"
        ),
    )
    music: tuple[RuleRow, ...] = ()
    for v in Valence:
        music += (
            RuleRow(
                ("music", v.value, "tempo_bpm"),
                f"{v.value}: tempo (bpm)",
                RuleKind.NUMBER,
                f"The tempo of {v.value} music: of the pieces of that mood, the director picks"
                " those within 10% of it (or the nearest); each plays at its own tempo",
                (),
                1,
                400,
                1,
            ),
            RuleRow(
                ("music", v.value, "modes"),
                f"{v.value}: modes",
                RuleKind.MODES,
                f"The preferred modes of {v.value} music (major, minor; any: no preference)",
                MODE_CHOICES,
            ),
        )
    numbers = (
        _number_row(("emotion_threshold",)),
        _number_row(("mood", "time_constant_s")),
        _number_row(("mood", "valence_threshold")),
        *_numbers(defaults, "timing"),
    )
    return [
        RuleGroup("Emotion → camera angle", "The strongest emotion's camera angle", angles),
        RuleGroup(
            "Intensity → distance", "The strongest emotion's intensity → how close", distances
        ),
        RuleGroup(
            "Emotion → light colour and brightness",
            "The key light's colour per emotion, and the three lights' levels",
            colours + _numbers(defaults, "brightness"),
        ),
        RuleGroup("Valence → music", "The filmed point's mood valence → the music", music),
        RuleGroup("Thresholds and time constants", "When emotions count, and the pacing", numbers),
        RuleGroup(
            "Priorities",
            "What makes a point of interest win the camera",
            _numbers(defaults, "priority"),
        ),
    ]


MISSING = object()
"""What `get_path` gives for a path the table lacks."""


def get_path(table: Mapping[str, Any], path: RulePath) -> Any:
    node: Any = table
    for key in path:
        if not isinstance(node, Mapping) or key not in node:
            return MISSING
        node = node[key]
    return node


def row_value(table: Mapping[str, Any], row: RuleRow) -> Any:
    """The row's value in `table` (None when the table lacks it)."""
    if row.path[0] == "distance":
        for r in table.get("distance", []):
            if isinstance(r, Mapping) and r.get("shot") == row.path[1]:
                return r.get("min_intensity")
        return None
    value = get_path(table, row.path)
    if value is MISSING and row.path[0] == "angle":
        value = table.get("default_angle")  # an emotion the angle table leaves out
    return None if value is MISSING else value


def _number_text(x: Any) -> str:
    if isinstance(x, int | float) and not isinstance(x, bool):
        return f"{x:g}"
    return json.dumps(x)


def value_text(row: RuleRow, value: Any) -> str:
    """How the value column shows (and a person types) the value."""
    if value is None:
        return ""
    if row.kind is RuleKind.COLOR and isinstance(value, list | tuple):
        return ", ".join(_number_text(c) for c in value)
    if row.kind is RuleKind.MODES and isinstance(value, list | tuple):
        return ", ".join(str(m) for m in value) if value else "any"
    if row.kind is RuleKind.NUMBER:
        return _number_text(value)
    return str(value)


_SEPARATORS = re.compile(r"[\s,;\[\]()]+")


def parse_text(row: RuleRow, text: str) -> Any:
    """The table value a typed text stands for. Text that is no value of the row's kind is
    returned as it is, so that the rules parser refuses it with its own message."""
    t = text.strip()
    if row.kind is RuleKind.NUMBER:
        try:
            return float(t)
        except ValueError:
            return t
    if row.kind is RuleKind.COLOR:
        if re.fullmatch(r"#[0-9a-fA-F]{6}", t):
            return [round(int(t[i : i + 2], 16) / 255, 3) for i in (1, 3, 5)]
        parts = [p for p in _SEPARATORS.split(t) if p]
        try:
            return [float(p) for p in parts] if len(parts) == 3 else t
        except ValueError:
            return t
    if row.kind is RuleKind.MODES:
        modes = [p for p in _SEPARATORS.split(t) if p]
        return [] if modes in ([], ["any"]) else modes
    return t.lower()
