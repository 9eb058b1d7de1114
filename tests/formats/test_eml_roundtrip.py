"""EML round trips: the paper's example keeps its meaning; any project saves, loads and saves to
the same bytes, and what the studio writes is valid against its own schema."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings

from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.formats.xml_source import parse_bytes
from studio.model.project import Project
from studio.model.schedule import resolve
from studio.model.summary import summarize
from tests.strategies import projects


def _meaning(project: Project) -> dict[str, object]:
    info = summarize(project, resolve(project))
    info.pop("title")
    return info


def test_paper_example_saves_back_with_the_same_meaning(
    hello_world_path: Path, tmp_path: Path
) -> None:
    original = eml.read(hello_world_path).project
    saved = tmp_path / "again.eml"
    eml.write(original, saved)
    again = eml.read(saved).project
    assert _meaning(again) == _meaning(original)
    assert to_bytes(again) == saved.read_bytes()


def test_paper_example_reads_as_the_paper_says(hello_world_path: Path) -> None:
    project = eml.read(hello_world_path).project
    speech = project.track("actor/speech").clips
    assert [c.name for c in speech] == ["Hello world!"]
    gestures = project.track("actor/gesture").clips
    assert [str(g.start) for g in gestures] == ["t1-0.1s", "t2"]
    assert all(g.content.handedness.value == "right" for g in gestures)  # type: ignore[union-attr]
    (joy,) = project.track("actor/expression").keys
    assert str(joy.time) == "t1" and joy.weight == 1.0


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(projects())
def test_any_project_saves_loads_and_saves_to_the_same_bytes(project: Project) -> None:
    first = to_bytes(project)
    loaded = eml.read_bytes(first, "generated.eml").project
    assert to_bytes(loaded) == first
    assert loaded == project


@settings(max_examples=60, deadline=None)
@given(projects())
def test_what_the_studio_writes_is_valid_against_the_schema(project: Project) -> None:
    assert eml.schema_problems(parse_bytes(to_bytes(project), "generated.eml")) == []


def test_save_is_atomic_and_keeps_a_backup(hello_world_path: Path, tmp_path: Path) -> None:
    project = eml.read(hello_world_path).project
    target = tmp_path / "p.eml"
    eml.write(project, target)
    first = target.read_bytes()
    project.title = "Second version"
    eml.write(project, target)
    assert b"Second version" in target.read_bytes()
    assert (tmp_path / "p.eml~").read_bytes() == first
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.eml", "p.eml~"]


def test_studio_written_examples_are_in_canonical_form() -> None:
    from tests.conftest import EXAMPLES

    path = EXAMPLES / "walk_and_wave.eml"
    assert to_bytes(eml.read(path).project) == path.read_bytes()
