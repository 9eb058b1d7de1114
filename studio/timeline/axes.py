"""The timeline's axes: the time ruler along the top and the lane names down the left."""

from __future__ import annotations

import math
from typing import Any

import pyqtgraph as pg


class TimeAxis(pg.AxisItem):  # type: ignore[misc]
    """The ruler: seconds, or frames when `frame_rate` is set."""

    frame_rate: float | None = None

    def tickStrings(self, values: list[float], scale: float, spacing: float) -> list[str]:
        if self.frame_rate:
            return [f"{round(v * self.frame_rate)}f" for v in values]
        digits = 0 if spacing >= 1 else min(3, math.ceil(-math.log10(spacing)))
        return [f"{v:.{digits}f}s" for v in values]


class LaneAxis(pg.AxisItem):  # type: ignore[misc]
    """The lane names on the left."""

    def __init__(self, orientation: str) -> None:
        super().__init__(orientation)
        self.labels: list[str] = []

    def tickValues(self, minVal: float, maxVal: float, size: float) -> list[Any]:
        return [(1.0, [i + 0.5 for i in range(len(self.labels))])]

    def tickStrings(self, values: list[float], scale: float, spacing: float) -> list[str]:
        return [self.labels[int(v)] if 0 <= int(v) < len(self.labels) else "" for v in values]
