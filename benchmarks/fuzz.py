"""Fuzzing the readers (issue 20): mutants of the reference files, the example projects and
small generated inputs, each read as `studio import` (then `studio validate`) or `studio
validate` would, in-process.

    .venv/bin/python -m benchmarks.fuzz --minutes 3 --reader bvh

A case passes when the reader gives a located error (`FILE:LINE:COL`, the line within the
file) or a project that validates; anything else (another exception, an error without a place,
an imported project `studio validate` refuses) is a finding, printed with the mutation that made
it. Prints one JSON object: cases, cases per second and findings per reader. The suite's
tests/formats/test_fuzz_*.py run the same cases, seeded and few.
"""

from __future__ import annotations

import argparse
import json
import random
import re
import shutil
import sys
import tempfile
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from studio.core.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT.parent / "shared" / "reference"
EXAMPLES = ROOT / "projects_example"

HOSTILE_NUMBERS = (
    b"nan", b"inf", b"-inf", b"1e400", b"-1e400", b"-1", b"0", b"-0", b"1e30", b"-1e30",
    b"1e-300", b"5000", b"9" * 40, b"0x" + b"f" * 300, b"1e308",
)  # fmt: skip
_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?")
_LINE_BREAK = re.compile(rb"\r\n|\r|\n")

NESTING: dict[str, tuple[bytes, bytes]] = {
    "vrml97": (b"Transform { children [ ", b"] } "),
    "x3d": (b"<Transform>", b"</Transform>"),
    "bvh": (b"JOINT j\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n", b"}\n"),
    "eml": (b"<emph>", b"</emph>"),
}
"""What each reader's deep-nesting mutation repeats (opening, closing)."""

SMALL: dict[str, list[bytes]] = {
    "vrml97": [
        b"#VRML V2.0 utf8\nDEF Clock TimeSensor { cycleInterval 1 loop TRUE }\n"
        b"DEF ElbowRot OrientationInterpolator { key [ 0 0.5 1 ] "
        b"keyValue [ 1 0 0 0  1 0 0 1  1 0 0 0 ] }\n"
        b"DEF Root PositionInterpolator { key [ 0 1 ] keyValue [ 0 1 0  0 1 1 ] }\n"
        b'DEF hanim_l_elbow Joint { name "l_elbow" }\n'
        b'DEF hanim_HumanoidRoot Joint { name "HumanoidRoot" }\n'
        b"ROUTE Clock.fraction_changed TO ElbowRot.set_fraction\n"
        b"ROUTE ElbowRot.value_changed TO hanim_l_elbow.set_rotation\n"
        b"ROUTE Clock.fraction_changed TO Root.set_fraction\n"
        b"ROUTE Root.value_changed TO hanim_HumanoidRoot.set_translation\n",
        b"#VRML V2.0 utf8\nPROTO P [ field SFFloat f 1 ] { Group { } }\nP { f 2 }\n",
    ],
    "x3d": [
        b'<?xml version="1.0"?>\n<X3D><Scene>\n<TimeSensor DEF="Clock" cycleInterval="1" '
        b'loop="true"/>\n<OrientationInterpolator DEF="Rot" key="0 0.5 1" '
        b'keyValue="1 0 0 0 1 0 0 1 1 0 0 0"/>\n<PositionInterpolator DEF="Pos" key="0 1" '
        b'keyValue="0 1 0 0 1 1"/>\n<HAnimJoint DEF="hanim_l_elbow" name="l_elbow"/>\n'
        b'<HAnimJoint DEF="hanim_HumanoidRoot" name="HumanoidRoot"/>\n'
        b'<ROUTE fromNode="Clock" fromField="fraction_changed" toNode="Rot" toField="set_fraction"/>\n'
        b'<ROUTE fromNode="Rot" fromField="value_changed" toNode="hanim_l_elbow" toField="set_rotation"/>\n'
        b'<ROUTE fromNode="Clock" fromField="fraction_changed" toNode="Pos" toField="set_fraction"/>\n'
        b'<ROUTE fromNode="Pos" fromField="value_changed" toNode="hanim_HumanoidRoot" '
        b'toField="set_translation"/>\n</Scene></X3D>\n',
    ],
    "bvh": [
        b"HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n"
        b"CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        b"JOINT LeftUpLeg\n{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
        b"JOINT LeftLeg\n{\nOFFSET 0 -4 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
        b"End Site\n{\nOFFSET 0 -4 0\n}\n}\n}\n}\nMOTION\nFrames: 3\nFrame Time: 0.033333\n"
        b"0 9 0 0 0 0 0 0 0 0 0 0\n0 9 0 10 0 0 20 0 0 5 0 0\n0 9 0 0 0 0 0 0 0 0 0 0\n",
    ],
    "eml": [
        b'<?xml version="1.0" encoding="UTF-8"?>\n<eml version="1">\n'
        b'<character id="a" name="A" loa="2"/>\n<timeline>\n'
        b'<track kind="body" character="a" channel="right_arm">\n'
        b'<animation name="wave" id="c1" time="0s" duration="1.5s" loops="2"/>\n'
        b"</track>\n</timeline>\n</eml>\n",
    ],
}
"""Small generated inputs, beside the reference files, for each reader."""


@dataclass
class Reader:
    name: str
    suffix: str
    seeds: list[bytes]
    check: Callable[[Path, Path], str]
    """Reads the file (in a work folder): "error", "project" or "empty"; raises on a finding."""


@dataclass
class Tally:
    cases: int = 0
    seconds: float = 0.0
    outcomes: dict[str, int] = field(default_factory=dict)
    findings: list[str] = field(default_factory=list)
    slowest_s: float = 0.0


class Finding(Exception):
    """A case that broke the rule: what happened, for the report."""


def line_count(path: Path) -> float:
    """The lines of the file (CR, LF and CR LF each end one); inf for one too big to count."""
    if path.stat().st_size > 100 << 20:
        return float("inf")
    return len(_LINE_BREAK.split(path.read_bytes()))


def check_located(error: InputError, path: Path) -> None:
    """Every problem names `path`, a line within the file and a column; else a Finding."""
    lines = line_count(path)
    for p in error.problems:
        where = p.location
        if where.file != str(path) or not 1 <= where.line <= lines or where.column < 1:
            raise Finding(f"not located within the file ({lines} lines): {p.format()}")


def check_motion_import(path: Path, work: Path) -> str:
    """`studio import PATH -o work/fuzz.eml`, then `studio validate` of what it wrote."""
    from studio.engine.library import builtin_library
    from studio.formats import eml
    from studio.model.project import Project
    from studio.pipeline.motion_import import import_motion_file
    from studio.pipeline.project_import import plan_import, write_files

    try:
        imported = import_motion_file(path)
    except InputError as e:
        check_located(e, path)
        return "error"
    if not imported.motions:
        return "empty"
    out = work / "fuzz.eml"
    project = Project(title="fuzz")
    plan = plan_import(imported, path, project, out, set(builtin_library()), "Actor")
    write_files(plan)
    plan.macro.do(project)
    eml.write(project, out)
    try:
        eml.read(out)
    except InputError as e:
        raise Finding(f"imported, but the project does not validate: {e}") from None
    return "project"


def check_eml(path: Path, work: Path) -> str:
    """`studio validate PATH`."""
    from studio.formats import eml

    try:
        eml.read(path)
    except InputError as e:
        check_located(e, path)
        return "error"
    return "project"


def _files(folder: Path, *patterns: str) -> list[bytes]:
    found = sorted(p for pattern in patterns for p in folder.rglob(pattern))
    return [p.read_bytes() for p in found if p.stat().st_size < 400_000]


def readers() -> dict[str, Reader]:
    examples = [
        p.read_bytes() for p in sorted(EXAMPLES.glob("*.eml")) if p.stat().st_size < 400_000
    ]
    return {
        "vrml97": Reader(
            "vrml97",
            ".wrl",
            [*_files(REFERENCE, "*.wrl"), *SMALL["vrml97"]],
            check_motion_import,
        ),
        "x3d": Reader(
            "x3d", ".x3d", [*_files(REFERENCE, "*.x3d"), *SMALL["x3d"]], check_motion_import
        ),
        "bvh": Reader(
            "bvh", ".bvh", [*_files(REFERENCE, "*.bvh"), *SMALL["bvh"]], check_motion_import
        ),
        "eml": Reader("eml", ".eml", [*examples, *SMALL["eml"]], check_eml),
    }


# -- the mutator -----------------------------------------------------------------------------


def _lines(data: bytes) -> list[bytes]:
    return data.splitlines(keepends=True) or [data]


def mutate(data: bytes, reader: str, rng: random.Random) -> tuple[bytes, list[str]]:
    """One to three mutations of `data`, and what they were (for a finding's report)."""
    done: list[str] = []
    for _ in range(rng.choice((1, 1, 2, 3))):
        kind = rng.choice(MUTATIONS)
        data, what = kind(data, reader, rng)
        done.append(what)
    return data, done


def _flip(data: bytes, reader: str, rng: random.Random) -> tuple[bytes, str]:
    if not data:
        return bytes([rng.randrange(256)]), "byte into empty"
    at = rng.randrange(len(data))
    value = rng.randrange(256) if rng.random() < 0.5 else data[at] ^ (1 << rng.randrange(8))
    return data[:at] + bytes([value]) + data[at + 1 :], f"byte {at} -> {value}"


def _truncate(data: bytes, reader: str, rng: random.Random) -> tuple[bytes, str]:
    at = rng.randrange(len(data) + 1)
    return data[:at], f"truncated at {at}"


def _line_edit(data: bytes, reader: str, rng: random.Random) -> tuple[bytes, str]:
    lines = _lines(data)
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    how = rng.choice(("duplicate", "remove", "swap"))
    if how == "duplicate":
        lines.insert(i, lines[i])
    elif how == "remove":
        del lines[i]
    else:
        lines[i], lines[j] = lines[j], lines[i]
    return b"".join(lines), f"{how} line {i + 1}" + (f" with {j + 1}" if how == "swap" else "")


def _number(data: bytes, reader: str, rng: random.Random) -> tuple[bytes, str]:
    matches = list(_NUMBER.finditer(data))
    if not matches:
        return _flip(data, reader, rng)
    m = rng.choice(matches)
    new = rng.choice(HOSTILE_NUMBERS)
    return data[: m.start()] + new + data[m.end() :], f"number at {m.start()} -> {new[:12]!r}"


def _nest(data: bytes, reader: str, rng: random.Random) -> tuple[bytes, str]:
    opening, closing = NESTING[reader]
    depth = rng.choice((50, 150, 300, 1000, 3000))
    lines = _lines(data)
    at = rng.randrange(len(lines) + 1)
    inner = opening * depth + (closing * depth if rng.random() < 0.8 else b"")
    return b"".join([*lines[:at], inner, b"\n", *lines[at:]]), f"{depth} nested at line {at + 1}"


def _repeat(data: bytes, reader: str, rng: random.Random) -> tuple[bytes, str]:
    if not data:
        return data, "nothing to repeat"
    start = rng.randrange(len(data))
    end = min(len(data), start + rng.randrange(1, 200))
    times = rng.choice((2, 10, 100))
    return data[:end] + data[start:end] * times, f"bytes {start}:{end} x{times}"


MUTATIONS = (_flip, _flip, _truncate, _line_edit, _line_edit, _number, _number, _nest, _repeat)


# -- running -----------------------------------------------------------------------------------


def run_case(reader: Reader, data: bytes, work: Path, tally: Tally, what: str) -> None:
    path = work / f"case{reader.suffix}"
    path.write_bytes(data)
    start = time.perf_counter()
    try:
        outcome = reader.check(path, work)
    except Finding as e:
        outcome = "finding"
        tally.findings.append(f"{what}: {e}")
    except Exception as e:  # anything else is exactly what fuzzing looks for
        outcome = "finding"
        where = traceback.extract_tb(e.__traceback__)[-1]
        tally.findings.append(
            f"{what}: {type(e).__name__}: {str(e)[:200]} at {where.filename}:{where.lineno}"
        )
    elapsed = time.perf_counter() - start
    tally.cases += 1
    tally.seconds += elapsed
    tally.slowest_s = max(tally.slowest_s, elapsed)
    tally.outcomes[outcome] = tally.outcomes.get(outcome, 0) + 1


def fuzz(reader: Reader, seed: int, cases: int | None, seconds: float | None) -> Tally:
    """Run mutants of the reader's seeds (the seeds themselves first) until `cases` are done
    or `seconds` have passed."""
    rng = random.Random(seed)
    tally = Tally()
    work = Path(tempfile.mkdtemp(prefix=f"fuzz-{reader.name}-"))
    for assets in EXAMPLES.glob("*.assets"):
        shutil.copytree(assets, work / assets.name, dirs_exist_ok=True)
    deadline = time.monotonic() + seconds if seconds is not None else None
    try:
        for i, data in enumerate(reader.seeds):
            run_case(reader, data, work, tally, f"{reader.name} seed {i} unchanged")
        while (cases is None or tally.cases < cases) and (
            deadline is None or time.monotonic() < deadline
        ):
            index = rng.randrange(len(reader.seeds))
            data, done = mutate(reader.seeds[index], reader.name, rng)
            run_case(reader, data, work, tally, f"{reader.name} seed {index}: {'; '.join(done)}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return tally


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.fuzz", description=__doc__)
    parser.add_argument("--minutes", type=float, default=0.25, help="per reader (default 0.25)")
    parser.add_argument("--reader", choices=[*readers(), "all"], default="all")
    parser.add_argument("--seed", type=int, default=20)
    args = parser.parse_args(argv)
    chosen = list(readers().values())
    if args.reader != "all":
        chosen = [r for r in chosen if r.name == args.reader]
    report: dict[str, object] = {}
    for reader in chosen:
        print(f"fuzzing {reader.name} for {args.minutes:g} min", file=sys.stderr, flush=True)
        tally = fuzz(reader, args.seed, None, args.minutes * 60.0)
        report[reader.name] = {
            "cases": tally.cases,
            "cases_per_s": round(tally.cases / max(tally.seconds, 1e-9), 1),
            "outcomes": tally.outcomes,
            "slowest_case_s": round(tally.slowest_s, 2),
            "findings": len(tally.findings),
            "first_findings": tally.findings[:20],
        }
    print(json.dumps(report, indent=1))
    return 0 if all(not r["findings"] for r in report.values() if isinstance(r, dict)) else 1


if __name__ == "__main__":
    sys.exit(main())
