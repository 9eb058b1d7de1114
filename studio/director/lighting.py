"""Three-point lighting (key, fill, back) that expresses the lit point's strongest emotion, and
where the three lights stand for a camera and a subject.

Colour and brightness (rules table `color`, `neutral_color`, `brightness`):
- key colour = neutral + I·(colour(e) − neutral), e the strongest emotion, I its intensity;
- key intensity = clamp(key_base + key_gain·s·I), s = +1 for positive valence, −1 negative,
  0 for surprise/neutral: joy brightens the scene, sadness darkens it;
- fill = the neutral colour tinted `fill_tint` towards the key's, at `fill_ratio` × the key;
- back = the neutral colour at `back`.

Placement (`three_point_positions`): the key light between the subject and the camera, turned
35° to the camera's left and raised 35°, at 0.6 × the camera distance (at least 1 m); the fill
on the other side, 50° to the right and 15° up, as far; the back light behind the subject
(opposite the camera), 45° up, at least 1.5 m away.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.director.cinematography import Vec3
from studio.director.emotion import VALENCE_SIGN
from studio.director.rules import Color, DirectorRules
from studio.model.content import LightContent
from studio.model.kinds import Emotion, LightRole

Float = NDArray[np.float64]

KEY_AZIMUTH_DEG, KEY_ELEVATION_DEG = 35.0, 35.0
FILL_AZIMUTH_DEG, FILL_ELEVATION_DEG = -50.0, 15.0
BACK_ELEVATION_DEG = 45.0
KEY_SHARE = 0.6
"""The key light stands at this share of the subject-camera distance from the subject."""


def _mix(a: Color, b: Color, u: float) -> Color:
    r, g, bl = (round(x + (y - x) * u, 4) for x, y in zip(a, b, strict=True))
    return (r, g, bl)


def light_contents(
    rules: DirectorRules, emotion: Emotion | None, intensity: float
) -> tuple[LightContent, LightContent, LightContent]:
    """The key, fill and back lights for a point whose strongest emotion is `emotion`."""
    b = rules.brightness
    level = max(0.0, min(1.0, intensity)) if emotion is not None else 0.0
    sign = VALENCE_SIGN[emotion] if emotion is not None else 0.0
    key_level = round(max(0.0, min(1.0, b["key_base"] + b["key_gain"] * sign * level)), 4)
    neutral = rules.neutral_color
    key_color = _mix(neutral, rules.color_for(emotion), level)
    return (
        LightContent(LightRole.KEY, key_color, key_level),
        LightContent(
            LightRole.FILL,
            _mix(neutral, key_color, b["fill_tint"]),
            round(min(1.0, key_level * b["fill_ratio"]), 4),
        ),
        LightContent(LightRole.BACK, neutral, round(min(1.0, b["back"]), 4)),
    )


def _around(
    subject: Float, heading: Float, azimuth_deg: float, elevation_deg: float, r: float
) -> Vec3:
    a, e = math.radians(azimuth_deg), math.radians(elevation_deg)
    # Turning the subject->camera direction about +Y by a positive angle goes to the camera's
    # left (the subject's right), as seen from behind the camera.
    x = heading[0] * math.cos(a) + heading[2] * math.sin(a)
    z = -heading[0] * math.sin(a) + heading[2] * math.cos(a)
    p = subject + r * np.array([math.cos(e) * x, math.sin(e), math.cos(e) * z])
    return (float(p[0]), float(p[1]), float(p[2]))


def three_point_positions(camera_m: Vec3, subject_m: Vec3) -> dict[LightRole, Vec3]:
    """Where the key, fill and back lights stand for a camera filming a subject (metres)."""
    subject = np.asarray(subject_m, np.float64)
    to_camera = np.asarray(camera_m, np.float64) - subject
    distance = float(np.linalg.norm(to_camera))
    flat = np.array([to_camera[0], 0.0, to_camera[2]])
    length = float(np.linalg.norm(flat))
    heading = flat / length if length > 1e-9 else np.array([0.0, 0.0, 1.0])
    near = max(1.0, KEY_SHARE * distance)
    return {
        LightRole.KEY: _around(subject, heading, KEY_AZIMUTH_DEG, KEY_ELEVATION_DEG, near),
        LightRole.FILL: _around(subject, heading, FILL_AZIMUTH_DEG, FILL_ELEVATION_DEG, near),
        LightRole.BACK: _around(
            subject, heading, 180.0, BACK_ELEVATION_DEG, max(1.5, 0.5 * distance)
        ),
    }


DEFAULT_LIGHTS: dict[LightRole, tuple[Color, float]] = {
    LightRole.KEY: ((1.0, 0.97, 0.92), 0.85),
    LightRole.FILL: ((0.92, 0.95, 1.0), 0.4),
    LightRole.BACK: ((1.0, 1.0, 1.0), 0.45),
}
"""Neutral three-point lighting (colour, intensity) where no light clip of a role plays: the
preview and the exports both light with it."""


@dataclass(frozen=True)
class PlacedLight:
    """A light as the preview and the export draw it: a point light with a place."""

    role: LightRole
    position_m: Vec3
    color: Color
    intensity: float
