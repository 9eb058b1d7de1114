"""`studio export`: the project as a VRML97 world, and optionally X3D, BML and a MOHO .dat."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from studio.cli.engine_cmds import evaluator_for, load_spoken
from studio.core.atomic import atomic_write_bytes
from studio.core.errors import UsageError
from studio.engine.registration import find_conflicts
from studio.formats import eml


def _write(path: Path, data: bytes) -> None:
    """All or nothing: an unwritable path is bad input, and nothing half-written stays."""
    if not path.parent.is_dir():
        raise UsageError(f"cannot write {path}: the folder {path.parent} does not exist")
    try:
        atomic_write_bytes(path, data, keep_backup=False)
    except OSError as e:
        raise UsageError(f"cannot write {path}: {e.strerror or e}") from None


def _warn(source: str, message: str) -> None:
    print(f"{source}: warning: {message}", file=sys.stderr)


def cmd_export(args: argparse.Namespace) -> int:
    from studio.formats.vrml_export import build_world
    from studio.formats.vrml_writer import write_vrml

    if args.fps <= 0:
        raise UsageError(f"--fps must be positive, not {args.fps}")
    result, speech, schedule = load_spoken(args.file)
    for w in eml.warnings_of(result):
        print(w.format(), file=sys.stderr)
    for message in speech.warnings:
        _warn(args.file, message)
    for c in find_conflicts(result.project, result.library, schedule):
        _warn(
            args.file,
            f"clips {c.a} and {c.b} both drive {', '.join(c.joints)} of {c.character};"
            " exported as the engine merges them (the higher registration value, then the later"
            " clip, wins)",
        )
    ev = evaluator_for(result, schedule)
    vrml = Path(args.vrml)
    world = build_world(ev, Path(args.file), vrml, fps=float(args.fps))
    for message in world.warnings:
        _warn(args.file, message)
    outputs: list[tuple[Path, bytes]] = [(vrml, write_vrml(world))]
    if args.x3d:
        from studio.formats.x3d_export import write_x3d

        outputs.append((Path(args.x3d), write_x3d(world)))
    if args.bml:
        from studio.formats.bml_export import bml_document

        doc = bml_document(result.project, schedule, target=args.bml_target)
        for message in doc.warnings:
            _warn(args.file, message)
        outputs.append((Path(args.bml), doc.data))
    if args.dat:
        from studio.formats.moho_export import moho_switch

        outputs.append(
            (Path(args.dat), moho_switch(result.project, speech, schedule, args.character))
        )
    for path, data in outputs:
        _write(path, data)
    names = ", ".join(f"{p} ({len(d)} bytes)" for p, d in outputs)
    print(f"{args.file}: exported {names}")
    return 0
