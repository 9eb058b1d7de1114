"""The project tree: the cast, each character's tracks with their clips and keys, then the scene.

Read-only for now; it shows a project and its resolved schedule and never changes either. Each
item keeps the id of what it shows (character, track, clip or `track id#key index`) under
`ITEM_ID_ROLE`, so selection can be wired to the model later.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QTreeWidget, QTreeWidgetItem, QWidget

from studio.model.content import (
    AnimationContent,
    CameraShotContent,
    GestureContent,
    LightContent,
    MusicContent,
    SpeechContent,
)
from studio.model.kinds import TrackKind
from studio.model.project import Character, Clip, EmotionKey, ExpressionKey, Key, Project, Track
from studio.model.schedule import Schedule

COLUMNS = ("Name", "Start (s)", "End (s)", "Details")
NAME, START, END, DETAILS = range(len(COLUMNS))
ITEM_ID_ROLE = int(Qt.ItemDataRole.UserRole)
SCENE_LABEL = "Scene"


def seconds(t: float) -> str:
    """A time as the tree shows it: seconds to the millisecond."""
    return f"{t:.3f}"


def plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def character_label(character: Character) -> str:
    return f"{character.name} ({character.id})"


def track_label(track: Track) -> str:
    """`speech`, `gesture`, ...; body tracks by their channel (`lower_body`)."""
    if track.kind is TrackKind.BODY and track.channel is not None:
        return track.channel.value
    return track.kind.value


def clip_label(clip: Clip, schedule: Schedule) -> str:
    span = schedule.clip_ranges.get(clip.id)
    if span is None:
        return f"{clip.name}  (time unresolved)"
    return f"{clip.name}  {seconds(span.start_s)}–{seconds(span.end_s)} s"


def key_value(key: Key) -> str:
    if isinstance(key, EmotionKey):
        return f"feels {key.emotion.value} {key.intensity:.1f}"
    what = key.expression.value if isinstance(key, ExpressionKey) else key.viseme
    return f"{what} {key.weight:.1f}"


def key_label(key: Key, time_s: float | None) -> str:
    if time_s is None:
        return f"{key_value(key)} (time unresolved)"
    return f"{key_value(key)} at {seconds(time_s)} s"


def clip_details(clip: Clip) -> str:
    """The clip's id and what matters about its content, in a few words."""
    c = clip.content
    parts = [clip.id]
    if isinstance(c, AnimationContent):
        parts.append(f"speed {c.speed:g}, weight {c.weight:g}")
    elif isinstance(c, SpeechContent):
        parts.append("speech")
    elif isinstance(c, GestureContent):
        parts.append(f"{c.handedness.value} hand, {plural(len(c.hand_shapes), 'hand shape')}")
    elif isinstance(c, CameraShotContent):
        parts.append(f"rule: {c.rule}" if c.rule else "camera shot")
    elif isinstance(c, LightContent):
        parts.append(f"intensity {c.intensity:g}")
    elif isinstance(c, MusicContent):
        parts.append(f"{c.valence.value}, {c.tempo_bpm:g} bpm")
    if clip.loops != 1:
        parts.append(f"×{clip.loops}")
    if clip.time_id:
        parts.append(f"time id {clip.time_id}")
    return ", ".join(parts)


def track_details(track: Track) -> str:
    if track.kind.holds_keys:
        return plural(len(track.keys), "key")
    if track.is_empty:
        return "empty"
    return plural(len(track.clips), "clip")


def _item(parent: QTreeWidget | QTreeWidgetItem, texts: list[str], item_id: str) -> QTreeWidgetItem:
    item = QTreeWidgetItem(parent, texts)
    item.setData(NAME, ITEM_ID_ROLE, item_id)
    for column in (START, END):
        item.setTextAlignment(column, Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
    return item


def _track_item(parent: QTreeWidgetItem, track: Track, schedule: Schedule) -> QTreeWidgetItem:
    item = _item(parent, [track_label(track), "", "", track_details(track)], track.id)
    for clip in track.clips:
        span = schedule.clip_ranges.get(clip.id)
        start, end = (seconds(span.start_s), seconds(span.end_s)) if span else ("", "")
        texts = [clip_label(clip, schedule), start, end, clip_details(clip)]
        _item(item, texts, clip.id).setToolTip(NAME, f"{clip.name} (time {clip.start})")
    for i, key in enumerate(track.keys):
        t = schedule.key_times.get((track.id, i))
        start = seconds(t) if t is not None else ""
        texts = [key_label(key, t), start, "", key.interpolation.value]
        _item(item, texts, f"{track.id}#{i}").setToolTip(NAME, f"time {key.time}")
    return item


class ProjectTree(QTreeWidget):
    """Shows one project: characters with their non-empty tracks, then the scene's tracks."""

    def __init__(self, project: Project, schedule: Schedule, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("projectTree")
        self.setColumnCount(len(COLUMNS))
        self.setHeaderLabels(list(COLUMNS))
        self.setAlternatingRowColors(True)
        self.setUniformRowHeights(True)
        self.setToolTip("The project's characters, tracks, clips and keys")
        self.show_project(project, schedule)

    def show_project(self, project: Project, schedule: Schedule) -> None:
        """Replace what the tree shows with `project`, its times taken from `schedule`."""
        self.clear()
        for character in project.characters:
            tracks = [t for t in project.tracks_of(character.id) if not t.is_empty]
            details = f"LOA {character.loa}, scale {character.scale:g}"
            if not tracks:
                details += ", nothing on its tracks"
            item = _item(self, [character_label(character), "", "", details], character.id)
            for track in tracks:
                _track_item(item, track, schedule)
        scene_tracks = [t for t in project.tracks if t.kind.is_scene]
        details = plural(sum(len(t.clips) + len(t.keys) for t in scene_tracks), "cue")
        if project.props:
            details += f", {plural(len(project.props), 'prop')}"
        scene = _item(self, [SCENE_LABEL, "", "", details], "")
        for track in scene_tracks:
            _track_item(scene, track, schedule)
        for prop in project.props:
            label = prop.name or prop.id
            _item(scene, [label, "", "", f"{prop.kind} ({prop.prop_class.value})"], prop.id)
        self.expandAll()
        for column in range(len(COLUMNS)):
            self.resizeColumnToContents(column)

    def top_level_texts(self) -> list[str]:
        items = (self.topLevelItem(i) for i in range(self.topLevelItemCount()))
        return [item.text(NAME) for item in items if item is not None]
