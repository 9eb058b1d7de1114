"""The `studio` command line of SPEC.md.

Exit codes: 0 success; 2 bad input or usage (a message on stderr, never a traceback); 1 an
unexpected failure, which is a bug (the traceback is shown only with STUDIO_DEBUG=1).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import socket
import sys
import traceback
from collections.abc import Mapping, Sequence
from pathlib import Path

from studio import __version__
from studio.cli import compose_cmd, engine_cmds, export_cmd, render_batch, render_cmd, voice_cmd
from studio.core.errors import InputError, StudioError, UsageError
from studio.pipeline.motion_import import importers_text

EXIT_OK, EXIT_BUG, EXIT_INPUT = 0, 1, 2

COMMANDS = (
    "info", "validate", "compose", "add", "pose", "import", "speak", "direct", "export", "render", "voice",
    "render-batch",
)  # fmt: skip
"""The subcommands (SPEC.md's, plus `speak`); anything else is a project file to open."""


def _cmd_info(args: argparse.Namespace) -> int:
    from studio.engine.registration import find_conflicts
    from studio.formats import eml
    from studio.model.summary import summarize, summary_text
    from studio.pipeline.spoken import load_spoken

    result, speech, schedule = load_spoken(args.file)
    extra = [p.format() for p in eml.warnings_of(result)] + speech.warnings
    conflicts = [
        {"a": c.a, "b": c.b, "joints": list(c.joints), "character": c.character}
        for c in find_conflicts(result.project, result.library, schedule)
    ]
    info = summarize(result.project, schedule, extra, conflicts)
    if args.json:
        # allow_nan=False: a non-finite number is a bug to report, never `Infinity` (not JSON).
        json.dump(info, sys.stdout, indent=2, allow_nan=False)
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
    p.add_argument(
        "--at",
        type=engine_cmds.time_offset_argument,
        metavar="SECONDS",
        help="start here, not at the end",
    )
    p.add_argument("--narrate", action="store_true", help="a narrator reads the story")
    p.add_argument("--no-speech", action="store_true", help="do not synthesise or lip-sync")
    p.set_defaults(run=compose_cmd.cmd_compose)
    p = sub.add_parser("pose", help="the evaluated pose of every character at a time")
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument(
        "--time", type=engine_cmds.time_argument, required=True, metavar="T", help="seconds"
    )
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
    p.add_argument("--start", type=engine_cmds.time_offset_argument, default=None, metavar="T")
    p.add_argument("--loops", type=int, default=1, metavar="N")
    p.set_defaults(run=engine_cmds.cmd_add)
    p = sub.add_parser(
        "import",
        help=f"import {importers_text()} motion",
        description=f"Imports every animation in MOTION ({importers_text()}) into the project's"
        " library (motion files in OUT.assets/) and places each as a clip, one after another.",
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
    export_cmd.add_parser(sub)
    render_cmd.add_parser(sub)
    render_batch.add_parser(sub)
    voice_cmd.add_parser(sub)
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


GUI_HELP = (
    "set DISPLAY (or WAYLAND_DISPLAY) to a running display, or run under xvfb-run;"
    " QT_QPA_PLATFORM=offscreen for tests. The commands (studio --help) need no display."
)


def _x_display_reachable(display: str) -> bool:
    """False only when DISPLAY names a local X server (`:N`, `:N.S`) that has no socket;
    anything else (a remote host, XQuartz's paths) is left to Qt."""
    host, _, rest = display.rpartition(":")
    number = rest.split(".")[0]
    if host not in ("", "unix") or not number.isdigit():
        return True
    path = f"/tmp/.X11-unix/X{number}"
    for address in (path, "\0" + path):  # the file, then Linux's abstract socket
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
            try:
                s.connect(address)
                return True
            except OSError:
                continue
    return False


def display_problem(env: Mapping[str, str]) -> str | None:
    """Why Qt could not open a window with this environment, or None. Qt itself aborts the
    process (SIGABRT) when its platform plugin finds no display, so the studio asks first."""
    wanted = [p.split(":")[0] for p in env.get("QT_QPA_PLATFORM", "").split(";") if p]
    if any(p not in ("xcb", "wayland", "wayland-egl") for p in wanted):
        return None  # offscreen, minimal, eglfs, vnc ...: no display server needed
    if env.get("WAYLAND_DISPLAY") and (not wanted or any(p != "xcb" for p in wanted)):
        return None
    if "xcb" not in wanted and wanted:
        return f"no display to open the window on: WAYLAND_DISPLAY is not set; {GUI_HELP}"
    display = env.get("DISPLAY", "")
    if not display:
        return f"no display to open the window on: DISPLAY is not set; {GUI_HELP}"
    if not _x_display_reachable(display):
        return f"no X server answers on DISPLAY={display}; {GUI_HELP}"
    try:
        ctypes.CDLL("libxcb-cursor.so.0")
    except OSError:
        return (
            "Qt's X11 platform needs libxcb-cursor0: sudo apt-get install libxcb-cursor0"
            " (or sudo bash packaging/setup.sh)"
        )
    return None


def _open_studio(file: str | None) -> int:
    problem = display_problem(os.environ)
    if problem is not None:
        raise UsageError(problem)
    try:
        from studio.ui.app import run_studio
    except (ImportError, OSError) as e:
        if isinstance(e, ImportError) and (e.name or "").startswith("studio"):
            raise  # the studio's own import: a bug, not the machine
        raise UsageError(
            f"cannot load Qt or OpenGL for the window ({e}); install the libraries that"
            " packaging/debian-packages.txt lists (sudo bash packaging/setup.sh)."
            " The commands (studio --help) work without them."
        ) from None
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
        return _broken_pipe()
    except OSError as e:
        if e.filename is None:
            return _internal_error(e)
        # A write that no command wrapped in studio.core.files.writing (a cache, a frame):
        # still the environment's refusal, not a bug, so a message and exit 2.
        print(f"studio: cannot use {os.fsdecode(e.filename)}: {e.strerror}", file=sys.stderr)
        return EXIT_INPUT
    except Exception as e:
        return _internal_error(e)


def _broken_pipe() -> int:
    # The reader of our output went away (`studio info F | head`): nothing more to say.
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return EXIT_OK


def _internal_error(e: BaseException) -> int:
    print(f"studio: internal error ({type(e).__name__}: {e}); this is a bug.", file=sys.stderr)
    if os.environ.get("STUDIO_DEBUG"):
        traceback.print_exc()
    else:
        print("studio: run again with STUDIO_DEBUG=1 to see where it happened.", file=sys.stderr)
    return EXIT_BUG


if __name__ == "__main__":
    sys.exit(main())
