"""Interpolation of key poses: monotone cubic (PCHIP) curves, key time grids and Hermite segments."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .rig import KEY_RATE_HZ, Float, Pose


def _pchip_slopes(t: Float, y: Float, periodic: bool) -> Float:
    """Fritsch-Carlson slopes (K, C): zero at local extrema, so curves never overshoot keys."""
    h = np.diff(t)
    d = np.diff(y, axis=0) / h[:, None]
    m = np.zeros_like(y)
    if periodic:
        d_prev = np.concatenate([d[-1:], d])
        d_next = np.concatenate([d, d[:1]])
        h_prev = np.concatenate([h[-1:], h])
        h_next = np.concatenate([h, h[:1]])
    else:
        d_prev = np.concatenate([d[:1], d])
        d_next = np.concatenate([d, d[-1:]])
        h_prev = np.concatenate([h[:1], h])
        h_next = np.concatenate([h, h[-1:]])
    w1 = (2 * h_next + h_prev)[:, None]
    w2 = (h_next + 2 * h_prev)[:, None]
    same = d_prev * d_next > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 + w2) / (w1 / d_prev + w2 / d_next)
    m = np.where(same, harmonic, 0.0)
    if not periodic:
        m[0] = 0.0
        m[-1] = 0.0
    return m


def pchip(t_keys: Sequence[float], values: Float, t: Float, periodic: bool = False) -> Float:
    """Monotone cubic interpolation of key rows (K, C) at times t (F,); ends ease in and out."""
    tk = np.asarray(t_keys, float)
    y = np.asarray(values, float)
    if len(tk) == 1:
        return np.broadcast_to(y[0], (len(t), y.shape[1])).copy()
    m = _pchip_slopes(tk, y, periodic)
    tt = np.clip(t, tk[0], tk[-1])
    i = np.clip(np.searchsorted(tk, tt, side="right") - 1, 0, len(tk) - 2)
    h = (tk[i + 1] - tk[i])[:, None]
    s = ((tt - tk[i])[:, None]) / h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * y[i] + h10 * h * m[i] + h01 * y[i + 1] + h11 * h * m[i + 1]


def key_times(duration_s: float, rate_hz: float = KEY_RATE_HZ) -> Float:
    n = max(2, round(duration_s * rate_hz) + 1)
    return np.linspace(0.0, duration_s, n)


def tracks_from_keys(
    keys: Sequence[tuple[float, Pose]], t: Float, periodic: bool
) -> dict[str, Float]:
    """Joint -> (F, 3) Euler degrees; each key carries over the joints it does not mention."""
    joints: list[str] = []
    for _, pose in keys:
        joints.extend(j for j in pose if j not in joints)
    rows: dict[str, list[tuple[float, float, float]]] = {j: [] for j in joints}
    current: dict[str, tuple[float, float, float]] = {j: (0.0, 0.0, 0.0) for j in joints}
    for _, pose in keys:
        current.update(pose)
        for j in joints:
            rows[j].append(current[j])
    times = [k[0] for k in keys]
    return {j: pchip(times, np.asarray(rows[j]), t, periodic) for j in joints}


def hermite(s: Float, p0: float, p1: float, m0: float, m1: float) -> Float:
    s2, s3 = s * s, s * s * s
    return (
        (2 * s3 - 3 * s2 + 1) * p0
        + (s3 - 2 * s2 + s) * m0
        + (-2 * s3 + 3 * s2) * p1
        + (s3 - s2) * m1
    )
