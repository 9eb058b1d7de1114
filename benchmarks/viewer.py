"""Benchmark of how fast a viewer nobody here wrote opens the exports (issue 15): view3dscene's
time to its first frame (`xvfb-run -a view3dscene --screenshot 0`) for the VRML97 export of a
two-character LOA2 scene, against the H-Anim reference figure Nancy and the same scene's X3D
export, all in the same run (goal: under 2 s for the VRML97 world).

    .venv/bin/python -m benchmarks.viewer

Each time is the median of three fresh viewer processes, start-up and Xvfb included.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from studio.cli import main as studio

NANCY = Path(__file__).resolve().parents[1].parent / "shared/reference/animations/nancy_h-anim.wrl"
STORY = 'John waved while he walked to the door. Mary said "Hello John!" happily.'
RUNS = 3
GOAL_S = 2.0
QUIET = {**os.environ, "ALSOFT_DRIVERS": "null"}


def open_time_s(world: Path, shot: Path) -> float:
    """Seconds until view3dscene has written its first frame of `world` (median of RUNS)."""
    times = []
    for _ in range(RUNS):
        start = time.perf_counter()
        subprocess.run(
            ["xvfb-run", "-a", "view3dscene", str(world), "--screenshot", "0", str(shot)],
            capture_output=True,
            timeout=600,
            check=True,
            env=QUIET,
        )
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> int:
    if shutil.which("view3dscene") is None or shutil.which("xvfb-run") is None:
        print(json.dumps({"skipped": "view3dscene or xvfb-run is not installed"}))
        return 0
    with tempfile.TemporaryDirectory(prefix="vh-bench-viewer-") as tmp:
        folder = Path(tmp)
        project, wrl, x3d = folder / "ww.eml", folder / "ww.wrl", folder / "ww.x3d"
        with contextlib.redirect_stdout(sys.stderr):  # stdout is the figures alone
            if studio(["compose", STORY, "-o", str(project)]) != 0:
                return 1
            if studio(["export", str(project), "--vrml", str(wrl), "--x3d", str(x3d)]) != 0:
                return 1
        shot = folder / "shot.png"
        figures = {
            "scene": STORY,
            "vrml97_open_s": round(open_time_s(wrl, shot), 2),
            "baseline_x3d_open_s": round(open_time_s(x3d, shot), 2),
            "goal_vrml97_open_s": GOAL_S,
        }
        if NANCY.is_file():
            figures["baseline_nancy_open_s"] = round(open_time_s(NANCY, shot), 2)
        figures["vrml97_within_goal"] = figures["vrml97_open_s"] < GOAL_S
    print(json.dumps(figures, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
