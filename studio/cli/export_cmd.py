"""`studio export`: the project as a VRML97 world, and optionally X3D, BML and a MOHO .dat."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from studio.formats.exports import ExportRequest, export_project


def _path(value: str | None) -> Path | None:
    return Path(value) if value else None


def cmd_export(args: argparse.Namespace) -> int:
    request = ExportRequest(
        vrml=Path(args.vrml),
        x3d=_path(args.x3d),
        bml=_path(args.bml),
        bml_target=args.bml_target,
        dat=_path(args.dat),
        character=args.character,
        fps=float(args.fps),
    )
    report = export_project(args.file, request)
    for line in report.warnings:
        print(line, file=sys.stderr)
    names = ", ".join(f"{p} ({n} bytes)" for p, n in report.written)
    print(f"{args.file}: exported {names}")
    return 0
