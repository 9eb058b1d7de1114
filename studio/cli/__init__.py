"""The `studio` command line of SPEC.md.

Exit codes: 0 success; 2 bad input or usage (a message on stderr, never a traceback); 1 an
unexpected failure, which is a bug (the traceback is shown only with STUDIO_DEBUG=1).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from collections.abc import Sequence
from pathlib import Path

from studio import __version__
from studio.cli import compose_cmd, engine_cmds, export_cmd, render_cmd
from studio.core.errors import InputError, StudioError

EXIT_OK, EXIT_BUG, EXIT_INPUT = 0, 1, 2

COMMANDS = (
    "info", "validate", "compose", "add", "pose", "import", "speak", "direct", "export", "render",
)  # fmt: skip
"""The subcommands (SPEC.md's, plus `speak`); anything else is a project file to open."""


def _cmd_info(args: argparse.Namespace) -> int:
    from studio.engine.registration import find_conflicts
    from studio.formats import eml
    from studio.formats.spoken import load_spoken
    from studio.model.summary import summarize, summary_text

    result, speech, schedule = load_spoken(args.file)
    extra = [p.format() for p in eml.warnings_of(result)] + speech.warnings
    conflicts = [
        {"a": c.a, "b": c.b, "joints": list(c.joints), "character": c.character}
        for c in find_conflicts(result.project, result.library, schedule)
    ]
    info = summarize(result.project, schedule, extra, conflicts)
    if args.json:
        json.dump(info, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(summary_text(info))
    return EXIT_OK


def _cmd_validate(args: argparse.Namespace) -> int:
    from studio.formats import eml

    result = eml.read(args.file)
    for w in eml.warnings_of(result):
        print(w.format(), file=sys.stderr)
    p = result.project
    n_clips = sum(1 for _ in p.clips())
    n_keys = sum(len(t.keys) for t in p.tracks)
    print(
        f"{args.file}: valid EML project ({len(p.characters)} characters, {n_clips} clips,"
        f" {n_keys} keys)"
    )
    return EXIT_OK


def _subcommands() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="studio",
        description="Virtual-human animation studio: EML projects from the command line.",
    )
    parser.add_argument("--version", action="version", version=f"studio {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("info", help="summary of a project")
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("--json", action="store_true", help="one JSON object (SPEC.md)")
    p.set_defaults(run=_cmd_info)

    p = sub.add_parser("validate", help="schema and meaning checks")
    p.add_argument("file", metavar="FILE.eml")
    p.set_defaults(run=_cmd_validate)

    p = sub.add_parser("compose", help="natural language to timeline")
    p.add_argument("text", metavar="TEXT")
    p.add_argument("-o", dest="out", required=True, metavar="OUT.eml")
    p.add_argument("--into", metavar="IN.eml", help="append to this project")
    p.add_argument("--at", type=float, metavar="SECONDS", help="start here, not at the end")
    p.add_argument("--narrate", action="store_true", help="a narrator reads the story")
    p.add_argument("--no-speech", action="store_true", help="do not synthesise or lip-sync")
    p.set_defaults(run=compose_cmd.cmd_compose)
    p = sub.add_parser("pose", help="the evaluated pose of every character at a time")
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("--time", type=float, required=True, metavar="T", help="seconds")
    p.add_argument("--json", action="store_true", help="one JSON object (SPEC.md)")
    p.set_defaults(run=engine_cmds.cmd_pose)
    p = sub.add_parser(
        "add",
        help="add a library animation as a clip (creates FILE if missing)",
        description="Adds ANIM for the character NAME (created if missing) on the body track its"
        " joints call for, at --start seconds, or after that track's last clip.",
    )
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("--character", required=True, metavar="NAME")
    p.add_argument("--animation", required=True, metavar="ANIM")
    p.add_argument("--start", type=float, default=None, metavar="T")
    p.add_argument("--loops", type=int, default=1, metavar="N")
    p.set_defaults(run=engine_cmds.cmd_add)
    p = sub.add_parser(
        "import",
        help="import H-Anim VRML97 (.wrl, .wrl.gz), X3D (.x3d) or BVH (.bvh) motion",
        description="Imports every animation in MOTION into the project's library (motion files"
        " in OUT.assets/) and places each as a clip, one after another.",
    )
    p.add_argument("motion", metavar="MOTION")
    p.add_argument("-o", dest="out", required=True, metavar="OUT.eml")
    p.add_argument("--into", metavar="IN.eml", help="add to this project (default: a new one)")
    p.set_defaults(run=engine_cmds.cmd_import)
    p = sub.add_parser(
        "speak",
        help="synthesise the speech, write its WAVs beside the project and lip-sync it",
        description="Synthesises every voice-text with its character's voice (eSpeak NG), writes"
        " NAME.assets/CLIP.wav, and puts viseme keys on each speaker's viseme track.",
    )
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("-o", dest="out", metavar="OUT.eml", help="save here (default: in place)")
    p.set_defaults(run=engine_cmds.cmd_speak)
    p = sub.add_parser(
        "direct",
        help="the environment director: camera, lights and music from emotion",
        description="Rewrites the camera, light and music tracks from the project's points of"
        " interest and emotions (pinned shots are kept), in place unless -o.",
    )
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("-o", dest="out", metavar="OUT.eml")
    p.set_defaults(run=engine_cmds.cmd_direct)
    p = sub.add_parser(
        "export",
        help="export the world: VRML97 (H-Anim), X3D, BML, MOHO lip-sync",
        description="Writes the project as a VRML97 world with H-Anim 1.1 humanoids, and"
        " optionally as X3D, BML 1.0 and a MOHO switch file; see docs/exports.md.",
    )
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("--vrml", required=True, metavar="OUT.wrl")
    p.add_argument("--x3d", metavar="OUT.x3d")
    p.add_argument("--bml", metavar="OUT.bml")
    p.add_argument("--bml-target", default="generic", choices=("generic", "smartbody", "greta"))
    p.add_argument("--dat", metavar="OUT.dat", help="MOHO switch file of a speaker's lip-sync")
    p.add_argument("--character", metavar="ID", help="whose speech --dat exports (default: first)")
    p.add_argument("--fps", type=float, default=30.0, help="samples per second (default 30)")
    p.set_defaults(run=export_cmd.cmd_export)
    render_cmd.add_parser(sub)
    return parser


def _gui_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="studio",
        description="Opens the studio on FILE, or on the bundled example project."
        " Commands: " + ", ".join(COMMANDS) + " (studio COMMAND --help).",
    )
    parser.add_argument("--version", action="version", version=f"studio {__version__}")
    parser.add_argument("file", nargs="?", metavar="FILE.eml")
    return parser


def _open_studio(file: str | None) -> int:
    from studio.ui.app import run_studio

    return run_studio(Path(file) if file else None)


def _dispatch(argv: Sequence[str]) -> int:
    if argv and argv[0] in COMMANDS:
        args = _subcommands().parse_args(argv)
        code: int = args.run(args)
        return code
    if argv and argv[0] in ("-h", "--help"):
        _gui_parser().print_help()
        return EXIT_OK
    gui_args = _gui_parser().parse_args(argv)
    return _open_studio(gui_args.file)


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        return _dispatch(args)
    except InputError as e:
        for line in e.lines():
            print(line, file=sys.stderr)
        return EXIT_INPUT
    except StudioError as e:
        print(f"studio: {e}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # The reader of our output went away (`studio info F | head`): nothing more to say.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_OK
    except Exception as e:
        print(f"studio: internal error ({type(e).__name__}: {e}); this is a bug.", file=sys.stderr)
        if os.environ.get("STUDIO_DEBUG"):
            traceback.print_exc()
        else:
            print(
                "studio: run again with STUDIO_DEBUG=1 to see where it happened.", file=sys.stderr
            )
        return EXIT_BUG


if __name__ == "__main__":
    sys.exit(main())
