"""Importing motion into a project, one service for `studio import` and File ▸ Import: the
motion files to write and one Macro (AddMotion, then the clips) that undoes as a whole."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from studio.cli import main
from studio.core.time import TimeExpr
from studio.edit import AddCharacter, AddMotion, InsertClip, Macro
from studio.engine.library import builtin_library
from studio.formats import eml
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project
from studio.model.schedule import resolve
from studio.pipeline.motion_import import ImportResult, import_motion_file
from studio.pipeline.project_import import plan_import, write_files
from tools.make_golden import GOLDEN


def two_motions() -> ImportResult:
    """The library's walk and wave as if a file held them (their names clash with the library)."""
    library = builtin_library()
    return ImportResult(motions=[library["walk"], library["wave"]])


def john_walking() -> Project:
    project = Project(title="walk")
    Macro(
        "cast",
        [
            AddCharacter(Character("john", "John")),
            InsertClip(
                "john/lower_body", Clip("c1", TimeExpr.at(0), AnimationContent("walk"), 1.2)
            ),
        ],
    ).do(project)
    return project


def test_the_plan_changes_nothing_until_it_is_written_and_done(tmp_path: Path) -> None:
    project = john_walking()
    before = eml.to_bytes(project)
    path = tmp_path / "walk.eml"
    plan = plan_import(
        two_motions(), Path("mocap.bvh"), project, path, set(builtin_library()), "john"
    )
    assert eml.to_bytes(project) == before and not any(tmp_path.iterdir())
    assert [m.name for m in plan.motions] == ["walk_2", "wave_2"]  # the library's stay as they are
    assert [p for p, _data in plan.files] == [
        tmp_path / "walk.assets" / "walk_2.motion.json",
        tmp_path / "walk.assets" / "wave_2.motion.json",
    ]
    assert plan.macro.label == "Import mocap.bvh"
    assert [type(c) for c in plan.macro.children] == [AddMotion, AddMotion, InsertClip, InsertClip]


def test_done_the_clips_follow_each_other_saved_they_load_and_undone_all_is_gone(
    tmp_path: Path,
) -> None:
    project = john_walking()
    path = tmp_path / "walk.eml"
    plan = plan_import(
        two_motions(), Path("mocap.bvh"), project, path, set(builtin_library()), "john"
    )
    write_files(plan)
    plan.macro.do(project)
    eml.write(project, path)
    loaded = eml.read(path)
    assert {"walk_2", "wave_2"} <= set(loaded.library)
    names = json.loads((tmp_path / "walk.assets" / "walk_2.motion.json").read_text())
    assert names["name"] == "walk_2"
    schedule = resolve(loaded.project)
    placed = {c.content.name: (t.id, schedule.clip_ranges[c.id]) for t, c in loaded.project.clips()}
    walk_track, walk = placed["walk_2"]
    assert walk_track == "john/lower_body" and walk.start_s == pytest.approx(1.2)  # after c1
    wave_track, wave = placed["wave_2"]
    assert wave_track.startswith("john/") and wave.start_s >= 0.0
    plan.macro.undo(project)
    assert project.motions == [] and [c.id for _t, c in project.clips()] == ["c1"]


def test_a_start_time_places_the_first_clip_and_the_next_after_it(tmp_path: Path) -> None:
    project = john_walking()
    walks = ImportResult(motions=[builtin_library()["walk"]] * 2)
    plan = plan_import(walks, Path("m.bvh"), project, tmp_path / "p.eml", set(), "john", 3.0)
    plan.macro.do(project)
    starts = sorted(schedule_start for schedule_start in _starts(project, ("walk", "walk_2")))
    assert starts == pytest.approx([3.0, 3.0 + builtin_library()["walk"].duration_s])


def _starts(project: Project, names: tuple[str, ...]) -> list[float]:
    schedule = resolve(project)
    return [
        schedule.clip_ranges[c.id].start_s
        for _t, c in project.clips()
        if isinstance(c.content, AnimationContent) and c.content.name in names and c.id != "c1"
    ]


def test_without_a_character_the_motions_are_only_listed(tmp_path: Path) -> None:
    project = Project()
    plan = plan_import(two_motions(), Path("m.bvh"), project, tmp_path / "p.eml", set(), None)
    assert [type(c) for c in plan.macro.children] == [AddMotion, AddMotion]
    assert plan.placed == []


def test_studio_import_reads_a_wrz_and_lists_the_motion_in_the_project(tmp_path: Path) -> None:
    """A gzipped world (`.wrz`, the golden export) imports through the table; the saved project
    lists the motion (AddMotion, as the window does) and a new Actor plays it."""
    world = tmp_path / "golden.wrz"
    world.write_bytes(gzip.compress((GOLDEN / "scene.wrl").read_bytes()))
    assert len(import_motion_file(world).motions) == 1
    out = tmp_path / "imported.eml"
    assert main(["import", str(world), "-o", str(out)]) == 0
    loaded = eml.read(out)
    assert [m.name for m in loaded.project.motions] == ["golden_clock"]
    assert [c.name for c in loaded.project.characters] == ["Actor"]
    ((_track, clip),) = list(loaded.project.clips())
    assert isinstance(clip.content, AnimationContent) and clip.content.name == "golden_clock"
