"""Tests of the environment director; small builders of projects made with the model API."""

from __future__ import annotations

from studio.core.time import TimeExpr
from studio.model.content import AnimationContent, SpeechContent
from studio.model.kinds import Expression, Interpolation
from studio.model.markup import Markup
from studio.model.project import Character, Clip, ExpressionKey, Project, character_tracks


def cast(*ids: str, title: str = "Test scene") -> Project:
    """A project with characters standing 1.5 m apart along X, facing +Z."""
    project = Project(title=title)
    for i, cid in enumerate(ids):
        character = Character(cid, cid.title(), position=(1.5 * i, 0.0, 0.0))
        project.insert_character(i, character, character_tracks(cid))
    return project


def feel(
    project: Project,
    character_id: str,
    expression: Expression,
    keys: list[tuple[float, float]],
    how: Interpolation = Interpolation.STEP,
) -> None:
    """Adds expression keys (time s, weight) to a character's face."""
    track = project.track(f"{character_id}/expression")
    track.keys += [ExpressionKey(TimeExpr.at(t), expression, w, how) for t, w in keys]


def say(project: Project, character_id: str, clip_id: str, start_s: float, text: str) -> None:
    clip = Clip(clip_id, TimeExpr.at(start_s), SpeechContent(Markup.plain(text)))
    project.track(f"{character_id}/speech").clips.append(clip)


def act(
    project: Project,
    character_id: str,
    clip_id: str,
    start_s: float,
    animation: str,
    channel: str = "whole_body",
    loops: int = 1,
    turn_deg: float = 0.0,
) -> None:
    """Adds a library animation as a body clip (its natural length) on one of the character's
    body tracks."""
    from studio.engine.library import builtin_library

    motion = builtin_library().get(animation)
    assert motion is not None, animation
    content = AnimationContent(animation, turn_deg=turn_deg)
    clip = Clip(clip_id, TimeExpr.at(start_s), content, motion.duration_s, loops)
    project.track(f"{character_id}/{channel}").clips.append(clip)
