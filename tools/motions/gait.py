"""Periodic gaits as functions of the phase: leg cycles, counter-swinging arms, and the root that
holds each stance foot still with ballistic flights between.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from studio.engine.motion import Motion

from .curves import hermite, key_times, pchip
from .rig import CHECK_RATE_HZ, GRAVITY, SK, Float
from .solve import fk, relative_positions
from .spec import Spec


def leg_cycle(p: Float, g: dict[str, Any]) -> tuple[Float, Float, Float]:
    """Hip, knee, ankle x (degrees) of one leg at gait phases p in [0, 1): stance first."""
    sf, h0, h1 = g["stance"], g["hip"][0], g["hip"][1]
    k0, kb = g["knee_stance"]
    hip, knee, ankle = np.zeros_like(p), np.zeros_like(p), np.zeros_like(p)
    st = p < sf
    s = p[st] / sf
    hip[st] = h0 + (h1 - h0) * s
    knee[st] = k0 + kb * np.sin(np.pi * s)
    ankle[st] = -(hip[st] + knee[st])  # foot flat on the floor while it bears weight
    sw = ~st
    s = (p[sw] - sf) / (1 - sf)
    slope = (h1 - h0) * (1 - sf) / sf
    hip[sw] = hermite(s, h1, h0, slope, slope)
    kt, kv = zip(*g["knee_swing"], strict=True)
    knee[sw] = pchip(kt, np.array(kv)[:, None], s)[:, 0]
    at, av = zip(*[(0.0, -(h1 + k0)), *g["ankle_swing"], (1.0, -(h0 + k0))], strict=True)
    ankle[sw] = pchip(at, np.array(av)[:, None], s)[:, 0]
    return hip, knee, ankle


def level_hip(h1: float, knee: float) -> float:
    """The forward hip angle whose ankle stands as high as at `h1` behind (the rest shin leans)."""

    def height(h: float) -> float:
        e = np.array([[[h, 0, 0], [knee, 0, 0]]], float)
        return float(fk(["l_hip", "l_knee"], e)[0, SK.index("l_ankle"), 1])

    grid = np.arange(-60.0, 0.01, 0.5)
    # The ankle is lowest (the leg longest) near vertical; forward of that it rises again.
    lo, hi = -60.0, float(grid[np.argmin([height(h) for h in grid])])
    target = height(h1)
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if height(mid) > target else (lo, mid)
    return round(0.5 * (lo + hi), 3)


def gait(spec: Spec, g: dict[str, Any]) -> Spec:
    """Legs, pelvis, spine and counter-swinging arms of a walk or run; root from the feet."""
    g = {**g, "hip": (level_hip(g["hip"][1], g["knee_stance"][0]), g["hip"][1])}
    p = (spec.t / spec.duration_s) % 1.0
    p[-1] = 0.0
    zero = np.zeros_like(p)
    for side, offset in (("l", 0.0), ("r", 0.5)):
        hip, knee, ankle = leg_cycle((p + offset) % 1.0, g)
        sign = 1.0 if side == "l" else -1.0
        spec.tracks[f"{side}_hip"] = np.stack([hip, zero, zero + sign * 1.5], 1)
        spec.tracks[f"{side}_knee"] = np.stack([knee, zero, zero], 1)
        spec.tracks[f"{side}_ankle"] = np.stack([ankle, zero, zero], 1)
        spec.tracks[f"{side}_midtarsal"] = np.stack([zero, zero, zero], 1)
        other = (p + 0.5 - offset) % 1.0  # arms swing with the opposite leg
        swing = leg_cycle(other, g)[0] * g["arm"]
        spec.tracks[f"{side}_shoulder"] = np.stack([swing, zero, zero + sign * 6], 1)
        elbow = g["elbow"][0] + g["elbow"][1] * np.clip(-swing / max(g["arm"] * 20, 1e-6), -1, 1)
        spec.tracks[f"{side}_elbow"] = np.stack([np.minimum(elbow, -3.0), zero, zero], 1)
        spec.tracks[f"{side}_wrist"] = np.stack([zero, zero, zero - sign * 4], 1)
    twist = np.sin(2 * np.pi * p)
    spec.tracks["sacroiliac"] = np.stack([zero, -3 * twist, zero], 1)
    spec.tracks["vl5"] = np.stack([zero + g["lean"], 3 * twist, zero], 1)
    spec.tracks["skullbase"] = np.stack([zero - g["lean"] / 2, zero, zero], 1)
    spec.root = lambda motion: gait_root(motion, g["stance"])
    return spec


def gait_root(motion: Motion, stance: float) -> Float:
    """Root translation that holds each stance foot still; flights follow a parabola."""
    tt = key_times(motion.duration_s, CHECK_RATE_HZ)
    p = tt / motion.duration_s
    rel = relative_positions(motion, tt, ["l_ankle", "r_ankle"])
    floor_y = SK.center("l_ankle")[1]
    foot = np.where(p < stance, 0, np.where((p >= 0.5) & (p < 0.5 + stance), 1, -1))
    foot[-1] = 0
    out = np.full((len(tt), 3), np.nan)
    anchor = np.array([rel[0, 0, 0], floor_y, rel[0, 0, 2]])
    current, last, first = 0, 0, 0
    for f in range(len(tt)):
        if foot[f] < 0:
            continue
        if foot[f] != current or f - last > 1:
            if f - last > 1:  # landing after a flight: carry on at the stance speed
                a, b = last, f
                speed = (out[a] - out[first]) / (tt[a] - tt[first])
                land = out[a] + speed * (tt[b] - tt[a])
                land[1] = floor_y - rel[f, foot[f], 1]
                for k in range(a + 1, b):
                    u = (tt[k] - tt[a]) / (tt[b] - tt[a])
                    out[k] = out[a] + (land - out[a]) * u
                    out[k, 1] += 0.5 * GRAVITY * (tt[k] - tt[a]) * (tt[b] - tt[k])
                start = land
            else:
                start = anchor - rel[f, current]
            current = int(foot[f])
            anchor = start + rel[f, current]
            anchor[1] = floor_y
            first = f
        out[f] = anchor - rel[f, current]
        last = f
    return out
