"""Timeline benchmark (`python -m benchmarks.timeline`): 10,000 clips on 40 lanes.

Building the view (goal < 0.5 s), a full repaint of it and each update while dragging a clip
(goal < 16 ms each), and the main window's appearance time from launch (goal < 1.5 s), each
beside a baseline measured in the same run: a naive QGraphicsScene with one rect and one text
item per clip (built, repainted, dragged), and a bare QMainWindow started the same way. Then
releasing a drag, a trim and an undo on the same 10,000 clips (with 500 relations), solved and
redrawn incrementally beside the full path (every time solved afresh, every conflict swept,
every lane filled again) in the same run (goal <= 50 ms each). Then speech lanes of synthesised
lines: repainting them with their waveforms drawn afresh beside the same lanes with words only
(goal < 16 ms), and building the waveform envelopes.
"""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

from PySide6.QtCore import QRectF
from PySide6.QtGui import QImage, QPainter
from PySide6.QtWidgets import QApplication, QGraphicsScene, QGraphicsView

from studio.core.time import TimeExpr
from studio.model.content import AnimationContent, SpeechContent
from studio.model.markup import Markup
from studio.model.project import Character, Clip, Project, character_tracks

N_CLIPS, N_CHARACTERS = 10_000, 4  # 4 characters x 10 tracks = 40 lanes (+ headers, scene)
N_LINES = 40  # speech lines, 10 per character
SIZE = (1600, 900)
GOAL_MS, BUILD_GOAL_S, LAUNCH_GOAL_S = 16.0, 0.5, 1.0  # issue 19: the window visible within 1 s
EDIT_GOAL_MS = 50.0  # releasing a drag, a trim or an undo
RELATION_EVERY = 20  # every 20th clip of a lane precedes the next one: 500 relations
SENTENCES = (
    "Good morning, and welcome to the studio.",
    "The light falls across the stage as she turns to the window.",
    "Nobody expected the storm to arrive so early this year.",
    "Could you hand me the map before we lose the trail?",
    "We will meet again at the bridge when the bells ring twice.",
)


def big_project() -> Project:
    p = Project(title="Benchmark")
    for i in range(N_CHARACTERS):
        p.insert_character(i, Character(f"ch{i}", f"Character {i}"), character_tracks(f"ch{i}"))
    lanes = [t for t in p.tracks if not t.kind.holds_keys][:40]
    per_lane = N_CLIPS // len(lanes) + 1
    n = 0
    for lane_index, track in enumerate(lanes):
        for k in range(per_lane):
            if n >= N_CLIPS or track.kind.value not in (
                "body",
                "gesture",
                "camera",
                "light",
                "music",
            ):
                break
            content = AnimationContent("walk") if track.kind.value == "body" else None
            if content is None:
                continue
            track.clips.append(Clip(f"c{n}", TimeExpr.at(k * 1.0 + lane_index * 0.1), content, 0.8))
            n += 1
    # Fill the rest onto body lanes so the count is exact.
    body = [t for t in p.tracks if t.kind.value == "body"]
    while n < N_CLIPS:
        t = body[n % len(body)]
        t.clips.append(
            Clip(f"c{n}", TimeExpr.at(len(t.clips) * 1.0), AnimationContent("walk"), 0.8)
        )
        n += 1
    return p


def edit_project() -> Project:
    """big_project with relations: every RELATION_EVERY-th clip of a lane precedes the next."""
    from studio.model.allen import AllenRelation
    from studio.model.project import Relation

    p = big_project()
    for track in p.tracks:
        for k in range(0, len(track.clips) - 1, RELATION_EVERY):
            a, b = track.clips[k].id, track.clips[k + 1].id
            p.relations.append(Relation(a, b, AllenRelation.PRECEDES))
    return p


def edit_figures(app: QApplication) -> tuple[list[str], bool]:
    """Releasing a drag (its partner pushed to keep `precedes`), a trim and an undo: each
    incremental beside the full path, on one view, in the same run; and whether the goal held."""
    from studio.model.schedule_cache import full_solves
    from studio.timeline.view import TimelineView
    from studio.ui.session import Session

    project = edit_project()
    session = Session(project)
    view = TimelineView(session)
    view.resize(*SIZE)
    view.show()
    full = [False]
    session.changed.connect(lambda _c: view.rebuild_all() if full[0] else view.rebuild())
    track = project.tracks[0]
    # The later clip of a relation, dragged back: the earlier one is pushed back to keep
    # `precedes`, and no clip comes to overlap another (a lane stacking rows is laid out anew).
    middle = len(track.clips) // 2 // RELATION_EVERY * RELATION_EVERY
    dragged, trimmed = track.clips[middle + 1].id, track.clips[middle + 5].id
    at_s = session.schedule.clip_ranges[dragged].start_s
    view.view_box.setXRange(at_s - 10.0, at_s + 15.0, padding=0)  # snaps within 0.1 s
    app.processEvents()

    def release(clip_id: str, part: str, delta_s: float) -> float:
        view.start_drag(clip_id, part)
        view.update_drag(delta_s)
        t0 = time.perf_counter()
        assert view.finish_drag(), session.last_error
        return (time.perf_counter() - t0) * 1000

    def undo() -> float:
        t0 = time.perf_counter()
        session.stack.undo()
        return (time.perf_counter() - t0) * 1000

    def measure() -> tuple[float, float, float]:
        drags, trims, undos = [], [], []
        for _ in range(5):
            drags.append(release(dragged, "move", -0.3))
            app.processEvents()
            undos.append(undo())
            app.processEvents()
            trims.append(release(trimmed, "end", -0.2))
            app.processEvents()
            undo()
            app.processEvents()
        return tuple(statistics.median(x) for x in (drags, trims, undos))  # type: ignore[return-value]

    measure()  # warm: the caches a first edit builds
    fast = measure()
    full[0] = True
    with full_solves():
        slow = measure()
    view.close()
    lines = [
        f"edits: {N_CLIPS} clips, {len(project.relations)} relations"
        f" (incremental; full solve + rebuild of every lane, same run)"
    ]
    for label, a, b in zip(("drag release", "trim release", "undo"), fast, slow, strict=True):
        lines.append(
            f"  {label:17s} {a:7.1f} ms  (full {b:7.1f} ms)  goal <= {EDIT_GOAL_MS:.0f} ms"
        )
    return lines, all(x <= EDIT_GOAL_MS for x in fast)


def speech_project() -> Project:
    """N_LINES spoken lines, one after another on each character's speech lane."""
    p = Project(title="Speech benchmark")
    for i in range(N_CHARACTERS):
        p.insert_character(i, Character(f"ch{i}", f"Character {i}"), character_tracks(f"ch{i}"))
    for n in range(N_LINES):
        who, k = n % N_CHARACTERS, n // N_CHARACTERS
        text = f"{SENTENCES[n % len(SENTENCES)]} Line {n + 1}."
        content = SpeechContent(Markup.plain(text))
        p.track(f"ch{who}/speech").clips.append(
            Clip(f"s{n}", TimeExpr.at(k * 6.0 + who * 1.5), content)
        )
    return p


def timed(fn: Callable[[], object], repeat: int = 7) -> float:
    """Median milliseconds."""
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        samples.append((time.perf_counter() - t0) * 1000)
    return statistics.median(samples)


def render(view: QGraphicsView) -> None:
    image = QImage(*SIZE, QImage.Format.Format_ARGB32_Premultiplied)
    painter = QPainter(image)
    view.render(painter)
    painter.end()


def naive_view(project: Project) -> tuple[QGraphicsView, Callable[[float], None]]:
    scene = QGraphicsScene()
    scene.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
    items = []
    for row, track in enumerate(project.tracks):
        for clip in track.clips:
            x = float(clip.start.offset_s) * 50
            items.append(scene.addRect(QRectF(x, row * 20, (clip.duration_s or 1) * 50, 16)))
            scene.addSimpleText(clip.name).setPos(x, row * 20)
    view = QGraphicsView(scene)
    view.keep = scene  # type: ignore[attr-defined]  # the view does not own its scene
    view.resize(*SIZE)
    view.fitInView(scene.itemsBoundingRect())
    view.show()

    def drag(dx: float) -> None:
        items[0].setPos(dx * 50, 0)
        QApplication.processEvents()

    return view, drag


def scrolled(view: QGraphicsView, x0: float, x1: float) -> Callable[[], None]:
    """A repaint after each scroll by a pixel: no lane can reuse the image of its last paint."""
    nudge = iter(range(1, 10_000))

    def scrolled_render() -> None:
        dx = next(nudge) % 2 * view.view_box.viewPixelSize()[0]  # type: ignore[attr-defined]
        view.view_box.setXRange(x0 + dx, x1 + dx, padding=0)  # type: ignore[attr-defined]
        render(view)

    return scrolled_render


def speech_figures(app: QApplication) -> list[str]:
    """The speech lanes' repaint with waveforms beside words only, and the envelopes' build."""
    from studio.speech.project_speech import speak_project
    from studio.speech.synthesis import available_engine
    from studio.timeline.view import TimelineView
    from studio.timeline.waveform import WaveformStore
    from studio.ui.session import Session

    if available_engine() is None:
        return ["speech lanes: no speech engine here: waveforms not measured"]
    with tempfile.TemporaryDirectory() as cache:
        os.environ["XDG_CACHE_HOME"] = cache  # a cold speech cache, never the user's
        project = speech_project()
        t0 = time.perf_counter()
        speak_project(project)  # all lines at once (the session would speak long ones later)
        speak_s = time.perf_counter() - t0
        session = Session(project)
        speech = session.speech
        assert speech is not None and not speech.pending
        audio = {cid: (r.samples, r.sample_rate) for cid, r in speech.results.items()}
        seconds = sum(len(a) / rate for a, rate in audio.values() if rate)
        build = timed(lambda: WaveformStore().update(audio))
        view = TimelineView(session)
        view.resize(*SIZE)
        view.show()
        app.processEvents()
        lines = [
            f"speech lanes: {N_LINES} synthesised lines ({seconds:.0f} s of audio) on "
            f"{N_CHARACTERS} lanes, spoken in {speak_s:.2f} s (cold cache)",
            f"  waveform envelopes built in {build:.2f} ms (all {N_LINES} lines, once each)",
        ]
        whole = (0.0, session.schedule.duration_s)
        for label, (x0, x1) in (("whole project", whole), ("5 s in view", (10.0, 15.0))):
            view.view_box.setXRange(x0, x1, padding=0)
            waves = timed(scrolled(view, x0, x1))
            view.show_waveforms = False
            words = timed(scrolled(view, x0, x1))
            view.show_waveforms = True
            lines.append(
                f"  repaint after a scroll, {label:13s} {waves:6.2f} ms with waveforms"
                f"  (words only {words:6.2f} ms)  goal < {GOAL_MS:.0f} ms"
            )
        view.close()
        return lines


def main() -> int:
    app = QApplication.instance() or QApplication(sys.argv[:1])
    from studio.engine.registration import find_conflicts
    from studio.timeline.view import TimelineView
    from studio.ui.session import Session

    project = big_project()
    session = Session(project)
    t0 = time.perf_counter()
    view = TimelineView(session)
    build_ms = (time.perf_counter() - t0) * 1000
    t0 = time.perf_counter()
    find_conflicts(project, session.library, session.schedule)
    conflicts_ms = (time.perf_counter() - t0) * 1000
    view.resize(*SIZE)
    view.show()
    app.processEvents()
    n_lanes = sum(1 for lane in view.lanes if lane.track_id)
    repaint = timed(lambda: render(view))
    (x0, x1) = view.view_box.viewRange()[0]
    after_scroll = timed(scrolled(view, x0, x1))
    view.view_box.setXRange(x0, x1, padding=0)
    clip = project.tracks[0].clips[len(project.tracks[0].clips) // 2].id
    view.start_drag(clip, "move")
    step = iter(range(10_000))

    def drag_update() -> None:
        view.update_drag(0.01 * next(step))
        app.processEvents()

    drag_ms = timed(drag_update, 30)
    t0 = time.perf_counter()
    view.finish_drag()
    release_ms = (time.perf_counter() - t0) * 1000
    t0 = time.perf_counter()
    naive, naive_drag = naive_view(project)
    naive_build_ms = (time.perf_counter() - t0) * 1000
    app.processEvents()
    naive_repaint = timed(lambda: render(naive), 3)
    naive_step = iter(range(10_000))
    naive_drag_ms = timed(lambda: naive_drag(0.01 * next(naive_step)), 10)
    launch, bare = launch_time(studio=True), launch_time(studio=False)
    print(
        f"timeline: {N_CLIPS} clips on {n_lanes} track lanes ({len(view.lanes)} rows), {SIZE[0]}x{SIZE[1]}"
    )
    print(
        f"  build             {build_ms:7.0f} ms  (naive scene {naive_build_ms:7.0f} ms)  goal < {BUILD_GOAL_S * 1000:.0f} ms"
    )
    print(
        f"    of which the registration conflicts (find_conflicts) {conflicts_ms:.0f} ms; release (solve_move + push, no lane refreshed) {release_ms:.0f} ms"
    )
    print(
        f"  full repaint      {repaint:7.2f} ms  (naive scene {naive_repaint:7.2f} ms)  goal < {GOAL_MS:.0f} ms"
    )
    print(f"  after a scroll    {after_scroll:7.2f} ms  (repaint with every lane drawn afresh)")
    print(
        f"  drag update       {drag_ms:7.2f} ms  (naive scene {naive_drag_ms:7.2f} ms)  goal < {GOAL_MS:.0f} ms"
    )
    print(
        f"  window appears in {launch:7.2f} s   (bare QMainWindow {bare:5.2f} s)  goal < {LAUNCH_GOAL_S} s"
    )
    edits, edits_ok = edit_figures(app)
    for line in edits:
        print(line)
    ok = (
        build_ms < BUILD_GOAL_S * 1000
        and repaint < GOAL_MS
        and drag_ms < GOAL_MS
        and launch < LAUNCH_GOAL_S
        and edits_ok
    )
    print("  all goals met" if ok else "  GOAL MISSED")
    for line in speech_figures(app):
        print(line)
    return 0


LAUNCH = """
import os, sys, tempfile, time
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QApplication, QMainWindow
app = QApplication(sys.argv[:1])
QSettings.setDefaultFormat(QSettings.Format.IniFormat)
for _form in (QSettings.Format.NativeFormat, QSettings.Format.IniFormat):
    QSettings.setPath(_form, QSettings.Scope.UserScope, tempfile.mkdtemp())
if {studio}:
    from studio.ui.app import start_window
    w = start_window(None)
else:
    w = QMainWindow(); w.show()
app.processEvents()
w.grab()
print("shown", flush=True)
"""


def launch_time(studio: bool) -> float:
    """Seconds from starting a Python process until its window has been painted."""
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-c", LAUNCH.format(studio=studio)],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "shown" in out.stdout, out.stderr
    return time.perf_counter() - t0


if __name__ == "__main__":
    sys.exit(main())
