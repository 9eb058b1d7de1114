"""The project override a rule edit makes (meta `director_rules`): only what differs from the
defaults, and why the director could not use it (the rules parser's word, and the distance
thresholds' order) before it reaches the project.
"""

from __future__ import annotations

import copy
import itertools
from collections.abc import Mapping
from typing import Any

from studio.director.rules import DirectorRulesError, default_table, merge, parse
from studio.ui.director_rule_rows import (
    CLOSENESS,
    MISSING,
    SHOT_WORDS,
    RulePath,
    RuleRow,
    get_path,
    row_value,
)


def _without(override: Mapping[str, Any], path: RulePath) -> dict[str, Any]:
    out = copy.deepcopy(dict(override))
    parents = [out]
    for key in path[:-1]:
        node = parents[-1].get(key)
        if not isinstance(node, dict):
            return out
        parents.append(node)
    parents[-1].pop(path[-1], None)
    for key, parent in zip(reversed(path[:-1]), reversed(parents[:-1]), strict=True):
        if parent.get(key) == {}:  # an emptied section says nothing: drop it
            del parent[key]
    return out


def _with(override: Mapping[str, Any], path: RulePath, value: Any) -> dict[str, Any]:
    out = copy.deepcopy(dict(override))
    node = out
    for key in path[:-1]:
        if not isinstance(node.get(key), dict):
            node[key] = {}
        node = node[key]
    node[path[-1]] = value
    return out


def edited_override(override: Mapping[str, Any], row: RuleRow, value: Any) -> dict[str, Any]:
    """The project's partial table with `row` set to `value`, keeping only what differs from
    the defaults (an entry that the defaults would give anyway is dropped)."""
    defaults = default_table()
    if row.path[0] == "distance":  # the distance list is one entry: overridden whole
        rows = [
            dict(r) if isinstance(r, Mapping) else r
            for r in merge(defaults, override).get("distance", [])
        ]
        for r in rows:
            if isinstance(r, dict) and r.get("shot") == row.path[1]:
                r["min_intensity"] = value
        if rows == defaults.get("distance"):
            return _without(override, ("distance",))
        return _with(override, ("distance",), rows)
    trial = _without(override, row.path)
    if row_value(merge(defaults, trial), row) == value:
        return trial
    return _with(trial, row.path, value)


def reset_override(override: Mapping[str, Any], row: RuleRow) -> dict[str, Any]:
    """The partial table without the project's own value for `row`."""
    if row.path[0] == "distance":
        default = row_value(default_table(), row)
        if default is None:
            return _without(override, ("distance",))
        return edited_override(override, row, default)
    return _without(override, row.path)


def is_overridden(override: Mapping[str, Any], row: RuleRow) -> bool:
    if row.path[0] == "distance":
        if "distance" not in override:
            return False
        merged = merge(default_table(), override)
        return bool(row_value(merged, row) != row_value(default_table(), row))
    return get_path(override, row.path) is not MISSING


def _distance_order(table: Mapping[str, Any]) -> str:
    """Why the distance thresholds are out of order ("" when a closer shot needs more)."""
    rows = [r for r in table.get("distance", []) if isinstance(r, Mapping)]
    known = sorted(
        (r for r in rows if r.get("shot") in CLOSENESS),
        key=lambda r: -CLOSENESS[str(r.get("shot"))],
    )
    for closer, farther in itertools.pairwise(known):
        a, b = closer.get("min_intensity"), farther.get("min_intensity")
        if isinstance(a, int | float) and isinstance(b, int | float) and not a > b:
            return (
                f"the {SHOT_WORDS[str(farther['shot'])]} would start at {b:g}, not below the "
                f"{SHOT_WORDS[str(closer['shot'])]}'s {a:g}: a closer shot needs a higher intensity"
            )
    return ""


def check_override(override: Mapping[str, Any]) -> str:
    """Why the director could not use the defaults with `override` over them ("" if it can)."""
    table = merge(default_table(), override)
    try:
        parse(table)
    except DirectorRulesError as e:
        return str(e).removeprefix("director rules: ")
    return _distance_order(table)
