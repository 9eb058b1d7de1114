"""The director panel as a user meets it: rules edited in the table become the project's saved
override and change what Direct chooses (undo gives the default back); bad values are refused
with a message; the plots show what the director sees, with a playhead that follows."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractSpinBox,
    QApplication,
    QComboBox,
    QDoubleSpinBox,
    QLineEdit,
    QTreeWidget,
    QWidget,
)
from pytestqt.qtbot import QtBot

from studio.director.emotion import EmotionTimeline, project_emotion_keys
from studio.director.poi import sample_points
from studio.director.rules import META_KEY, rules_for
from studio.formats import eml
from studio.model.content import CameraShotContent, LightContent
from studio.model.kinds import CameraAngle, LightRole, TrackKind
from studio.model.project import EmotionKey
from studio.model.schedule import resolve
from studio.ui.director_panel import DirectorPanel
from studio.ui.director_rules import ROW_ROLE
from studio.ui.session import Session
from tests.conftest import EXAMPLES

pytestmark = pytest.mark.gui

ANGER_S = 8.5
"""In projects_example/director.eml Mary is angry here (a low-angle shot by default)."""


@pytest.fixture
def session() -> Session:
    return Session(eml.read(EXAMPLES / "director.eml").project, EXAMPLES / "director.eml")


@pytest.fixture
def panel(qtbot: QtBot, session: Session) -> DirectorPanel:
    p = DirectorPanel(session)
    qtbot.addWidget(p)
    p.show()
    p.tabs.setCurrentWidget(p.rules_editor)
    return p


def override(session: Session) -> dict[str, object] | None:
    text = session.project.meta.get(META_KEY)
    return None if text is None else dict(json.loads(text))


def shot_at(session: Session, t: float) -> CameraShotContent:
    for clip in session.project.track(TrackKind.CAMERA.value).clips:
        span = session.schedule.clip_ranges[clip.id]
        if span.start_s <= t < span.end_s and isinstance(clip.content, CameraShotContent):
            return clip.content
    raise AssertionError(f"no shot at {t}")


def key_light_at(session: Session, t: float) -> LightContent:
    for clip in session.project.track(TrackKind.LIGHT.value).clips:
        span = session.schedule.clip_ranges[clip.id]
        c = clip.content
        if (
            span.start_s <= t < span.end_s
            and isinstance(c, LightContent)
            and c.role is LightRole.KEY
        ):
            return c
    raise AssertionError(f"no key light at {t}")


def open_editor(qtbot: QtBot, panel: DirectorPanel, path: tuple[str, ...]) -> QWidget:
    """Choose the rule's row and press F2, as a user does; the value's editor opens."""
    tree = panel.rules_editor.tree
    tree.setFocus()
    tree.setCurrentItem(panel.rules_editor.items[path])
    qtbot.keyClick(tree, Qt.Key.Key_F2)
    editor = tree.focusWidget()
    assert editor is not None and editor is not tree, "F2 opened no editor"
    return editor


def test_an_angle_chosen_in_the_table_is_saved_in_the_project_and_direct_follows_it(
    qtbot: QtBot, panel: DirectorPanel, session: Session
) -> None:
    assert panel.direct()
    assert shot_at(session, ANGER_S).angle is CameraAngle.LOW  # the default: anger looks up
    session.stack.undo()
    editor = open_editor(qtbot, panel, ("angle", "anger"))
    assert isinstance(editor, QComboBox) and editor.currentText() == "low"
    qtbot.keyClick(editor, Qt.Key.Key_End)  # the last choice: high; a pick applies at once
    assert override(session) == {"angle": {"anger": "high"}}
    assert session.stack.undoText() == "Director rule angle.anger = high"
    assert panel.rules_editor.reset_action.isEnabled()  # Delete on the row would reset it
    row = panel.rules_editor.items[("angle", "anger")]
    assert row.text(1) == "high" and panel.rules_editor.is_overridden(("angle", "anger"))
    assert not panel.rules_editor.is_overridden(("angle", "fear"))
    assert panel.direct()
    shot = shot_at(session, ANGER_S)
    assert shot.angle is CameraAngle.HIGH and "anger" in shot.rule and "high angle" in shot.rule
    session.stack.undo()  # the direction
    session.stack.undo()  # the rule
    assert override(session) is None
    assert row.text(1) == "low" and not panel.rules_editor.is_overridden(("angle", "anger"))


def test_a_colour_picked_for_joy_changes_the_key_light(
    qtbot: QtBot, panel: DirectorPanel, session: Session, monkeypatch: pytest.MonkeyPatch
) -> None:
    assert panel.direct()
    before = key_light_at(session, 1.0).color  # Mary's joy: warm yellow by default
    session.stack.undo()
    monkeypatch.setattr(panel.rules_editor, "_ask_colour", lambda initial, title: QColor("#0000ff"))
    panel.rules_editor.tree.setCurrentItem(panel.rules_editor.items[("color", "joy")])
    colour_button = next(b for b in panel.rules_editor.buttons if "Colour" in b.text())
    qtbot.mouseClick(colour_button, Qt.MouseButton.LeftButton)
    assert override(session) == {"color": {"joy": [0.0, 0.0, 1.0]}}
    assert panel.direct()
    after = key_light_at(session, 1.0).color
    assert after != before and after[2] > after[0]  # now blue, not yellow


def test_a_time_constant_typed_in_its_number_box_paces_the_shots(
    qtbot: QtBot, panel: DirectorPanel, session: Session
) -> None:
    assert panel.direct()
    shots_before = len(session.project.track("camera").clips)
    session.stack.undo()
    editor = open_editor(qtbot, panel, ("timing", "min_shot_s"))
    assert isinstance(editor, QDoubleSpinBox) and editor.value() == 2.0
    editor.lineEdit().selectAll()
    qtbot.keyClicks(editor.lineEdit(), "4")
    qtbot.keyClick(editor, Qt.Key.Key_Return)  # the view applies it once the key is handled
    qtbot.waitUntil(lambda: override(session) is not None, timeout=2000)
    assert override(session) == {"timing": {"min_shot_s": 4.0}}
    assert rules_for(session.project).timing["min_shot_s"] == 4.0
    assert panel.direct()
    clips = session.project.track("camera").clips
    assert len(clips) < shots_before
    # The cuts the director chooses wait 4 s; a line's start still cuts to its speaker at once.
    span = resolve(session.project).clip_ranges
    lines = [
        span[c.id].start_s
        for t in session.project.tracks
        if t.kind is TrackKind.SPEECH
        for c in t.clips
    ]
    for c in clips[:-1]:
        assert (
            span[c.id].duration_s >= 4.0 - 1e-6
            or min(abs(span[c.id].end_s - s) for s in lines) <= 0.1
        )


@pytest.mark.parametrize(
    ("path", "typed", "named", "why"),
    [
        (("color", "joy"), "1, 2, 0", "color.joy", "[0.0, 1.0]"),
        (("color", "joy"), "sunny", "color.joy", "[r, g, b]"),
        (("distance", "close_up"), "0.9", "distance.close_up", "closer shot needs a higher"),
        (("music", "positive", "tempo_bpm"), "fast", "music.positive.tempo_bpm", "number"),
    ],
)
def test_a_bad_value_is_refused_with_a_message_and_nothing_changes(
    panel: DirectorPanel,
    session: Session,
    path: tuple[str, ...],
    typed: str,
    named: str,
    why: str,
) -> None:
    said: list[str] = []
    session.refused.connect(said.append)
    row = panel.rules_editor.items[path]
    shown, steps = row.text(1), session.stack.count()
    row.setText(1, typed)  # what the value's editor does with what was typed
    assert session.stack.count() == steps and META_KEY not in session.project.meta
    assert row.text(1) == shown  # the table shows the rule as it is
    message = panel.rules_editor.message.text()
    assert said == [message] and named in message and why in message


def test_a_colour_typed_in_its_field_is_refused_when_out_of_range(
    qtbot: QtBot, panel: DirectorPanel, session: Session
) -> None:
    editor = open_editor(qtbot, panel, ("color", "sadness"))
    assert isinstance(editor, QLineEdit) and editor.text() == "0.35, 0.45, 1"
    editor.selectAll()
    qtbot.keyClicks(editor, "0.2, 0.3, 1.5")
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: panel.rules_editor.message.text() != "", timeout=2000)
    assert META_KEY not in session.project.meta
    assert "color.sadness" in panel.rules_editor.message.text()
    editor = open_editor(qtbot, panel, ("color", "sadness"))
    assert isinstance(editor, QLineEdit)
    editor.selectAll()
    qtbot.keyClicks(editor, "#336699")
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: override(session) is not None, timeout=2000)
    assert override(session) == {"color": {"sadness": [0.2, 0.4, 0.6]}}
    assert panel.rules_editor.message.text() == ""


def test_only_what_differs_from_the_defaults_is_kept_and_each_rule_resets(
    qtbot: QtBot, panel: DirectorPanel, session: Session
) -> None:
    rules = panel.rules_editor
    rows = {path: item.data(0, ROW_ROLE) for path, item in rules.items.items()}
    assert rules.set_rule(rows[("angle", "joy")], "low")
    assert rules.set_rule(rows[("distance", "medium")], "0.3")
    assert rules.set_rule(rows[("music", "negative", "modes")], "major, minor")
    assert override(session) == {
        "angle": {"joy": "low"},
        "distance": [
            {"min_intensity": 0.8, "shot": "extreme_close_up"},
            {"min_intensity": 0.55, "shot": "close_up"},
            {"min_intensity": 0.3, "shot": "medium"},
            {"min_intensity": 0.0, "shot": "long"},
        ],
        "music": {"negative": {"modes": ["major", "minor"]}},
    }
    assert rules.is_overridden(("distance", "medium"))
    assert not rules.is_overridden(("distance", "close_up"))  # only the changed threshold
    assert rules.set_rule(rows[("angle", "joy")], "eye")  # joy's default: the default angle
    assert "angle" not in (override(session) or {})
    rules.tree.setFocus()
    rules.tree.setCurrentItem(rules.items[("distance", "medium")])
    assert rules.reset_action.isEnabled()
    qtbot.keyClick(rules.tree, Qt.Key.Key_Delete)
    assert override(session) == {"music": {"negative": {"modes": ["major", "minor"]}}}
    assert rules.items[("distance", "medium")].text(1) == "0.25"
    assert rules.reset_all()
    assert override(session) is None
    assert not any(rules.is_overridden(p) for p in rules.items)
    assert session.stack.undoText() == "Director rules reset to defaults"
    session.stack.undo()
    assert rules.is_overridden(("music", "negative", "modes"))


def test_the_override_is_saved_with_the_project_and_shown_again_on_reopening(
    qtbot: QtBot, panel: DirectorPanel, session: Session, tmp_path: Path
) -> None:
    rules = panel.rules_editor
    rules.items[("angle", "anger")].setText(1, "high")
    rules.items[("mood", "time_constant_s")].setText(1, "3")
    path = tmp_path / "directed.eml"
    eml.write(session.project, path)
    again = eml.read(path).project
    assert json.loads(again.meta[META_KEY]) == {
        "angle": {"anger": "high"},
        "mood": {"time_constant_s": 3.0},
    }
    assert rules_for(again).angle_for("anger") is CameraAngle.HIGH
    reopened = DirectorPanel(Session(again, path))
    qtbot.addWidget(reopened)
    row = reopened.rules_editor.items[("angle", "anger")]
    assert row.text(1) == "high" and reopened.rules_editor.is_overridden(("angle", "anger"))
    assert reopened.rules_editor.items[("mood", "time_constant_s")].text(1) == "3"


def _at(curve: object, t: float) -> float:
    x, y = curve.getData()  # type: ignore[attr-defined]
    i = int(np.argmin(np.abs(x - t)))
    assert abs(x[i] - t) < 1e-9, f"no sample at {t}"
    return float(y[i])


def test_the_plot_shows_each_points_priority_and_each_characters_emotions(
    panel: DirectorPanel, session: Session
) -> None:
    project, schedule = session.project, session.schedule
    timeline = EmotionTimeline(project, schedule, project_emotion_keys(project, schedule))
    times = np.array([1.0, 5.0, ANGER_S, 12.0])
    expected = sample_points(project, schedule, timeline, rules_for(project), times)
    plot = panel.plot
    assert list(plot.priority_curves) == [p.id for p in expected.pois]
    assert list(plot.priority_curves) == ["scenery", "mary", "john", "dialogue1"]
    for i, poi in enumerate(expected.pois):
        for k, t in enumerate(times):
            assert _at(plot.priority_curves[poi.id], t) == pytest.approx(expected.priority[i, k])
    assert {("mary", "joy"), ("mary", "anger"), ("john", "sadness")} <= set(plot.emotion_curves)
    anger = timeline.intensities("mary", np.array([ANGER_S]))[2, 0]
    assert anger > 0.2 and _at(plot.emotion_curves[("mary", "anger")], ANGER_S) == anger
    names = plot.legend_names()
    assert names[:4] == ["scenery", "mary", "john", "dialogue1"] and "mary anger" in names


def test_the_playhead_line_follows_and_sets_the_playhead(
    panel: DirectorPanel, session: Session
) -> None:
    curves = dict(panel.plot.priority_curves)
    session.set_playhead(ANGER_S)
    assert panel.plot.playhead_s == ANGER_S
    assert all(line.value() == ANGER_S for line in panel.plot.playheads)
    assert panel.plot.priority_curves == curves  # a playhead move samples nothing again
    top = panel.points.topLevelItem(0)
    assert top is not None and "anger" in top.text(2)
    line = panel.plot.playheads[1]
    line.setValue(3.0)
    line.sigDragged.emit(line)  # what dragging the line does
    assert session.playhead_s == 3.0 and panel.plot.playheads[0].value() == 3.0


def test_keying_and_removing_an_emotion_redraws_what_the_director_sees(
    qtbot: QtBot, panel: DirectorPanel, session: Session
) -> None:
    session.set_playhead(2.0)
    panel.feel_who.setCurrentText("john")
    panel.feel_what.setCurrentText("pride")
    panel.feel_how.setValue(0.9)
    assert not panel.unfeel_button.isEnabled()  # nothing to remove yet
    john_before = _at(panel.plot.priority_curves["john"], 2.0)
    qtbot.mouseClick(panel.feel_button, Qt.MouseButton.LeftButton)
    assert ("john", "pride") in panel.plot.emotion_curves
    assert _at(panel.plot.priority_curves["john"], 2.0) > john_before
    session.set_playhead(4.0)
    assert not panel.unfeel_button.isEnabled()
    session.set_playhead(2.0)
    assert panel.unfeel_button.isEnabled()
    steps = session.stack.count()
    qtbot.mouseClick(panel.unfeel_button, Qt.MouseButton.LeftButton)
    assert session.stack.count() == steps + 1
    assert not any(isinstance(k, EmotionKey) for k in session.project.track("john/expression").keys)
    assert ("john", "pride") not in panel.plot.emotion_curves
    session.stack.undo()
    assert ("john", "pride") in panel.plot.emotion_curves


def test_every_control_has_a_tooltip_and_takes_the_keyboard(panel: DirectorPanel) -> None:
    controls: list[QWidget] = [
        *panel.findChildren(QAbstractButton),
        *panel.findChildren(QComboBox),
        *panel.findChildren(QAbstractSpinBox),
        *panel.findChildren(QTreeWidget),
    ]
    assert len(controls) >= 10
    for w in controls:
        if w.parent() is panel.tabs.tabBar():
            continue  # the tab bar's scroll arrows
        assert w.toolTip(), w.objectName() or type(w).__name__
        assert w.focusPolicy() & Qt.FocusPolicy.TabFocus, w.toolTip()
    assert all(panel.tabs.tabToolTip(i) for i in range(panel.tabs.count()))


def test_tab_walks_the_buttons_the_tabs_the_rules_and_the_emotion_row(
    qtbot: QtBot, panel: DirectorPanel
) -> None:
    panel.activateWindow()
    qtbot.waitUntil(panel.isActiveWindow, timeout=2000)
    panel.direct_button.setFocus()
    seen: list[QWidget] = []
    for _ in range(8):
        widget = QApplication.focusWidget()
        assert widget is not None
        seen.append(widget)
        qtbot.keyClick(widget, Qt.Key.Key_Tab)
    tree = panel.rules_editor.tree
    assert seen[:4] == [panel.direct_button, panel.pin_button, panel.tabs.tabBar(), tree]
    assert seen[4:8] == [panel.feel_who, panel.feel_what, panel.feel_how, panel.feel_button]
    qtbot.keyClick(panel.tabs.tabBar(), Qt.Key.Key_Left)  # the tab bar picks the page
    assert panel.tabs.currentWidget() is panel.plot


def test_unreadable_project_rules_are_explained_and_reset_all_mends_them(qtbot: QtBot) -> None:
    project = eml.read(EXAMPLES / "director.eml").project
    project.meta[META_KEY] = '{"angle": {"anger": "sideways"'  # a hand edit gone wrong
    session = Session(project)
    panel = DirectorPanel(session)
    qtbot.addWidget(panel)
    rules = panel.rules_editor
    assert "not JSON" in rules.message.text() and "Reset all" in rules.message.text()
    assert rules.items[("angle", "anger")].text(1) == "low"  # the defaults, shown as such
    assert not panel.direct() and session.stack.count() == 0
    assert not rules.set_rule(rules.items[("angle", "fear")].data(0, ROW_ROLE), "eye")
    assert rules.reset_all_action.isEnabled()
    rules.reset_all_action.trigger()
    assert META_KEY not in project.meta and rules.message.text() == ""
    assert panel.direct()
