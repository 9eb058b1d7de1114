"""The web page export (issue 15): `studio export --html` writes a page that plays the scene
with X3DOM from `file://`, offline. Every example's page is opened in headless Chromium at two
times (`#t=SECONDS`): no console message, the frames differ where the figure moves, and the
figure stands where `studio render` draws it at the same time (bounding boxes within 10 %)."""

from __future__ import annotations

import base64
import contextlib
import json
import os
import re
import select
import shutil
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PySide6.QtGui import QImage

from studio.cli import main
from studio.formats.write.html import NOT_INSTALLED, X3DOM_ENV, x3dom_folder
from studio.pipeline.spoken import evaluator_for, load_spoken
from tests.formats.test_vrml_export import EXAMPLES

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
W, H = 480, 360
BOX_TOLERANCE = 0.10
"""Each edge of the figure's box, as a fraction of the frame's width or height."""


def installed() -> bool:
    try:
        x3dom_folder()
    except Exception:
        return False
    return True


needs_browser = pytest.mark.skipif(
    CHROMIUM is None or not installed(),
    reason="chromium or X3DOM not installed (packaging/setup.sh installs both)",
)


def export_page(project: Path, out: Path) -> Path:
    assert main(["export", str(project), "--html", str(out)]) == 0
    return out


def read_image(path: Path) -> np.ndarray:
    """RGB pixels (H, W, 3) of a PNG, as ints."""
    image = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB888)
    assert not image.isNull(), path
    w, h = image.width(), image.height()
    rows = np.frombuffer(image.constBits(), np.uint8).reshape(h, image.bytesPerLine())
    return rows[:, : w * 3].reshape(h, w, 3).astype(np.int64)


class Browser:
    """One headless Chromium; `open` loads a page, `shoot` takes its picture."""

    def __init__(self, chromium: str, profile: Path, width: int, height: int) -> None:
        to_browser = os.pipe()
        from_browser = os.pipe()
        keep = (os.dup(to_browser[0]), os.dup(from_browser[1]))  # numbers above 4 for the child

        def fds() -> None:
            os.dup2(keep[0], 3)
            os.dup2(keep[1], 4)

        self.process = subprocess.Popen(
            [
                chromium,
                "--headless=new",
                "--no-sandbox",
                "--enable-unsafe-swiftshader",
                "--use-angle=swiftshader",
                "--remote-debugging-pipe",
                "--mute-audio",
                "--host-resolver-rules=MAP * ~NOTFOUND",
                f"--user-data-dir={profile}",
                f"--window-size={width},{height}",
                "about:blank",
            ],
            pass_fds=(3, 4, *keep),  # made in the child by fds()
            preexec_fn=fds,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for fd in (*keep, to_browser[0], from_browser[1]):
            os.close(fd)
        self.write, self.read = to_browser[1], from_browser[0]
        self.buffer = b""
        self.next_id = 0
        self.events: list[dict[str, Any]] = []
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)[
            "sessionId"
        ]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable", session=True)
        self.call(
            "Emulation.setDeviceMetricsOverride",
            session=True,
            width=width,
            height=height,
            deviceScaleFactor=1,
            mobile=False,
        )

    def _message(self, timeout_s: float) -> dict[str, Any]:
        end = time.monotonic() + timeout_s
        while b"\0" not in self.buffer:
            left = end - time.monotonic()
            if left <= 0 or not select.select([self.read], [], [], left)[0]:
                raise TimeoutError("Chromium did not answer")
            chunk = os.read(self.read, 1 << 20)
            if not chunk:
                raise EOFError("Chromium closed the pipe")
            self.buffer += chunk
        line, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(line)

    def call(self, method: str, session: bool = False, timeout_s: float = 60, **params: Any) -> Any:
        self.next_id += 1
        message: dict[str, Any] = {"id": self.next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = self.session
        os.write(self.write, json.dumps(message).encode() + b"\0")
        while True:
            answer = self._message(timeout_s)
            if answer.get("id") == self.next_id:
                if "error" in answer:
                    raise RuntimeError(f"{method}: {answer['error']}")
                return answer.get("result", {})
            self.events.append(answer)

    def evaluate(self, expression: str) -> Any:
        result = self.call(
            "Runtime.evaluate",
            session=True,
            expression=expression,
            awaitPromise=True,
            returnByValue=True,
        )
        return result["result"].get("value")

    def wait_for(self, expression: str, timeout_s: float = 60) -> None:
        end = time.monotonic() + timeout_s
        while not self.evaluate(expression):
            if time.monotonic() > end:
                raise TimeoutError(f"the page never had {expression}")
            time.sleep(0.1)

    def console(self) -> list[str]:
        """What the page has said on its console, thrown or failed to load, since last asked."""
        said = []
        for e in self.events:
            params = e.get("params", {})
            if e.get("method") == "Runtime.consoleAPICalled":
                said.append(
                    " ".join(str(a.get("value", a.get("description"))) for a in params["args"])
                )
            elif e.get("method") == "Runtime.exceptionThrown":
                said.append(str(params["exceptionDetails"].get("exception", {}).get("description")))
            elif e.get("method") == "Log.entryAdded":
                said.append(params["entry"]["text"])
        self.events.clear()
        return said

    def open(self, url: str) -> None:
        self.call("Page.navigate", session=True, url=url)
        self.wait_for(
            "document.readyState === 'complete' && "
            "document.body && document.body.getAttribute('data-studio-ready') === 'true'"
        )

    def seek(self, t: float) -> None:
        self.evaluate(f"location.hash = '#t={t:g}'")
        self.wait_for(f"document.body.getAttribute('data-studio-time') === '{t:.3f}'")

    def shoot(self, out: Path) -> Path:
        # two frames for X3DOM to draw what the player set
        self.evaluate(
            "new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => requestAnimationFrame(r))))"
        )
        data = self.call("Page.captureScreenshot", session=True, format="png")["data"]
        out.write_bytes(base64.b64decode(data))
        return out

    def close(self) -> None:
        with contextlib.suppress(TimeoutError, EOFError, RuntimeError, OSError):
            self.call("Browser.close", timeout_s=10)
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        os.close(self.write)
        os.close(self.read)


def render(project: Path, t: float, out: Path) -> np.ndarray:
    assert (
        main(["render", str(project), "--time", f"{t:g}", "-o", str(out), "--size", f"{W}x{H}"])
        == 0
    )
    return read_image(out)


def figure_mask(image: np.ndarray) -> np.ndarray:
    """The pixels of the figures: coloured (clothes, skin, hair: saturation above 0.2) and
    unlike the sky along the frame's top; the floor's checks and the sky are grey or pale
    whatever the lights do to them. Eroded by a 3 x 3 square (anti-aliased edges are thin)."""
    rgb = image[..., :3].astype(np.float64)
    high, low = rgb.max(axis=-1), rgb.min(axis=-1)
    saturation = (high - low) / np.maximum(high, 1.0)
    sky = rgb[0].mean(axis=0)
    figure = (saturation > 0.2) & (np.abs(rgb - sky).sum(axis=-1) > 40)
    h, w = figure.shape
    inner = np.zeros_like(figure)
    inner[1:-1, 1:-1] = np.logical_and.reduce(
        [figure[1 + dy : h - 1 + dy, 1 + dx : w - 1 + dx] for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
    )
    return inner


def figure_box(image: np.ndarray) -> np.ndarray:
    """(left, top, right, bottom) of the figure pixels, as fractions of the frame."""
    ys, xs = np.nonzero(figure_mask(image))
    assert len(xs) > 200, "no figure in the frame"
    h, w = image.shape[:2]
    return np.array([xs.min() / w, ys.min() / h, (xs.max() + 1) / w, (ys.max() + 1) / h])


def page_duration_s(page: Path) -> float:
    data = re.search(r'id="studio-data">(.*?)</script>', page.read_text("utf-8"), re.S)
    assert data is not None
    return float(json.loads(data.group(1))["duration_s"])


@pytest.fixture(scope="module")
def examples(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The example projects copied (with their assets) into a folder of the test's own."""
    folder = tmp_path_factory.mktemp("examples")
    for item in EXAMPLES.iterdir():
        if item.suffix == ".eml":
            shutil.copyfile(item, folder / item.name)
        elif item.is_dir() and item.name.endswith(".assets"):
            shutil.copytree(item, folder / item.name)
    return folder


def test_the_page_loads_only_files_written_beside_it(examples: Path) -> None:
    page = export_page(examples / "dialogue.eml", examples / "dialogue.html")
    text = page.read_text("utf-8")
    used = re.findall(r'(?:src|href)="([^"]+)"', text)
    assert {"dialogue.files/x3dom.js", "dialogue.files/player.js"} <= set(used)
    assert not any(re.match(r"[a-z]+://", u) for u in used)
    for url in used:
        assert (page.parent / url).is_file(), url
    audio = [u for u in used if u.startswith("dialogue.files/audio/")]
    assert len(audio) >= 4  # every line of speech, and the music
    assert "<HAnim" not in text and "<Transform" in text  # X3DOM has no H-Anim nodes
    assert "TimeSensor" not in text  # the player is the clock


def test_without_the_web_player_the_export_says_how_to_install_it(
    examples: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv(X3DOM_ENV, str(tmp_path / "nowhere"))
    code = main(["export", str(examples / "hello_world.eml"), "--html", str(tmp_path / "h.html")])
    assert code == 2
    assert NOT_INSTALLED in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def moving_times(project: Path) -> tuple[float, float, bool]:
    """Two times at which the figures' joints stand farthest apart (the engine's poses), and
    whether the bodies move at all (in a dialogue only the faces may)."""
    result, _, schedule = load_spoken(str(project))
    ev = evaluator_for(result, schedule)
    times = np.linspace(0.1, 0.9, 9) * schedule.duration_s
    joints = []
    for c in result.project.characters:
        pose = ev.pose(c.id, times)
        joints.append(
            pose.skeleton.global_transforms(pose.rotations, pose.root_translation).joint_positions
        )
    where = np.concatenate(joints, axis=1)  # (T, all joints, 3)
    apart = np.linalg.norm(where[:, None] - where[None, :], axis=-1).max(axis=-1)
    if apart.max() < 0.02:  # the faces move: when the speech is
        return round(0.3 * schedule.duration_s, 2), round(0.7 * schedule.duration_s, 2), False
    a, b = sorted(np.unravel_index(int(np.argmax(apart)), apart.shape))
    return round(float(times[a]), 2), round(float(times[b]), 2), True


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Browser]:
    assert CHROMIUM is not None
    b = Browser(CHROMIUM, tmp_path_factory.mktemp("chromium-profile"), W, H)
    yield b
    b.close()


@needs_browser
@pytest.mark.parametrize("name", sorted(p.stem for p in EXAMPLES.glob("*.eml")))
def test_chromium_plays_every_example_page_as_the_studio_renders_it(
    name: str, examples: Path, tmp_path: Path, browser: Browser
) -> None:
    project = examples / f"{name}.eml"
    page = export_page(project, tmp_path / f"{name}.html")
    *times, bodies_move = moving_times(project)
    browser.open(f"{page.as_uri()}#t={times[0]:g}")
    shots = []
    for i, t in enumerate(times):
        if i:
            browser.seek(t)
        shot = read_image(browser.shoot(tmp_path / f"page{i}.png"))
        expected = figure_box(render(project, t, tmp_path / f"render{i}.png"))
        box = figure_box(shot)
        assert np.abs(box - expected).max() < BOX_TOLERANCE, (
            f"{name} at {t} s: the page's figure box {box.round(3)}, the render's"
            f" {expected.round(3)}"
        )
        shots.append(shot)
    assert browser.console() == [], f"{name}: the page's console"
    changed = np.abs(shots[0] - shots[1]).max(axis=-1) > 24
    on_figure = figure_mask(shots[0]) | figure_mask(shots[1])
    moved = (changed & on_figure).sum()
    assert moved > (200 if bodies_move else 10), f"{name}: nothing moves between {times}"


def click(browser: Browser, selector: str) -> None:
    """A real mouse click (a user gesture, which a browser wants before it plays sound)."""
    x, y = browser.evaluate(
        f"(function () {{ var r = document.querySelector('{selector}').getBoundingClientRect();"
        " return [r.x + r.width / 2, r.y + r.height / 2]; })()"
    )
    for kind in ("mousePressed", "mouseReleased"):
        browser.call(
            "Input.dispatchMouseEvent",
            session=True,
            type=kind,
            x=x,
            y=y,
            button="left",
            clickCount=1,
        )


@needs_browser
def test_play_runs_the_clock_with_the_speech_and_pause_stops_both(
    examples: Path, tmp_path: Path, browser: Browser
) -> None:
    page = export_page(examples / "dialogue.eml", tmp_path / "dialogue.html")
    browser.open(page.as_uri())
    assert browser.evaluate("studioPlayer.time()") == 0
    first = json.loads(browser.evaluate("document.getElementById('studio-data').textContent"))
    speech = first["sounds"][0]
    click(browser, "#studio-play")
    # Asked inside the page: once the player has drawn a frame (and synced its audio) 0.2 s
    # into the first line, wait (on a loaded machine, a while) for its audio to be playing.
    end = speech["start_s"] + 1.0
    t, paused, audio_time = browser.evaluate(
        f"new Promise(function (done) {{ var a = document.getElementById('{speech['id']}');"
        " (function check() { var t ="
        " parseFloat(document.body.getAttribute('data-studio-time') || '0');"
        f" if ((t > {speech['start_s'] + 0.2} && !a.paused) || t > {end}) {{"
        " done([t, a.paused, a.currentTime]); } else { setTimeout(check, 20); } })(); })"
    )
    assert not paused, f"the speech is silent at {t} s"
    assert abs(audio_time - (t - speech["start_s"])) < 0.3  # on the page's clock
    assert browser.evaluate("document.getElementById('studio-play').textContent") == "Pause"
    click(browser, "#studio-play")
    stopped = browser.evaluate("studioPlayer.time()")
    time.sleep(0.5)
    assert browser.evaluate("studioPlayer.time()") == stopped
    assert browser.evaluate(f"document.getElementById('{speech['id']}').paused")
    shown = float(browser.evaluate("document.body.getAttribute('data-studio-time')"))
    assert abs(shown - stopped) < 0.05
    assert float(browser.evaluate("document.getElementById('studio-time').value")) == pytest.approx(
        stopped, abs=0.01
    )
    assert browser.console() == []
