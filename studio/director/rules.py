"""The director's rules table: every mapping from emotion to camera, light and music, and the
numbers of its hysteresis and priorities, in one data file (studio/data/director_rules.json).

A project overrides any part of the table with data, never code: the JSON text of its meta
entry `director_rules` (a partial table, merged key by key over the defaults), and a caller may
pass one more partial table as a dict. docs/director.md lists every entry.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any, TypeVar

from studio.core.errors import UsageError
from studio.model.kinds import CameraAngle, ShotDistance, Valence
from studio.model.project import Project

META_KEY = "director_rules"
"""The Project.meta entry whose JSON text overrides part of the rules table."""

Color = tuple[float, float, float]
E = TypeVar("E", CameraAngle, ShotDistance, Valence)


class DirectorRulesError(UsageError):
    """A rules table (or a project's override of it) that the director cannot use."""


@dataclass(frozen=True)
class MusicRule:
    tempo_bpm: float
    modes: tuple[str, ...]


@dataclass(frozen=True)
class DirectorRules:
    """The parsed table; see studio/data/director_rules.json for the values and their meaning."""

    emotion_threshold: float
    angle: Mapping[str, CameraAngle]
    default_angle: CameraAngle
    distance: tuple[tuple[float, ShotDistance], ...]
    """(min_intensity, shot), closest shot first."""
    color: Mapping[str, Color]
    neutral_color: Color
    brightness: Mapping[str, float]
    music: Mapping[Valence, MusicRule]
    mood_time_constant_s: float
    mood_valence_threshold: float
    timing: Mapping[str, float]
    priority: Mapping[str, float]

    def angle_for(self, emotion: str | None) -> CameraAngle:
        if emotion is None:
            return self.default_angle
        return self.angle.get(emotion, self.default_angle)

    def distance_for(self, intensity: float) -> ShotDistance:
        """The first (closest) shot whose threshold the intensity reaches."""
        for low, shot in self.distance:
            if intensity >= low:
                return shot
        return self.distance[-1][1]

    def color_for(self, emotion: str | None) -> Color:
        if emotion is None:
            return self.neutral_color
        return self.color.get(emotion, self.neutral_color)


def merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """`override` over `base`, key by key; nested objects merge, anything else replaces."""
    out = dict(base)
    for key, value in override.items():
        old = out.get(key)
        if isinstance(old, Mapping) and isinstance(value, Mapping):
            out[key] = merge(old, value)
        else:
            out[key] = value
    return out


@lru_cache(maxsize=1)
def default_table_text() -> str:
    return resources.files("studio.data").joinpath("director_rules.json").read_text("utf-8")


def default_table() -> dict[str, Any]:
    table: dict[str, Any] = json.loads(default_table_text())
    return table


def _color(value: Any, what: str) -> Color:
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise DirectorRulesError(f"director rules: {what} must be [r, g, b], not {value!r}")
    r, g, b = (_number(v, what, 0.0, 1.0) for v in value)
    return (r, g, b)


def _number(value: Any, what: str, low: float = 0.0, high: float = float("inf")) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not low <= value <= high:
        raise DirectorRulesError(
            f"director rules: {what} must be a number in [{low}, {high}], not {value!r}"
        )
    return float(value)


def _enum(kind: type[E], value: Any, what: str) -> E:
    try:
        return kind(value)
    except ValueError:
        allowed = ", ".join(m.value for m in kind)
        raise DirectorRulesError(
            f"director rules: {what} {value!r} is not one of {allowed}"
        ) from None


def _distance(rows: Any) -> tuple[tuple[float, ShotDistance], ...]:
    if not isinstance(rows, list) or not rows:
        raise DirectorRulesError("director rules: 'distance' must be a non-empty list")
    parsed = [
        (
            _number(r.get("min_intensity"), "distance min_intensity", 0.0, 1.0),
            _enum(ShotDistance, r.get("shot"), "distance shot"),
        )
        for r in rows
        if isinstance(r, Mapping)
    ]
    if len(parsed) != len(rows):
        raise DirectorRulesError("director rules: each 'distance' row is an object")
    return tuple(sorted(parsed, key=lambda r: -r[0]))


def _numbers(table: Mapping[str, Any], key: str) -> dict[str, float]:
    section = table.get(key)
    if not isinstance(section, Mapping):
        raise DirectorRulesError(f"director rules: {key!r} must be an object")
    return {k: _number(v, f"{key}.{k}") for k, v in section.items()}


POSITIVE_TIMING = ("sample_hz",)
"""Timing entries that divide: zero would leave the director nothing to sample."""


def _timing(table: Mapping[str, Any]) -> dict[str, float]:
    timing = _numbers(table, "timing")
    for key in POSITIVE_TIMING:
        if key in timing and timing[key] <= 0:
            raise DirectorRulesError(f"director rules: timing.{key} must be above 0, not 0")
    return timing


def _music(section: Any) -> dict[Valence, MusicRule]:
    if not isinstance(section, Mapping):
        raise DirectorRulesError("director rules: 'music' must be an object")
    out = {}
    for name, rule in section.items():
        valence = _enum(Valence, name, "music valence")
        if not isinstance(rule, Mapping):
            raise DirectorRulesError(f"director rules: music.{name} must be an object")
        tempo = _number(rule.get("tempo_bpm"), f"music.{name}.tempo_bpm", 1.0, 400.0)
        modes = rule.get("modes", [])
        if not isinstance(modes, list) or not all(isinstance(m, str) for m in modes):
            raise DirectorRulesError(
                f"director rules: music.{name}.modes must be a list of names, not {modes!r}"
            )
        out[valence] = MusicRule(tempo, tuple(modes))
    return out


def parse(table: Mapping[str, Any]) -> DirectorRules:
    """Check and convert a whole table; DirectorRulesError says what is wrong."""
    try:
        mood = table["mood"]
        return DirectorRules(
            emotion_threshold=_number(table["emotion_threshold"], "emotion_threshold", 0, 1),
            angle={k: _enum(CameraAngle, v, f"angle.{k}") for k, v in table["angle"].items()},
            default_angle=_enum(CameraAngle, table["default_angle"], "default_angle"),
            distance=_distance(table["distance"]),
            color={k: _color(v, f"color.{k}") for k, v in table["color"].items()},
            neutral_color=_color(table["neutral_color"], "neutral_color"),
            brightness=_numbers(table, "brightness"),
            music=_music(table["music"]),
            mood_time_constant_s=_number(mood["time_constant_s"], "mood.time_constant_s"),
            mood_valence_threshold=_number(mood["valence_threshold"], "mood.valence_threshold"),
            timing=_timing(table),
            priority=_numbers(table, "priority"),
        )
    except (KeyError, AttributeError, TypeError) as e:
        raise DirectorRulesError(f"director rules: missing or malformed entry {e}") from None


def project_override(project: Project) -> dict[str, Any]:
    """The partial table in the project's meta entry `director_rules` ({} when none)."""
    text = project.meta.get(META_KEY, "").strip()
    if not text:
        return {}
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        raise DirectorRulesError(
            f"meta '{META_KEY}' is not JSON: {e.msg} (line {e.lineno}, column {e.colno})"
        ) from None
    if not isinstance(value, dict):
        raise DirectorRulesError(f"meta '{META_KEY}' must be a JSON object")
    return value


def rules_for(project: Project, override: Mapping[str, Any] | None = None) -> DirectorRules:
    """The defaults, then the project's override, then `override`."""
    table = merge(default_table(), project_override(project))
    return parse(merge(table, override or {}))


def default_rules() -> DirectorRules:
    return parse(default_table())
