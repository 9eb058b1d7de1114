"""The director's shots placed in their scene and their time, so that no shot is empty: each is
framed where its target is while it plays (studio/director/cinematography.py), a shot whose
target turns far (`timing.reframe_turn_deg`) is cut where it has turned and framed anew, and a
shot from which the target's head would leave the picture (a close-up of someone sitting down)
is widened until it stays in. Each change is said in the shot's rule.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from studio.director.cinematography import TimedShot, in_view, place_in_time, shot_target
from studio.director.occlusion import Surroundings
from studio.director.rules import DirectorRules
from studio.model.kinds import ShotDistance
from studio.model.project import Character, Project
from studio.model.schedule import Schedule

if TYPE_CHECKING:
    from studio.director.director import Shot

Float = NDArray[np.float64]
CHECK_STEP_S = 0.25
"""The head is checked in the picture this often over a shot (the tests check the same)."""
HEAD_FILL = 0.95
"""The head's centre stays within this share of the half field of view (not on the edge)."""
WALKER_M = 1.0
"""A target that walks this far during a shot is filmed in a medium shot at the closest."""
CLOSE = (ShotDistance.EXTREME_CLOSE_UP, ShotDistance.CLOSE_UP)
WIDER = {
    ShotDistance.EXTREME_CLOSE_UP: ShotDistance.CLOSE_UP,
    ShotDistance.CLOSE_UP: ShotDistance.MEDIUM,
    ShotDistance.MEDIUM: ShotDistance.LONG,
}
WORDS = {
    ShotDistance.LONG: "long shot",
    ShotDistance.MEDIUM: "medium shot",
    ShotDistance.CLOSE_UP: "close-up",
    ShotDistance.EXTREME_CLOSE_UP: "extreme close-up",
}


def check_times(start_s: float, end_s: float) -> Float:
    """The times a shot's picture is checked at: every `CHECK_STEP_S`, and its last moment."""
    times = np.arange(start_s, end_s, CHECK_STEP_S)
    return np.append(times, max(start_s, end_s - 1e-3))


def turn_pieces(
    shot: Shot, around: Surroundings, character: Character, rules: DirectorRules
) -> list[Shot]:
    """The shot cut where its target has turned more than `reframe_turn_deg` since the piece
    began (no piece shorter than `min_cut_s`), each later piece's rule saying so."""
    limit = rules.timing.get("reframe_turn_deg", 0.0)
    min_cut = rules.timing.get("min_cut_s", rules.timing["min_shot_s"])
    if limit <= 0.0 or character.id not in around.tracks.actors:
        return [shot]
    times = check_times(shot.start_s, shot.end_s)
    heading = around.tracks.heading(character.id, times)
    pieces, start, ref = [], shot.start_s, float(heading[0])
    for t, h in zip(times.tolist(), heading.tolist(), strict=True):
        turned = h - ref
        if abs(turned) > limit and t - start >= min_cut and shot.end_s - t >= min_cut:
            pieces.append((start, t, turned))
            start, ref = t, h
    pieces.append((start, shot.end_s, 0.0))
    out, why = [], ""
    name = character.name or character.id
    for a, b, turned in pieces:
        out.append(replace(shot, start_s=a, end_s=b, rule=shot.rule + why))
        why = f"; reframed: {name} turned {abs(turned):.0f}°"
    return out


def fitted(
    shot: Shot,
    around: Surroundings,
    character: Character,
    placed: dict[tuple[object, ...], tuple[ShotDistance, TimedShot]] | None = None,
) -> Shot:
    """The shot at the closest distance (from its own, wider) from which the target's head
    stays in the picture all through it, placed off what would hide the target; its rule
    says what changed. `placed` keeps the placements of figures that stand still (in a scene
    where nobody walks, every shot of a kind is placed alike)."""
    span = (shot.start_s, shot.end_s)
    acting = character.id in around.tracks.actors
    key = (character.id, shot.shot, shot.angle)
    walked_m = 0.0
    if acting:
        chosen, timed, walked_m = _widest_needed(shot, around, character)
    elif placed is not None and not around.moving and key in placed:
        chosen, timed = placed[key]
    else:
        # Standing where it was placed, the figure's head is in every framing of it.
        chosen, timed = shot.shot, place_in_time(character, shot.shot, shot.angle, around, span)
        if placed is not None:
            placed[key] = (chosen, timed)
    rule = shot.rule
    if chosen is not shot.shot:
        name = character.name or character.id
        was = WORDS[shot.shot]
        why = (
            f"{name} walks {walked_m:.1f} m, too far for {'an' if was[0] == 'e' else 'a'} {was}"
            if walked_m > WALKER_M
            else f"{name}'s head would leave the {was}"
        )
        rule += f"; widened to a {WORDS[chosen]}: {why}"
    note = timed.placed.move.note
    return replace(shot, shot=chosen, rule=f"{rule}; {note}" if note else rule)


def _widest_needed(
    shot: Shot, around: Surroundings, character: Character
) -> tuple[ShotDistance, TimedShot, float]:
    """The closest distance from the shot's own (a medium shot at the closest for a target
    that walks: the distance walked is the third value), or else the one showing the head
    longest, from which the acting target's head is in the picture at every checked time."""
    times = check_times(shot.start_s, shot.end_s)
    heads = around.tracks.head(character.id, times)
    travel = around.tracks.travel(character, times)
    distance: ShotDistance | None = shot.shot
    walked_m = float(np.linalg.norm(np.diff(travel, axis=0), axis=1).sum())
    if walked_m > WALKER_M and distance in CLOSE:
        # A close shot that follows a walker films the back of a head or a wall: a medium
        # shot holds the figure and where it goes.
        distance = ShotDistance.MEDIUM
    best, best_seen = None, -1
    while distance is not None:
        timed = place_in_time(character, distance, shot.angle, around, (shot.start_s, shot.end_s))
        seen = int(in_view(timed.placed.camera, travel, heads, HEAD_FILL).sum())
        if seen > best_seen:
            best, best_seen = (distance, timed), seen
        if seen == len(times):
            break
        distance = WIDER.get(distance)
    assert best is not None
    return (*best, walked_m)


def placed_shots(
    project: Project, schedule: Schedule, shots: list[Shot], rules: DirectorRules
) -> list[Shot]:
    """The director's shots, cut where their targets turn and each fitted to its target's
    whereabouts (pinned shots stay as they are)."""
    around = Surroundings(project, schedule)
    placed: dict[tuple[object, ...], tuple[ShotDistance, TimedShot]] = {}
    out: list[Shot] = []
    for shot in shots:
        if shot.pinned:
            out.append(shot)
            continue
        character = shot_target(project, shot.target)
        for piece in turn_pieces(shot, around, character, rules):
            out.append(fitted(piece, around, character, placed))
    return out
