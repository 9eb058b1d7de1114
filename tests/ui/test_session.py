"""The session: commands enter the project once, undo and redo through the Qt stack."""

from __future__ import annotations

import pytest
from pytestqt.qtbot import QtBot

from studio.core.time import TimeExpr
from studio.edit import Change, Command, InsertClip, SetTitle
from studio.formats.eml.writer import to_bytes
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project, character_tracks
from studio.ui.jobs import BackgroundJob
from studio.ui.session import Session

pytestmark = pytest.mark.gui


def one_actor() -> Project:
    p = Project(title="Solo")
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    return p


class Counting(Command):
    def __init__(self) -> None:
        self.done = 0

    @property
    def label(self) -> str:
        return "count"

    def do(self, project: Project) -> Change:
        self.done += 1
        return Change(head=True)

    def undo(self, project: Project) -> Change:
        self.done -= 1
        return Change(head=True)


def test_push_does_the_command_exactly_once(qtbot: QtBot) -> None:
    s = Session(one_actor())
    seen: list[Change] = []
    s.changed.connect(seen.append)
    command = Counting()
    assert s.push(command)
    assert command.done == 1 and len(seen) == 1
    s.stack.undo()
    assert command.done == 0
    s.stack.redo()
    assert command.done == 1 and len(seen) == 3


def test_undo_and_redo_restore_the_document(qtbot: QtBot) -> None:
    s = Session(one_actor())
    before = to_bytes(s.project)
    clip = Clip("c1", TimeExpr.at(0.5), AnimationContent("walk"), 1.2)
    assert s.push(InsertClip("john/lower_body", clip))
    after = to_bytes(s.project)
    assert after != before
    assert s.stack.undoText() == "Add walk to John's legs"
    s.stack.undo()
    assert to_bytes(s.project) == before
    s.stack.redo()
    assert to_bytes(s.project) == after


def test_a_refused_edit_changes_nothing_and_says_why(qtbot: QtBot) -> None:
    s = Session(one_actor())
    reasons: list[str] = []
    s.refused.connect(reasons.append)
    before = to_bytes(s.project)
    assert not s.push(SetTitle(""))
    assert to_bytes(s.project) == before
    assert s.stack.count() == 0
    assert reasons and "empty" in reasons[0]


def test_background_job_reports_on_the_gui_thread(qtbot: QtBot) -> None:
    job = BackgroundJob("sum", lambda: sum(range(10)))
    with qtbot.waitSignal(job.done, timeout=5000) as blocker:
        job.start()
    assert blocker.args == [45]


def test_a_cancelled_job_drops_its_result(qtbot: QtBot) -> None:
    import threading

    gate = threading.Event()
    job = BackgroundJob("slow", lambda: gate.wait(5))
    results: list[object] = []
    job.done.connect(results.append)
    with qtbot.waitSignal(job.cancelled, timeout=1000):
        job.start()
        job.cancel()
    gate.set()
    qtbot.wait(100)
    assert results == [] and not job.running
