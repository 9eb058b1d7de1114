"""The figures' tracks are evaluated only where they are read, and read as the full table on the
grid would give them (the default camera of a long project reads a few hundred times of it)."""

from __future__ import annotations

import numpy as np

from studio.core.time import TimeExpr
from studio.director.tracking import HEAD_JOINT, TRACK_HZ, FigureTracks, heading_deg
from studio.engine.evaluate import Evaluator
from studio.engine.library import builtin_library
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project, character_tracks
from studio.model.schedule import resolve


def walker() -> Project:
    p = Project()
    p.insert_character(0, Character("ann", "Ann", 2, heading_deg=170.0), character_tracks("ann"))
    p.track("ann/lower_body").clips.append(
        Clip("w", TimeExpr.at(0.5), AnimationContent("walk"), 1.1, 30)
    )
    turn = AnimationContent("turn_left", turn_deg=120.0)
    p.track("ann/whole_body").clips.append(Clip("t", TimeExpr.at(12.0), turn, 1.0))
    return p


def test_reads_equal_the_full_grid_and_evaluate_only_what_they_need() -> None:
    project = walker()
    schedule = resolve(project)
    tracks = FigureTracks(project, schedule)
    times = np.array([0.0, 0.37, 3.333, 12.49, 13.0, 20.02, schedule.duration_s + 5.0])
    grid = tracks.grid_s
    ev = Evaluator(project, builtin_library(), schedule)
    pose = ev.pose("ann", grid)
    skeleton = pose.skeleton
    joints = skeleton.global_transforms(pose.rotations, pose.root_translation).joint_positions
    full_root = np.asarray(pose.root_translation).reshape(-1, 3)
    full_head = joints[:, skeleton.index(HEAD_JOINT)]
    full_turn = np.degrees(np.unwrap(np.radians(heading_deg(ev, project.characters[0], grid))))
    for axis in range(3):
        np.testing.assert_allclose(
            tracks.root("ann", times)[:, axis],
            np.interp(times, grid, full_root[:, axis]),
            atol=1e-9,
        )
        np.testing.assert_allclose(
            tracks.head("ann", times)[:, axis],
            np.interp(times, grid, full_head[:, axis]),
            atol=1e-9,
        )
    turned = tracks.heading("ann", times) - np.interp(times, grid, full_turn)
    np.testing.assert_allclose((turned + 180.0) % 360.0 - 180.0, 0.0, atol=1e-6)
    evaluated = int((~np.isnan(tracks._tables["ann"][2])).sum())
    assert evaluated <= 2 * len(times) < len(grid) / 10  # not the project's whole length
    assert len(grid) > schedule.duration_s * TRACK_HZ
