"""What an edit changed on the timeline, so that the canvas refreshes only those lanes: the clips
whose times (or words) differ between the schedule a canvas last drew and the new one, the key
tracks whose key times differ, and the registration conflicts kept up to date by
studio.engine.conflict_cache. Pure Python, no Qt (canvas.py's `rebuild` uses it).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from dataclasses import dataclass

from studio.edit import Change
from studio.engine.conflict_cache import ConflictIndex
from studio.engine.library import MotionLibrary
from studio.model.project import Project, Track
from studio.model.schedule import Schedule
from studio.timeline.lanes import ConflictTexts, Lane, relation_links, track_stack


@dataclass(frozen=True)
class Refresh:
    """Which lanes an edit touched: those to fill again (`content`: their tracks' clips or keys
    changed) and those only to paint again (`repaint`: a clip's conflicts changed)."""

    content: frozenset[str]
    repaint: frozenset[str]
    moved: frozenset[str] = frozenset()
    """The clips whose times changed (their relations' links are drawn again)."""


class LiveConflictTexts(ConflictTexts):
    """ConflictTexts over a ConflictIndex's `of`, which the index keeps up to date in place:
    one object for as long as the project is open, so lanes whose conflicts did not change
    keep the images they were painted into."""

    def __init__(self, project: Project, index: ConflictIndex) -> None:  # no super(): no list
        self._project, self._of = project, index.of
        self.index = index

    @property
    def project(self) -> Project:
        return self._project

    def update(self, project: Project, library: MotionLibrary, schedule: Schedule) -> set[str]:
        """The clips whose conflicts may have changed since the last update."""
        changed = self.index.update(project, library, schedule)
        self._project, self._of = project, self.index.of  # a full pass makes a new dict
        return changed

    def renewed(self) -> LiveConflictTexts:
        """Another object over the same conflicts: the lanes given it paint themselves again
        (their images are kept by the identity of what they show), the others keep theirs."""
        return LiveConflictTexts(self._project, self.index)


def plan_refresh(
    drawn: Schedule,
    now: Schedule,
    change: Change,
    texts: LiveConflictTexts,
    library: MotionLibrary,
    track_of: dict[str, str],
) -> Refresh | None:
    """The lanes `change` touched, from the schedule last drawn to `now`, with the conflicts
    brought up to date; None where every lane is to be refreshed."""
    project, of = texts.project, texts.index.of
    retimed = retimed_clips(drawn, now)
    edited = {i for i in change.ids if i in track_of}
    reconflicted = texts.index.update_some(
        project, library, now, retimed, edited, set(change.tracks)
    )
    if texts.index.of is not of:
        return None  # worked out in full: lanes with older texts would read the old ones
    content = touched_tracks(change, retimed, track_of)
    repaint = touched_tracks(Change(), reconflicted, track_of)
    if content is None or repaint is None:
        return None
    content |= retimed_key_tracks(drawn, now)
    return Refresh(frozenset(content), frozenset(repaint - content), frozenset(retimed))


def relaid(lanes: list[Lane], project: Project, schedule: Schedule, tracks: set[str]) -> list[Lane]:
    """`lanes` with the tracks in `tracks` stacked again (as many rows as their clips overlap):
    layout_lanes' rows, without going through the tracks nobody touched."""
    by_id = {t.id: t for t in project.tracks if t.id in tracks}
    out: list[Lane] = []
    for lane in lanes:
        track = by_id.get(lane.track_id or "")
        if track is None:
            out.append(lane)
        elif lane.level == 0:
            stack = track_stack(schedule, track)
            out += [
                dataclasses.replace(
                    lane, label=lane.label if level == 0 else "", level=level, stack=stack
                )
                for level in range(stack)
            ]
    return out


def retimed_clips(drawn: Schedule, now: Schedule) -> set[str]:
    """The clips whose range or words differ between the two schedules (added or removed ones
    among them). Unchanged entries are the very objects the incremental solve kept, so this is
    a pass of identity tests."""
    found = {c for c in drawn.clip_ranges.keys() ^ now.clip_ranges.keys()}
    old_ranges, old_words = drawn.clip_ranges, drawn.words
    found.update(
        c for c, r in now.clip_ranges.items() if (o := old_ranges.get(c)) is not r and o != r
    )
    found.update(c for c in drawn.words.keys() ^ now.words.keys())
    found.update(c for c, w in now.words.items() if (o2 := old_words.get(c)) is not w and o2 != w)
    return found


def retimed_key_tracks(drawn: Schedule, now: Schedule) -> set[str]:
    """The tracks with a key whose time differs (or that gained or lost one)."""
    old = drawn.key_times
    found = {k[0] for k in old.keys() ^ now.key_times.keys()}
    found.update(k[0] for k, t in now.key_times.items() if old.get(k) != t)
    return found


def touched_tracks(
    change: Change,
    clips: Iterable[str],
    track_of: dict[str, str],
) -> set[str] | None:
    """The tracks whose lanes show something `change` or the retimed/reconflicted `clips`
    changed; None when one of them is on no lane the canvas knows (refresh them all)."""
    tracks = set(change.tracks)
    for cid in {*clips, *change.ids}:
        track = track_of.get(cid)
        if track is not None:
            tracks.add(track)
        elif cid not in change.ids:
            return None  # a clip whose track the canvas has not seen
    return tracks


Link = tuple[tuple[float, float], tuple[float, float], str]


class RelationLinks:
    """relation_links (lanes.py) kept up to date: after an edit only the relations of the clips
    it moved are linked again, each through relation_links on a project of just its two clips
    (all of their track's where it is stacked: which row a clip is drawn on depends on the
    others)."""

    def __init__(self) -> None:
        self._by_relation: dict[int, Link] | None = None

    def full(self, project: Project, schedule: Schedule, lanes: list[Lane]) -> list[Link]:
        links = relation_links(project, schedule, lanes)
        on_lanes = {lane.track_id for lane in lanes if lane.track_id}
        track_of = {
            c.id: tid for t in project.tracks for tid in [t.id] if tid in on_lanes for c in t.clips
        }
        shown = [
            i
            for i, r in enumerate(project.relations)
            if r.a in schedule.clip_ranges
            and r.b in schedule.clip_ranges
            and r.a in track_of
            and r.b in track_of
        ]
        self._by_relation = (
            dict(zip(shown, links, strict=True)) if len(shown) == len(links) else None
        )
        return links

    def update(
        self,
        project: Project,
        schedule: Schedule,
        lanes: list[Lane],
        clips: frozenset[str],
        track_of: dict[str, str],
    ) -> list[Link] | None:
        """The links after the `clips` moved; None: link them all again (`full`)."""
        if self._by_relation is None:
            return None
        if not clips:
            return [self._by_relation[i] for i in sorted(self._by_relation)]
        stacked = {lane.track_id for lane in lanes if lane.stack > 1}
        for i, r in enumerate(project.relations):
            if r.a not in clips and r.b not in clips:
                continue
            if i not in self._by_relation:
                return None  # a relation that was not shown: what it needs may have changed
            pair = {r.a, r.b}
            homes = {track_of.get(r.a), track_of.get(r.b)}
            tracks = [
                Track(
                    t.kind,
                    t.character_id,
                    t.channel,
                    ([] if t.id not in homes else list(t.clips))
                    if t.id in stacked
                    else [c for c in t.clips if c.id in pair]
                    if t.id in homes
                    else [],
                )
                for t in project.tracks
            ]
            # Only the pair's own tracks count as stacked: the rows of the others do not move.
            rows = [
                lane
                if lane.stack <= 1 or lane.track_id in homes
                else dataclasses.replace(lane, stack=1)
                for lane in lanes
            ]
            found = relation_links(Project(tracks=tracks, relations=[r]), schedule, rows)
            if len(found) != 1:
                return None
            self._by_relation[i] = found[0]
        return [self._by_relation[i] for i in sorted(self._by_relation)]
