"""Words for the undo history: what a clip is ("wave", "“Hello John!”") and where it sits
("Mary's right arm"), from what a command holds, so that History reads "Add wave to Mary's
right arm" rather than "Add clip c4".

A command's label has no project to look names up in, so a character is named from its id
(ids are made from names: `mary` -> "Mary", `mary_ann` -> "Mary Ann").
"""

from __future__ import annotations

from studio.model.content import AnimationContent, SpeechContent
from studio.model.project import Clip, EmotionKey, ExpressionKey, Key

QUOTE_CHARS = 32
"""A line of speech is quoted up to this many characters."""

PART_WORDS = {
    "whole_body": "",
    "lower_body": "legs",
    "upper_body": "upper body",
    "left_arm": "left arm",
    "right_arm": "right arm",
    "head": "head",
    "speech": "speech",
    "viseme": "mouth",
    "expression": "face",
    "emotion": "feelings",
    "gesture": "hands",
}
SCENE_WORDS = {"camera": "the camera", "light": "the lights", "music": "the music"}


def person(character_id: str) -> str:
    """A character's name as its id spells it: `mary` -> "Mary", `actor_2` -> "Actor 2"."""
    return " ".join(w[:1].upper() + w[1:] for w in character_id.replace("_", " ").split())


def place(track_id: str) -> str:
    """Where a track is, in words: "Mary's right arm", "Mary" (her whole body), "the camera"."""
    if "/" not in track_id:
        return SCENE_WORDS.get(track_id, f"the {track_id}")
    who, part = track_id.split("/", 1)
    word = PART_WORDS.get(part, part.replace("_", " "))
    return f"{person(who)}'s {word}" if word else person(who)


def quoted(text: str) -> str:
    text = " ".join(text.split())
    short = text if len(text) <= QUOTE_CHARS else text[: QUOTE_CHARS - 1].rstrip() + "…"
    return f"“{short}”"


def clip_words(clip: Clip) -> str:
    """What a clip is: its animation, its quoted line, its shot, light or piece."""
    content = clip.content
    if isinstance(content, SpeechContent):
        return quoted(content.name) if content.name.strip() else "an empty line"
    if isinstance(content, AnimationContent):
        return content.animation.replace("_", " ")
    return content.name


def key_words(key: Key) -> str:
    """What a key sets: "joy 0.7", "viseme AA", "feeling sad 0.5"."""
    if isinstance(key, EmotionKey):
        return f"feeling {key.emotion.value} {key.intensity:g}"
    if isinstance(key, ExpressionKey):
        return f"{key.expression.value} {key.weight:g}"
    return f"viseme {key.viseme}"


def seconds(delta_s: float) -> str:
    """A signed shift: "+0.50 s", "-1.00 s"."""
    return f"{delta_s:+.2f} s"
