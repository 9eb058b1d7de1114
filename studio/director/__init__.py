"""The environment director: points of interest, emotions, camera, lights, music."""

from studio.director.director import DirectorPlan, Shot, direct, plan
from studio.director.emotion import EmotionTimeline, TimedEmotion
from studio.director.rules import DirectorRules, rules_for
from studio.model.kinds import Emotion

__all__ = [
    "DirectorPlan",
    "DirectorRules",
    "Emotion",
    "EmotionTimeline",
    "Shot",
    "TimedEmotion",
    "direct",
    "plan",
    "rules_for",
]
