"""The timeline's canvas: one lane per track on a pyqtgraph plot, a time ruler, a draggable
playhead, zoom and pan, selection, and a scroll bar for the lanes with the top lanes'
character header kept in view (lane_scroll.py); what each lane shows is rebuilt from the
session after every change. `TimelineView` (view.py) adds the gestures that become edits.

The speech lane draws each clip's synthesised waveform behind its words (`show_waveforms`);
the envelopes are built once per clip and kept while its audio is unchanged. The colours come
from the widget's palette and follow it when the theme changes at run time (`changeEvent`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import pyqtgraph as pg
from PySide6.QtCore import QEvent, QPointF, QRect, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QResizeEvent, QWheelEvent
from PySide6.QtWidgets import QGraphicsRectItem, QWidget

from studio.edit import Change, Command
from studio.engine.conflict_cache import ConflictIndex
from studio.engine.library import MotionLibrary
from studio.model.project import Project
from studio.model.schedule import Schedule
from studio.speech.audio_io import recorded_audio
from studio.timeline.axes import LaneAxis, TimeAxis
from studio.timeline.incremental import (
    LiveConflictTexts,
    Refresh,
    RelationLinks,
    plan_refresh,
    relaid,
)
from studio.timeline.items import LANE_FILL, LaneItem
from studio.timeline.lane_scroll import LaneScrollBar, StickyHeader, sticky_label
from studio.timeline.lanes import (
    Lane,
    LaneContent,
    empty_hideable,
    header_content,
    lane_content,
    layout_lanes,
    row_content,
)
from studio.timeline.markers import MarkerOverlay
from studio.timeline.overlays import GhostItem, LinksItem
from studio.timeline.painting import TimelineColours, cosmetic_pen
from studio.timeline.waveform import WaveformEnvelope, WaveformStore

if TYPE_CHECKING:
    from studio.speech.project_speech import ProjectSpeech

MIN_VISIBLE_LANES = 10
"""The timeline keeps at least this many lanes readable before it scrolls or zooms."""
_PALETTE_EVENTS = (QEvent.Type.PaletteChange, QEvent.Type.ApplicationPaletteChange)


class EditTarget(Protocol):
    """What the view needs of the session."""

    @property
    def project(self) -> Project: ...
    @property
    def schedule(self) -> Schedule: ...
    @property
    def speech(self) -> ProjectSpeech | None: ...
    @property
    def library(self) -> MotionLibrary: ...
    @property
    def path(self) -> Path | None: ...
    def push(self, command: Command) -> bool: ...
    def select(self, clip_ids: Iterable[str]) -> None: ...


class TimelineCanvas(pg.GraphicsView):  # type: ignore[misc]
    """The lanes of a session's project, its ruler, playhead and selection (read only)."""

    selectionChanged = Signal(object)  # frozenset of clip ids
    playheadMoved = Signal(float)
    _built = False  # palette events come while pyqtgraph sets the widget up: wait for the end
    _listening = False  # rebuild() hears of the session's changes once it has been built
    _pending: Change | None = None  # what the session changed since the last rebuild
    _drawn: tuple[Project, Schedule, bool] | None = None  # what the lanes show, waveforms on
    _track_of: dict[str, str]  # clip id -> the track it was on when its lane was last drawn
    _relation_links: RelationLinks

    def __init__(self, session: EditTarget, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setToolTip("")
        self.session = session
        self.collapsed: frozenset[str] = frozenset()
        self.hide_empty = False  # leave out characters' empty body and gesture lanes
        self.selection: frozenset[str] = frozenset()
        self.lanes: list[Lane] = []
        self.items: list[LaneItem] = []
        self.conflicts: Mapping[str, str] = {}
        self._show_waveforms = True
        self._waveforms = WaveformStore()
        self.colours = TimelineColours.of(self.palette())
        self.time_axis = TimeAxis("top")
        self.lane_axis = LaneAxis("left")
        self.plot = pg.PlotItem(axisItems={"top": self.time_axis, "left": self.lane_axis})
        self.plot.hideAxis("bottom")
        self.plot.showAxis("top")
        self.plot.setMenuEnabled(False)
        self.plot.hideButtons()
        self.view_box = self.plot.getViewBox()
        self.view_box.invertY(True)
        self.view_box.setMouseEnabled(x=True, y=False)
        self.view_box.disableAutoRange()
        self.setCentralItem(self.plot)
        self.ghost = GhostItem()
        self.links = LinksItem()
        self.playhead = pg.InfiniteLine(0.0, 90, movable=True)
        self.playhead.setToolTip("The playhead: drag it to scrub")
        self.playhead.setZValue(20)
        self.playhead.sigDragged.connect(lambda line: self._on_playhead(line.value()))
        self.playhead.sigPositionChangeFinished.connect(
            lambda line: self._on_playhead(line.value())
        )
        self.band = QGraphicsRectItem()  # the rubber band, in view coordinates
        self.band.setZValue(15)
        self.band.setVisible(False)
        self.lane_scroll = LaneScrollBar(self, self.scroll_to_row)
        self.sticky = StickyHeader(self.viewport())
        for item in (self.ghost, self.links, self.playhead, self.band):
            self.plot.addItem(item, ignoreBounds=True)
        self.marker_overlay = MarkerOverlay(self.plot, self.colours)  # markers, I/O range
        self._connect_markers(self.marker_overlay)
        self._apply_colours()
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.rebuild()
        self.zoom_to_fit()
        self._built = True
        self.view_box.sigResized.connect(lambda _box: self.fit_rows())

    # -- the theme --------------------------------------------------------------------
    def changeEvent(self, ev: QEvent) -> None:
        super().changeEvent(ev)
        # A closed pyqtgraph view has cleared its scene (the items are gone) but still hears
        # of palette changes while it waits to be deleted.
        if ev.type() in _PALETTE_EVENTS and self._built and not self.closed:
            self.follow_palette()

    def follow_palette(self) -> None:
        """Take the colours of the view's palette again (a light or dark theme switched at run
        time): lane images and axis pictures are dropped and everything repainted."""
        colours = TimelineColours.of(self.palette())
        if colours.palette_key == self.colours.palette_key:
            return  # PaletteChange and ApplicationPaletteChange both come for one switch
        self.colours = colours
        self._apply_colours()

    def _apply_colours(self) -> None:
        c = self.colours
        self.setBackground(c.background)
        self.playhead.setPen(cosmetic_pen(c.highlight, 2.0))
        self.band.setPen(cosmetic_pen(c.highlight, 1.0))
        self.band.setBrush(QBrush(c.band_fill))
        for axis in (self.time_axis, self.lane_axis):
            axis.setPen(cosmetic_pen(c.axis_line))
            axis.setTextPen(cosmetic_pen(c.axis_text))
            axis.picture = None
            axis.update()
        self.sticky.set_colours(c)
        for overlay in (self.ghost, self.links):
            overlay.colours = c
            overlay.update()
        self.marker_overlay.set_colours(c)
        for item in self.items:
            item.set_colours(c)
        self.viewport().update()

    # -- building what is shown -------------------------------------------------------
    def set_collapsed(self, collapsed: bool) -> None:
        """Show each character as one header row (all its clips on it), or its tracks."""
        ids = frozenset(c.id for c in self.session.project.characters) if collapsed else frozenset()
        if ids != self.collapsed:
            self.collapsed = ids
            self.rebuild()

    def set_hide_empty(self, hide: bool) -> None:
        """Leave out each character's body and gesture lanes while they hold nothing (the
        header says how many), or show every lane."""
        if hide != self.hide_empty:
            self.hide_empty = hide
            self.rebuild()

    def _shown_changed(self, project: Project, tracks: Iterable[str]) -> bool:
        """Whether a track among `tracks` was hidden as empty and now holds something, or the
        other way round (the lanes are laid out again then)."""
        if not self.hide_empty:
            return False
        shown = {lane.track_id for lane in self.lanes}
        by_id = {t.id: t for t in project.tracks}
        for track_id in tracks:
            track = by_id.get(track_id)
            if track is None or track.character_id in self.collapsed:
                continue
            if (track_id in shown) == empty_hideable(track):
                return True
        return False

    @property
    def show_waveforms(self) -> bool:
        """Whether speech clips show their synthesised audio's waveform behind the words."""
        return self._show_waveforms

    @show_waveforms.setter
    def show_waveforms(self, show: bool) -> None:
        if show != self._show_waveforms:
            self._show_waveforms = show
            self.rebuild()

    def rebuild(self, change: Change | None = None) -> None:
        """Lay the lanes out again and refresh the lanes' clips (after any change). With
        `change`, or the changes the session announced since the last rebuild, only the lanes
        it touched are refreshed: those of its tracks and of the clips whose times or
        registration conflicts changed with it (docs/performance.md, "Timeline edits");
        without, or when the lanes themselves changed, every lane."""
        self._listen()
        pending, self._pending = self._pending, None
        if change is None:
            change = pending
        elif pending is not None:
            change = change | pending
        project, schedule = self.session.project, self.session.schedule
        plan = None if change is None else self._touched(project, schedule, change)
        if plan is None or self._shown_changed(project, plan.content):
            lanes = layout_lanes(project, self.collapsed, schedule, self.hide_empty)
        else:
            lanes = relaid(self.lanes, project, schedule, set(plan.content))
        if lanes != self.lanes:
            self._make_lane_items(lanes)
            plan = None  # every row may show another track now
        self._refresh_contents(project, schedule, plan)
        self._drawn = (project, schedule, self._show_waveforms)
        self.marker_overlay.show_markers(project.markers)

    def _make_lane_items(self, lanes: list[Lane]) -> None:
        for item in self.items:
            self.plot.removeItem(item)
        self.items = []
        for row, lane in enumerate(lanes):
            item = LaneItem(row, LaneContent(), lane.track_id is None, self.colours)
            self._connect_lane(item)
            self.plot.addItem(item, ignoreBounds=True)
            self.items.append(item)
        self.lanes = lanes
        self.lane_axis.labels = [lane.label for lane in lanes]
        self.lane_axis.setWidth(self._label_width())
        self.lane_axis.picture = None
        self.lane_axis.update()
        self.view_box.setLimits(yMin=0, yMax=max(1, len(lanes)))
        self._top_row = 0.0
        self.fit_rows()
        # A few lanes always show; the rest scroll (the bar beside them, or Shift+wheel).
        line = self._row_px()
        self.setMinimumHeight(min(len(lanes), MIN_VISIBLE_LANES) * line + 3 * line)

    def _row_px(self) -> int:
        """The least height of a lane: a line of its label's text."""
        return int(self.fontMetrics().height()) + 4

    def rows_shown(self) -> float:
        """How many lanes fit the view at their least height (all of them if they fit)."""
        height = self.view_box.height() if self.view_box is not None else 0.0
        fit = max(1.0, height / self._row_px()) if height > 0 else float(len(self.lanes))
        return float(min(max(1, len(self.lanes)), fit))

    def fit_rows(self) -> None:
        """Show every lane if they fit, else as many as fit at a readable height from the top
        row scrolled to."""
        count = max(1, len(self.lanes))
        shown = self.rows_shown()
        top = min(max(0.0, getattr(self, "_top_row", 0.0)), count - shown)
        self._top_row = top
        self.view_box.setYRange(top, top + shown, padding=0)
        self.lane_scroll.show_rows(top, shown, len(self.lanes))
        self._pin_header(top, shown)

    def _pin_header(self, top_row: float, rows_shown: float) -> None:
        """Keep the top lanes' character header over their names while it is scrolled away."""
        box = self.mapFromScene(self.view_box.sceneBoundingRect()).boundingRect()
        axis = self.mapFromScene(self.lane_axis.sceneBoundingRect()).boundingRect()
        row_px = max(1, round(box.height() / max(rows_shown, 1e-9)))
        where = QRect(axis.left(), box.top(), axis.width(), row_px)
        self.sticky.pin(sticky_label(self.lanes, top_row), where)

    def scroll_rows(self, rows: float) -> None:
        """Scroll the lanes by `rows` (down when positive), within the first and last."""
        self.scroll_to_row(getattr(self, "_top_row", 0.0) + rows)

    def scroll_to_row(self, top_row: float) -> None:
        """Show the lanes from `top_row` down (kept within the first and the last)."""
        self._top_row = top_row
        self.fit_rows()

    def resizeEvent(self, ev: QResizeEvent) -> None:
        super().resizeEvent(ev)
        if hasattr(self, "lane_scroll"):  # pyqtgraph resizes the view as it is set up
            self.lane_scroll.place()

    def wheelEvent(self, ev: QWheelEvent) -> None:
        """Shift+wheel scrolls the lanes; the wheel alone zooms time, as before."""
        if ev.modifiers() & Qt.KeyboardModifier.ShiftModifier:
            notches = (ev.angleDelta().y() or ev.angleDelta().x()) / 120.0
            self.scroll_rows(-3.0 * notches)
            ev.accept()
            return
        super().wheelEvent(ev)

    def _connect_markers(self, overlay: MarkerOverlay) -> None:
        """Listen to the markers' gestures (the editing view turns them into edits)."""

    def _connect_lane(self, item: LaneItem) -> None:
        """Listen to a new lane's clicks (the editing view adds its drags)."""
        item.sigPressed.connect(self._on_pressed)
        item.sigEmptyClicked.connect(lambda: self.select([]))

    def _label_width(self) -> int:
        metrics = self.fontMetrics()
        widest = max(
            (metrics.horizontalAdvance(label) for label in self.lane_axis.labels), default=40
        )
        return int(widest + metrics.averageCharWidth() * 3)

    def waveforms(self) -> dict[str, WaveformEnvelope]:
        """Each synthesised speech clip's waveform envelope (none where there is no engine, or
        with `show_waveforms` off); built once per clip and kept while its audio is the same."""
        if not self._show_waveforms:
            return {}  # the store keeps its envelopes for when they are shown again
        speech = self.session.speech
        if speech is None:
            return self._waveforms.update({})
        audio = {cid: (r.samples, r.sample_rate) for cid, r in speech.results.items()}
        for cid, (samples, _) in list(audio.items()):
            if len(samples) == 0:  # a recorded take: its audio is its WAV file
                take = recorded_audio(self.session.project, self.session.path, cid)
                if take is not None:
                    audio[cid] = take
        return self._waveforms.update(audio)

    def rebuild_all(self) -> None:
        """Refresh every lane from scratch: the conflicts swept again, every lane filled again
        (what `rebuild` did after every change before it refreshed only what an edit touched;
        benchmarks.timeline measures it as the baseline)."""
        self._pending, self.conflicts = None, {}
        self.rebuild()

    def _listen(self) -> None:
        """Hear of the session's changes (once), so that the next rebuild refreshes only what
        they touched."""
        if self._listening:
            return
        self._listening, self._track_of = True, {}
        signal = getattr(self.session, "changed", None)
        if signal is not None:
            signal.connect(self._on_session_change)

    def _on_session_change(self, change: Change) -> None:
        self._pending = change if self._pending is None else self._pending | change

    def _touched(self, project: Project, schedule: Schedule, change: Change) -> Refresh | None:
        """The lanes `change` touched (the conflicts brought up to date), or None: refresh
        them all (a change of structure, another project, collapsed characters, waveforms
        switched on or off)."""
        drawn, texts = self._drawn, self.conflicts
        if (
            change.structure
            or drawn is None
            or drawn[0] is not project
            or drawn[2] != self._show_waveforms
            or self.collapsed
            or not isinstance(texts, LiveConflictTexts)
            or texts.project is not project
        ):
            return None
        library = self.session.library
        plan = plan_refresh(drawn[1], schedule, change, texts, library, self._track_of)
        if plan is not None:
            self.conflicts = texts.renewed()
        return plan

    def _conflict_texts(self, project: Project, schedule: Schedule) -> None:
        """Bring the conflicts up to date (kept from the last refresh where they can be)."""
        texts = self.conflicts
        if not isinstance(texts, LiveConflictTexts) or texts.project is not project:
            texts = LiveConflictTexts(project, ConflictIndex())
        texts.update(project, self.session.library, schedule)
        self.conflicts = texts.renewed()

    def _refresh_contents(
        self, project: Project, schedule: Schedule, plan: Refresh | None = None
    ) -> None:
        """Every lane's content, the conflicts and the relations' links; with `plan`, just the
        lanes it names (the conflicts are up to date already)."""
        if plan is None:
            self._conflict_texts(project, schedule)
            self._track_of = {c.id: tid for t in project.tracks for tid in [t.id] for c in t.clips}
        else:
            for track in project.tracks:
                if track.id in plan.content:
                    self._track_of.update((c.id, track.id) for c in track.clips)
        waves = self.waveforms()
        content = LaneContent()
        for item, lane in zip(self.items, self.lanes, strict=True):
            if plan is not None and lane.track_id not in plan.content:
                if lane.track_id in plan.repaint:
                    item.conflicts = self.conflicts
                    item.update()
                continue
            if lane.level > 0:
                pass  # a stacked track's next row: its first row's content, another level
            elif lane.track_id is not None:
                track = project.track(lane.track_id)
                content = lane_content(project, schedule, track, waves)
            elif lane.character_id in self.collapsed:
                content = header_content(project, schedule, lane.character_id or "", waves)
            else:
                content = LaneContent()
            item.conflicts = self.conflicts
            item.selected = self.selection
            item.set_content(row_content(content, lane))
        self._link_relations(project, schedule, plan)

    def _link_relations(self, project: Project, schedule: Schedule, plan: Refresh | None) -> None:
        """The relations' links, drawn again only for the clips that moved (where it can)."""
        if not hasattr(self, "_relation_links"):
            self._relation_links = RelationLinks()
        kept = self._relation_links
        links = None
        if plan is not None:
            links = kept.update(project, schedule, self.lanes, plan.moved, self._track_of)
            if links is not None and not plan.moved:
                return  # nothing moved: the links drawn are the links
        if links is None:
            links = kept.full(project, schedule, self.lanes)
        self.links.set_links([(QPointF(*a), QPointF(*b), label) for a, b, label in links])

    # -- zoom, playhead, selection ----------------------------------------------------
    def zoom_to_fit(self) -> None:
        duration = max(1.0, self.session.schedule.duration_s)
        self.view_box.setXRange(0.0, duration, padding=0.02)

    def zoom_by(self, factor: float, around_s: float | None = None) -> None:
        """Show `factor` times as much time (below 1: zoom in), keeping the time `around_s`
        (default: the playhead) where it is on screen."""
        (t0, t1), _ = self.view_box.viewRange()
        at = self.playhead.value() if around_s is None else around_s
        if not t0 <= at <= t1:
            at = (t0 + t1) / 2  # a playhead off screen: zoom about the middle instead
        factor = max(1e-3, factor)
        width = max(1e-3, (t1 - t0) * factor)
        left = at - (at - t0) * factor
        self.view_box.setXRange(left, left + width, padding=0)

    def set_playhead(self, t_s: float) -> None:
        if abs(self.playhead.value() - t_s) > 1e-9:
            self.playhead.setValue(t_s)

    def _on_playhead(self, t: float) -> None:
        self.playheadMoved.emit(max(0.0, float(t)))

    def select(self, clip_ids: list[str] | frozenset[str]) -> None:
        self.selection = frozenset(clip_ids)
        for item in self.items:
            item.selected = self.selection
            item.update()
        self.selectionChanged.emit(self.selection)

    def _on_pressed(self, item: LaneItem, clip_id: str, modifiers: Any) -> None:
        mods = Qt.KeyboardModifier(modifiers)
        if mods & (Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier):
            self.select(self.selection ^ {clip_id})
        else:
            self.select([clip_id])

    def clip_tooltip(self, clip_id: str) -> str:
        return self.conflicts.get(clip_id, "")

    def lane_of(self, track: str) -> int:
        return next(i for i, lane in enumerate(self.lanes) if lane.track_id == track)

    def clips_in(self, rect: QRectF) -> set[str]:
        """The clips whose blocks intersect `rect` (view coordinates)."""
        t0, t1 = rect.left(), rect.right()
        top, bottom = rect.top(), rect.bottom()
        ids: set[str] = set()
        for item in self.items:
            block_top = item.row + (1 - LANE_FILL) / 2
            if bottom < block_top or top > block_top + LANE_FILL:
                continue
            content = item.content
            for i in content.visible(t0, t1):
                s = content.spans[i]
                if s.start_s <= t1 and s.end_s >= t0:
                    ids.add(s.clip_id)
        return ids
