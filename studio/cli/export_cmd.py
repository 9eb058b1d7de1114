"""`studio export`: the project in any of the formats of the exporters' table (VRML97, X3D,
BML, a MOHO .dat); any one alone is enough."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from studio.cli.engine_cmds import frame_rate_argument
from studio.pipeline.exports import BML_TARGETS, EXPORTERS, ExportRequest, export_project


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """The `export` subcommand: one `--NAME OUT` option per row of EXPORTERS."""
    titles = ", ".join(e.title for e in EXPORTERS)
    p = sub.add_parser(
        "export",
        help=f"export the project: {titles}",
        description=f"Writes the project in each format asked for ({titles}); any one alone is"
        " enough. See docs/exports.md.",
    )
    p.add_argument("file", metavar="FILE.eml")
    for e in EXPORTERS:
        p.add_argument(f"--{e.name}", metavar=f"OUT{e.suffix}", help=f"{e.title}: {e.tip}")
    p.add_argument("--bml-target", default=BML_TARGETS[0], choices=BML_TARGETS)
    p.add_argument("--character", metavar="ID", help="whose speech --dat exports (default: first)")
    p.add_argument(
        "--fps", type=frame_rate_argument, default=30.0, help="samples per second (default 30)"
    )
    p.set_defaults(run=cmd_export)


def cmd_export(args: argparse.Namespace) -> int:
    wanted = {e.name: Path(value) for e in EXPORTERS if (value := getattr(args, e.name))}
    request = ExportRequest(
        bml_target=args.bml_target, character=args.character, fps=float(args.fps)
    ).with_paths(wanted)
    report = export_project(args.file, request)
    for line in report.warnings:
        print(line, file=sys.stderr)
    names = ", ".join(f"{p} ({n} bytes)" for p, n in report.written)
    print(f"{args.file}: exported {names}")
    return 0
