"""The library dock: the motion library by category (with search), props, hand shapes and the
music library. Animations drag onto a character's body lanes, music onto the music lane.

Animations drag out as `application/x-studio-animation` (the name, UTF-8) onto the timeline.
"""

from __future__ import annotations

from collections.abc import Sequence

from PySide6.QtCore import QMimeData, Qt
from PySide6.QtWidgets import (
    QLineEdit,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from studio.director.music import MusicPiece
from studio.engine.library import MotionLibrary
from studio.timeline.view import ANIMATION_MIME, MUSIC_MIME
from studio.ui.session import Session

KIND_ROLE = int(Qt.ItemDataRole.UserRole)
NAME_ROLE = KIND_ROLE + 1
ANIMATIONS, PROPS, HAND_SHAPES, MUSIC = "Animations", "Props", "Hand shapes", "Music"


def _prop_kinds() -> list[str]:
    try:
        from studio.engine.props import catalogue

        return sorted(catalogue().kinds())
    except Exception:  # a broken catalogue must not keep the studio from starting
        return []


def _music_pieces() -> list[MusicPiece]:
    try:
        from studio.director.music import builtin_pieces

        return builtin_pieces()
    except Exception:
        return []


def _hand_shapes() -> list[tuple[int, str]]:
    try:
        from studio.gesture.hand_shapes import hand_shapes

        return [(i, s.name) for i, s in sorted(hand_shapes().items())]
    except Exception:
        return []


class LibraryTree(QTreeWidget):
    """The tree itself: animation leaves start a drag carrying their name."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("libraryTree")
        self.setHeaderHidden(True)
        self.setDragEnabled(True)
        self.setDragDropMode(QTreeWidget.DragDropMode.DragOnly)
        self.setToolTip(
            "Drag an animation onto a character's body lane in the timeline,"
            " or a piece of music onto the music lane"
        )

    def mimeTypes(self) -> list[str]:
        return [ANIMATION_MIME, MUSIC_MIME]

    def mimeData(self, items: Sequence[QTreeWidgetItem]) -> QMimeData:
        music = [str(i.data(0, NAME_ROLE)) for i in items if i.data(0, KIND_ROLE) == "music"]
        if music:
            return music_mime(music)
        return animation_mime(
            [str(i.data(0, NAME_ROLE)) for i in items if i.data(0, KIND_ROLE) == "animation"]
        )


def _named_mime(kind: str, names: Sequence[str]) -> QMimeData:
    """A drag of the first of `names` as `kind` (and as text, for other programs)."""
    mime = QMimeData()
    if names:
        mime.setData(kind, names[0].encode("utf-8"))
        mime.setText(names[0])
    return mime


def animation_mime(names: Sequence[str]) -> QMimeData:
    return _named_mime(ANIMATION_MIME, names)


def music_mime(names: Sequence[str]) -> QMimeData:
    return _named_mime(MUSIC_MIME, names)


class LibraryPanel(QWidget):
    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.search = QLineEdit(self)
        self.search.setObjectName("librarySearch")
        self.search.setPlaceholderText("Search animations, props, hand shapes, music")
        self.search.setToolTip("Show only the entries whose name contains this text")
        self.search.setClearButtonEnabled(True)
        self.tree = LibraryTree(self)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.search)
        layout.addWidget(self.tree)
        self.search.textChanged.connect(self.filter)
        session.reset.connect(self.fill)
        self.fill()

    def fill(self) -> None:
        self.tree.clear()
        library: MotionLibrary = self.session.library
        root = self._group(ANIMATIONS)
        for category, names in library.categories().items():
            group = QTreeWidgetItem(root, [category])
            for name in names:
                summary = library.summary(name)
                leaf = QTreeWidgetItem(group, [name])
                leaf.setData(0, KIND_ROLE, "animation")
                leaf.setData(0, NAME_ROLE, name)
                leaf.setToolTip(
                    0, f"{name}: {summary.duration_s:.2f} s, {category}; drag onto a lane"
                )
        props = self._group(PROPS)
        for kind in _prop_kinds():
            QTreeWidgetItem(props, [kind]).setToolTip(0, f"The prop '{kind}' of the catalogue")
        music = self._group(MUSIC)
        for piece in _music_pieces():
            leaf = QTreeWidgetItem(music, [piece.name])
            leaf.setData(0, KIND_ROLE, "music")
            leaf.setData(0, NAME_ROLE, piece.name)
            length = f", {piece.duration_s:.1f} s" if piece.duration_s else ""
            leaf.setToolTip(
                0,
                f"{piece.name}: {piece.valence.value} mood, {piece.tempo_bpm:g} bpm,"
                f" {piece.mode or 'any'} mode{length}; drag onto the music lane",
            )
        shapes = self._group(HAND_SHAPES)
        for number, name in _hand_shapes():
            QTreeWidgetItem(shapes, [f"{number}: {name}"]).setToolTip(0, f"Hand shape {number}")
        root.setExpanded(True)
        self.filter(self.search.text())

    def _group(self, title: str) -> QTreeWidgetItem:
        item = QTreeWidgetItem(self.tree, [title])
        item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsDragEnabled)
        return item

    def filter(self, text: str) -> None:
        needle = text.strip().lower()
        for i in range(self.tree.topLevelItemCount()):
            top = self.tree.topLevelItem(i)
            if top is not None:
                self._filter(top, needle)

    def _filter(self, item: QTreeWidgetItem, needle: str) -> bool:
        """Show `item` when it or a child matches; True when shown."""
        shown_child = False
        for i in range(item.childCount()):
            child = item.child(i)
            if child is not None and self._filter(child, needle):
                shown_child = True
        leaf = item.childCount() == 0
        shown = shown_child or not needle or (leaf and needle in item.text(0).lower())
        item.setHidden(not shown)
        if needle and shown_child:
            item.setExpanded(True)
        return shown

    def animation_names(self) -> list[str]:
        """The animations shown now (after the search), in order."""
        out: list[str] = []
        root = self.tree.topLevelItem(0)
        if root is None:
            return out
        for i in range(root.childCount()):
            group = root.child(i)
            if group is None or group.isHidden():
                continue
            for j in range(group.childCount()):
                leaf = group.child(j)
                if leaf is not None and not leaf.isHidden():
                    out.append(str(leaf.data(0, NAME_ROLE)))
        return out
