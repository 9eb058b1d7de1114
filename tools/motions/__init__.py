"""Author the built-in motion library procedurally and write studio/data/motions/*.motion.json.

Each motion is a list of key poses (Euler XYZ degrees per joint, in the convention of
studio/data/joint_limits.json) at times in seconds; walk and run are periodic functions of the
gait phase instead. Poses are interpolated per channel with a monotone cubic (no overshoot past a
key, so a straight knee never hyper-extends), written as 30 Hz rotation keys, and the root
translation is then derived from the rotations the engine will actually play: feet that stand
are planted, jumps and running flights follow gravity. Run: `python tools/make_motions.py`.
"""

from __future__ import annotations

import sys
from pathlib import Path

# The repository root, so that `studio` imports when this runs from a checkout.
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from .library import ALL, main

__all__ = ["ALL", "main"]
