"""Writes a sampled world as a web page that plays the scene in a browser, offline and from
`file://`: the world inline as X3D read by X3DOM (x3dom.js, from the npm package that
packaging/setup.sh installs), the speech and music as HTML5 <audio>, and the studio's player
script (`player.js`) that drives both on one clock. X3DOM ships under its MIT licence
(`x3dom-LICENSE.txt`, written beside it).

`web_page` returns the page and the files it needs in `NAME.files/` beside it.
"""

from __future__ import annotations

import html
import json
import os
import sys
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from studio import __version__
from studio.core.errors import UsageError
from studio.formats.world.records import World
from studio.formats.write.html.scene import x3dom_scene

X3DOM_VERSION = "1.8.3"
X3DOM_ENV = "STUDIO_X3DOM"
"""A folder holding x3dom.js and x3dom.css, used instead of the installed npm package."""
NPM_FOLDER = Path("share") / "studio" / "npm"
"""Where packaging/setup.sh installs the npm packages, under the environment's prefix."""
NOT_INSTALLED = "the web player is not installed: run packaging/setup.sh"


@dataclass
class WebPage:
    html: bytes
    beside: list[tuple[Path, bytes]] = field(default_factory=list)
    """Each file the page loads, where it goes (in `NAME.files/`), and its bytes."""


def x3dom_folder() -> Path:
    """The folder with x3dom.js and x3dom.css (UsageError, exit 2, when there is none)."""
    chosen = os.environ.get(X3DOM_ENV)
    folder = Path(chosen) if chosen else Path(sys.prefix) / NPM_FOLDER / "node_modules" / "x3dom"
    if not ((folder / "x3dom.js").is_file() and (folder / "x3dom.css").is_file()):
        raise UsageError(f"{NOT_INSTALLED} (no x3dom.js in {folder})")
    return folder


def _audio(
    world: World, world_folder: Path, files: str
) -> tuple[list[dict[str, object]], dict[str, Path]]:
    """The page's sounds (id, start, src) and the audio files to copy, by name in NAME.files."""
    sounds: list[dict[str, object]] = []
    copies: dict[str, Path] = {}
    for s in world.sounds:
        source = world_folder / s.url
        name = f"audio/{s.ident}{source.suffix}"
        copies[name] = source
        sounds.append({"id": f"audio_{s.ident}", "start_s": s.start_s, "src": f"{files}/{name}"})
    return sounds, copies


_STYLE = """\
html, body { margin: 0; height: 100%; overflow: hidden; background: #334d80; }
x3d { display: block; width: 100%; height: 100%; border: none; }
#studio-controls { position: fixed; left: 0; right: 0; bottom: 0; display: flex; gap: 0.6em;
  align-items: center; padding: 0.4em 0.8em; background: rgba(0, 0, 0, 0.55); color: #fff;
  font: 14px sans-serif; }
#studio-controls.studio-hidden { display: none; }
#studio-time { flex: 1; }
#studio-play { min-width: 5em; }
"""


def _page(world: World, files: str, sounds: list[dict[str, object]]) -> str:
    title = html.escape(world.title or "Studio scene")
    scene = x3dom_scene(world)
    cuts = [{"start_s": b.start_s, "end_s": b.end_s, "viewpoint": b.viewpoint} for b in scene.binds]
    data = json.dumps(
        {
            "duration_s": world.duration_s,
            "sounds": sounds,
            "cuts": cuts,
            "first_viewpoint": scene.first_viewpoint,
        }
    ).replace("</", "<\\/")
    audio = "\n".join(
        f'<audio id="{s["id"]}" src="{html.escape(str(s["src"]))}" preload="auto"></audio>'
        for s in sounds
    )
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="generator" content="studio {__version__}">
<title>{title}</title>
<link rel="stylesheet" href="{files}/x3dom.css">
<style>
{_STYLE}</style>
<script src="{files}/x3dom.js"></script>
</head>
<body>
<x3d showStat="false" showLog="false">
{scene.text}</x3d>
{audio}
<div id="studio-controls">
<button id="studio-play" type="button">Play</button>
<input id="studio-time" type="range" min="0" step="0.01" value="0" aria-label="time">
<span id="studio-clock"></span>
</div>
<script type="application/json" id="studio-data">{data}</script>
<script src="{files}/player.js"></script>
</body>
</html>
"""


def web_page(world: World, world_folder: Path, out: Path) -> WebPage:
    """The page for `out` (OUT.html) and what it loads from `OUT.files/`; the world's sound
    urls are relative to `world_folder`."""
    folder = x3dom_folder()
    files = f"{out.stem}.files"
    sounds, copies = _audio(world, world_folder, files)
    page = WebPage(_page(world, files, sounds).encode("utf-8"))
    base = out.parent / files
    here = resources.files(__package__)
    page.beside += [
        (base / "x3dom.js", (folder / "x3dom.js").read_bytes()),
        (base / "x3dom.css", (folder / "x3dom.css").read_bytes()),
        (base / "x3dom-LICENSE.txt", here.joinpath("x3dom-LICENSE.txt").read_bytes()),
        (base / "player.js", here.joinpath("player.js").read_bytes()),
    ]
    page.beside += [(base / name, source.read_bytes()) for name, source in copies.items()]
    return page
