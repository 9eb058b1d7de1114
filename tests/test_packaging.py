"""What a person installs: the wheel carries every data file the studio reads, the PyInstaller
bundle builds and runs, and the desktop files (.desktop, AppStream metainfo, icon) are sound.

The bundle build (about 25 s and 260 MB here) runs wherever PyInstaller is installed (the `test`
extras install it, so CI proves the bundle builds); STUDIO_BUILD_BUNDLE=0 skips it and
STUDIO_BUILD_BUNDLE=1 makes a missing PyInstaller a failure instead of a skip.
"""

from __future__ import annotations

import configparser
import importlib.util
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from lxml import etree

from studio import __version__
from studio.preview.png import png_size
from tests.conftest import EXAMPLES, REPO
from tools import make_icon

PACKAGING = REPO / "packaging"


def data_files() -> list[str]:
    """Every file of the `studio` package that is not Python source: what it reads at run time."""
    root = REPO / "studio"
    return sorted(
        p.relative_to(REPO).as_posix()
        for p in root.rglob("*")
        if p.is_file() and p.suffix not in (".py", ".pyc") and "__pycache__" not in p.parts
    )


def test_the_source_tree_has_the_data_the_studio_reads() -> None:
    files = data_files()
    for needed in (
        "studio/data/eml.rng",
        "studio/data/face_model.json",
        "studio/data/hand_shapes.json",
        "studio/data/director_rules.json",
        "studio/data/hanim_skeleton.json",
        "studio/data/props.json",
        "studio/data/lexicon/verbs.json",
        "studio/data/motions/walk.motion.json",
        "studio/preview/shaders/body.vert.glsl",
    ):
        assert needed in files
    assert len([f for f in files if f.startswith("studio/data/motions/")]) >= 26


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> zipfile.ZipFile:
    """`pip wheel` of a copy of the project (so the build leaves nothing in the work tree)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, src / name)
    shutil.copytree(REPO / "studio", src / "studio", ignore=shutil.ignore_patterns("__pycache__"))
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "-q",
            "-w",
            str(tmp / "dist"),
            str(src),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    (path,) = (tmp / "dist").glob("vh_studio-*.whl")
    return zipfile.ZipFile(path)


def test_the_wheel_carries_every_data_file(wheel: zipfile.ZipFile) -> None:
    names = set(wheel.namelist())
    missing = [f for f in data_files() if f not in names]
    assert not missing, (
        f"not in the wheel (pyproject.toml [tool.setuptools.package-data]): {missing}"
    )


def test_the_wheel_installs_the_studio_command(wheel: zipfile.ZipFile) -> None:
    (entry_points,) = [n for n in wheel.namelist() if n.endswith(".dist-info/entry_points.txt")]
    parser = configparser.ConfigParser()
    parser.read_string(wheel.read(entry_points).decode())
    assert parser["console_scripts"]["studio"] == "studio.cli:main"
    (metadata,) = [n for n in wheel.namelist() if n.endswith(".dist-info/METADATA")]
    assert f"Version: {__version__}" in wheel.read(metadata).decode()


def test_the_desktop_entry_opens_eml_projects() -> None:
    parser = configparser.ConfigParser(interpolation=None)
    parser.optionxform = str  # type: ignore[assignment,method-assign]  # keys are case-sensitive
    parser.read(PACKAGING / "vh-studio.desktop", encoding="utf-8")
    entry = parser["Desktop Entry"]
    assert entry["Type"] == "Application"
    assert entry["Exec"] == "studio %f"
    assert entry["Icon"] == "studio"
    assert "application/x-eml-project" in entry["MimeType"].split(";")
    assert entry["Categories"].endswith(";") and entry["MimeType"].endswith(";")


def test_the_appstream_metainfo_describes_the_studio() -> None:
    root = etree.parse(str(PACKAGING / "io.github.vhstudio.Studio.metainfo.xml")).getroot()
    assert root.tag == "component" and root.get("type") == "desktop-application"
    assert root.findtext("id") == "io.github.vhstudio.Studio"
    assert root.findtext("name") and root.findtext("summary")
    assert root.find("description/p") is not None
    launchable = root.find("launchable")
    assert launchable is not None and launchable.get("type") == "desktop-id"
    assert launchable.text == "vh-studio.desktop"
    assert [b.text for b in root.iterfind("provides/binary")] == ["studio"]
    assert root.find("releases/release").get("version") == __version__  # type: ignore[union-attr]


@pytest.mark.skipif(shutil.which("appstreamcli") is None, reason="appstreamcli not installed")
def test_appstreamcli_accepts_the_metainfo() -> None:
    run = subprocess.run(
        [
            "appstreamcli",
            "validate",
            "--no-net",
            str(PACKAGING / "io.github.vhstudio.Studio.metainfo.xml"),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == 0, run.stdout + run.stderr


def test_the_icons_are_the_ones_tools_make_icon_draws() -> None:
    svg = PACKAGING / "icons" / "studio.svg"
    png = PACKAGING / "icons" / "studio-256.png"
    assert etree.parse(str(svg)).getroot().get("viewBox") == "0 0 256 256"
    assert svg.read_text(encoding="utf-8") == make_icon.svg()
    assert png_size(png.read_bytes()) == (256, 256)
    assert png.read_bytes() == make_icon.encode_rgba_png(make_icon.raster())


def test_the_icon_is_opaque_inside_and_clear_at_the_corners() -> None:
    pixels = make_icon.raster()
    assert pixels[0, 0, 3] == 0 and pixels[128, 128, 3] == 255
    assert len({tuple(p) for p in pixels[::8, ::8, :3].reshape(-1, 3)}) >= 5  # a picture


def _bundle_wanted() -> tuple[bool, str]:
    flag = os.environ.get("STUDIO_BUILD_BUNDLE")
    if flag == "0":
        return False, "STUDIO_BUILD_BUNDLE=0"
    if flag == "1":
        return True, ""
    if importlib.util.find_spec("PyInstaller") is None:
        return False, "PyInstaller is not installed (pip install -e '.[test]')"
    return True, ""


@pytest.mark.skipif(not _bundle_wanted()[0], reason=_bundle_wanted()[1])
def test_the_bundle_builds_and_runs(tmp_path: Path) -> None:
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "PyInstaller",
            "--noconfirm",
            "--log-level",
            "WARN",
            "--distpath",
            str(tmp_path / "dist"),
            "--workpath",
            str(tmp_path / "work"),
            str(PACKAGING / "studio.spec"),
        ],
        capture_output=True,
        text=True,
        timeout=1200,
        cwd=REPO,
    )
    assert run.returncode == 0, run.stderr[-4000:]
    studio = tmp_path / "dist" / "studio" / "studio"
    version = subprocess.run([str(studio), "--version"], capture_output=True, text=True, timeout=60)
    assert version.returncode == 0 and version.stdout.strip() == f"studio {__version__}"
    # The EML schema, motions, lexicon and shaders are read from inside the bundle.
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    for args in (
        ["info", str(EXAMPLES / "hello_world.eml")],
        ["validate", str(EXAMPLES / "walk_and_wave.eml")],
        ["compose", "John waved while he walked to the door.", "--no-speech", "-o", "c.eml"],
    ):
        done = subprocess.run(
            [str(studio), *args], capture_output=True, text=True, timeout=120, cwd=tmp_path, env=env
        )
        assert done.returncode == 0, (args, done.stderr)
    info = subprocess.run(
        [str(studio), "info", str(EXAMPLES / "hello_world.eml")], capture_output=True, text=True
    )
    assert "Hello world!" in info.stdout


def test_the_mime_type_names_eml_projects(tmp_path: Path) -> None:
    """The shared-mime-info package defines the type the desktop entry opens; the database
    tool (shared-mime-info, in debian-packages.txt) compiles it with *.eml and <eml> roots."""
    source = PACKAGING / "vh-studio-mime.xml"
    root = etree.parse(str(source)).getroot()
    ns = {"m": "http://www.freedesktop.org/standards/shared-mime-info"}
    (kind,) = root.findall("m:mime-type", ns)
    assert kind.get("type") == "application/x-eml-project"
    tool = shutil.which("update-mime-database")
    assert tool is not None, "update-mime-database (Debian shared-mime-info) is not installed"
    packages = tmp_path / "mime" / "packages"
    packages.mkdir(parents=True)
    shutil.copy(source, packages / source.name)
    run = subprocess.run([tool, str(tmp_path / "mime")], capture_output=True, text=True)
    assert run.returncode == 0 and "error" not in run.stderr.lower(), run.stderr
    globs = (tmp_path / "mime" / "globs2").read_text("utf-8")
    assert "application/x-eml-project:*.eml" in globs
    assert "application/x-eml-project" in (tmp_path / "mime" / "XMLnamespaces").read_text()
