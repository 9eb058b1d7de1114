"""Every benchmark of the studio, one after another, as ONE JSON object on stdout.

    .venv/bin/python -m benchmarks > bench.json

Each benchmark module runs in its own process (`python -m benchmarks.NAME`: the preview needs a
fresh OpenGL context, the timeline a fresh QApplication, and none warms another's caches) and
prints its figures beside the baseline it measured in the same run. A module that prints one
JSON object is taken as it is; one that prints text lines (preview, timeline) is kept as its
lines, with the numbers of each line pulled out. A module that cannot be imported or fails is
reported with its error, and the others still run. Progress goes to stderr. docs/performance.md
explains each figure.
"""

from __future__ import annotations

import json
import os
import platform
import re
import subprocess
import sys
import time
from typing import Any

MODULES = (
    "engine",
    "speech",
    "director",
    "composer",
    "story",
    "exports",
    "preview",
    "render",
    "timeline",
    "voice",
    "viewer",
    "fuzz",
)
TIMEOUT_S = 600
NUMBER = re.compile(r"(-?\d+(?:\.\d+)?)\s*(ms|s|fps|x|%)?")


def _text_report(stdout: str) -> dict[str, Any]:
    lines = [line.strip() for line in stdout.splitlines() if line.strip()]
    return {
        "format": "text",
        "lines": lines,
        "numbers": [
            {"line": line, "values": [[float(v), unit or ""] for v, unit in NUMBER.findall(line)]}
            for line in lines
            if NUMBER.search(line)
        ],
    }


def run_one(name: str) -> dict[str, Any]:
    """Runs `python -m benchmarks.NAME` and returns its figures (or why there are none)."""
    start = time.perf_counter()
    try:
        done = subprocess.run(
            [sys.executable, "-m", f"benchmarks.{name}"],
            capture_output=True,
            text=True,
            timeout=TIMEOUT_S,
            env={**os.environ, "QT_QPA_PLATFORM": os.environ.get("QT_QPA_PLATFORM", "offscreen")},
        )
    except subprocess.TimeoutExpired:
        return {"status": "timeout", "timeout_s": TIMEOUT_S}
    wall_s = round(time.perf_counter() - start, 1)
    if done.returncode != 0 and "ModuleNotFoundError" in done.stderr:
        last = done.stderr.strip().splitlines()[-1]
        return {"status": "skipped", "note": f"cannot import benchmarks.{name}: {last}"}
    report: dict[str, Any]
    try:
        parsed = json.loads(done.stdout)
        report = parsed if isinstance(parsed, dict) else {"value": parsed}
    except json.JSONDecodeError:
        report = _text_report(done.stdout)
    status = "ok" if done.returncode == 0 else "failed"
    out: dict[str, Any] = {"status": status, "wall_s": wall_s, **report}
    if status == "failed":
        out["exit_code"] = done.returncode
        out["stderr_tail"] = done.stderr.strip().splitlines()[-5:]
    return out


def machine() -> dict[str, Any]:
    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
    }


def main() -> int:
    figures: dict[str, Any] = {"machine": machine(), "benchmarks": {}}
    for name in MODULES:
        print(f"benchmarks: {name} ...", file=sys.stderr, flush=True)
        figures["benchmarks"][name] = result = run_one(name)
        print(f"benchmarks: {name}: {result['status']}", file=sys.stderr, flush=True)
    json.dump(figures, sys.stdout, indent=2)
    sys.stdout.write("\n")
    failed = [n for n, r in figures["benchmarks"].items() if r["status"] in ("failed", "timeout")]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
