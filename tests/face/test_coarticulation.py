"""Co-articulation (EML's model) and lip-sync: the keys follow the phonemes, peak at each
phoneme's middle, return to neutral before silence, and land on the track as one undo step."""

from __future__ import annotations

import copy

import pytest

from studio.core.time import TimeExpr
from studio.edit.keys import SetKey
from studio.face.coarticulation import CoarticulationModel, viseme_keys, viseme_weights_at
from studio.face.lipsync import lipsync_commands
from studio.face.visemes import MINIMAL, MPEG4
from studio.model.content import SpeechContent
from studio.model.kinds import VisemeSet
from studio.model.markup import Markup
from studio.model.project import Character, Clip, Project, VisemeKey, character_tracks
from studio.model.speech_timing import SpeechTiming, TimedUnit


def timing(*phonemes: tuple[str, float], gap_after: dict[int, float] | None = None) -> SpeechTiming:
    """Phonemes back to back from 0 (with optional pauses after some), SIL included."""
    units, t = [], 0.0
    for i, (text, duration_s) in enumerate(phonemes):
        units.append(TimedUnit(text, t, t + duration_s))
        t += duration_s + (gap_after or {}).get(i, 0.0)
    return SpeechTiming(words=(), phonemes=tuple(units), duration_s=t)


# "top tea" then a pause; in the minimal set only AO (o) and IY (i) show.
TOP_TEA = timing(("T", 0.1), ("AO", 0.2), ("P", 0.1), ("T", 0.1), ("IY", 0.2), ("SIL", 0.3))


def weights(keys: list[VisemeKey], t: float) -> dict[str, float]:
    return viseme_weights_at(keys, t)


def test_keys_are_sorted_absolute_and_inside_the_speech() -> None:
    keys = viseme_keys(TOP_TEA, MINIMAL, start_s=2.0)
    times = [k.time.offset_s for k in keys]
    assert times == sorted(times)
    assert all(k.time.is_absolute for k in keys)
    assert times[0] >= 2.0 and times[-1] <= 2.0 + TOP_TEA.duration_s
    assert all(0.0 <= k.weight <= 1.0 for k in keys)


def test_full_amplitude_at_each_phonemes_middle_and_nothing_else_shows() -> None:
    keys = viseme_keys(TOP_TEA, MINIMAL, start_s=2.0)
    assert weights(keys, 2.0 + 0.2) == pytest.approx({"o": 1.0, "i": 0.0})  # AO: 0.1..0.3
    assert weights(keys, 2.0 + 0.6) == pytest.approx({"o": 0.0, "i": 1.0})  # IY: 0.5..0.7


def test_the_face_moves_from_one_viseme_to_the_next_across_dropped_consonants() -> None:
    keys = viseme_keys(TOP_TEA, MINIMAL, start_s=0.0)
    w = weights(keys, 0.4)  # halfway from AO's middle (0.2) to IY's middle (0.6)
    assert w["o"] == pytest.approx(0.5) and w["i"] == pytest.approx(0.5)
    assert {k.viseme for k in keys} == {"o", "i"}  # T and P make no keys


def test_the_keys_sit_on_phoneme_starts_middles_and_the_end_before_silence() -> None:
    keys = viseme_keys(TOP_TEA, MINIMAL, start_s=0.0)
    events = {0.1, 0.2, 0.5, 0.6, 0.7}  # AO start, middle; IY start, middle, end
    assert {round(k.time.offset_s, 6) for k in keys} == events


def test_before_silence_the_face_is_neutral_by_the_phonemes_end() -> None:
    keys = viseme_keys(TOP_TEA, MINIMAL, start_s=0.0)
    assert all(w == 0.0 for w in weights(keys, 0.7).values())  # IY ends, SIL follows
    assert all(w == 0.0 for w in weights(keys, 0.9).values())
    assert weights(keys, 0.65)["i"] == pytest.approx(0.5)


def test_a_pause_between_phonemes_is_silence() -> None:
    line = timing(("AA", 0.2), ("IY", 0.2), gap_after={0: 0.3})
    keys = viseme_keys(line, MINIMAL, start_s=0.0)
    assert all(w == 0.0 for w in weights(keys, 0.35).values())
    assert weights(keys, 0.1)["a"] == pytest.approx(1.0)
    assert weights(keys, 0.6)["i"] == pytest.approx(1.0)


def test_the_minimal_set_drops_consonants() -> None:
    consonants = timing(("P", 0.1), ("S", 0.1), ("T", 0.1), ("K", 0.1))
    assert viseme_keys(consonants, MINIMAL, start_s=0.0) == []
    assert {k.viseme for k in viseme_keys(consonants, MPEG4, start_s=0.0)} == {"pbm", "sz", "td", "kg"}  # fmt: skip


def test_a_repeated_viseme_holds_instead_of_dipping() -> None:
    keys = viseme_keys(timing(("AA", 0.2), ("AH", 0.2)), MINIMAL, start_s=0.0)
    assert weights(keys, 0.2)["a"] == pytest.approx(1.0)


def test_strength_scales_the_mouth() -> None:
    lazy = CoarticulationModel(strength=0.5)
    keys = viseme_keys(timing(("AA", 0.2)), MINIMAL, start_s=0.0, model=lazy)
    assert weights(keys, 0.1)["a"] == pytest.approx(0.5)
    loud = CoarticulationModel(amplitudes={"a": 0.7}, strength=2.0)
    assert max(k.weight for k in loud.keys(timing(("AA", 0.2)), MINIMAL, 0.0)) == 1.0


# -- lip-sync onto a project ----------------------------------------------------------------


@pytest.fixture
def project() -> Project:
    p = Project()
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    speech = Clip("s1", TimeExpr.at(1.0), SpeechContent(Markup.plain("top tea")))
    p.track("john/speech").clips.append(speech)
    return p


def test_lipsync_puts_the_keys_on_the_speakers_viseme_track_and_one_undo_removes_them(
    project: Project,
) -> None:
    before = copy.deepcopy(project)
    macro = lipsync_commands(project, "s1", TOP_TEA, schedule_start_s=1.0)
    macro.do(project)
    keys = project.track("john/viseme").keys
    assert keys == viseme_keys(TOP_TEA, MINIMAL, start_s=1.0)
    assert min(k.time.offset_s for k in keys) >= 1.0
    macro.undo(project)
    assert project == before


def test_lipsync_again_replaces_the_keys_in_the_lines_span_and_keeps_others(
    project: Project,
) -> None:
    track = project.track("john/viseme")
    outside = VisemeKey(TimeExpr.at(5.0), "a", 0.5)
    SetKey(track.id, outside).do(project)
    lipsync_commands(project, "s1", TOP_TEA, 1.0).do(project)
    lipsync_commands(project, "s1", TOP_TEA, 1.0).do(project)
    assert len(track.keys) == 1 + len(viseme_keys(TOP_TEA, MINIMAL, 1.0))
    assert outside in track.keys


def test_lipsync_in_the_project_time_of_a_schedule_with_an_origin(project: Project) -> None:
    lipsync_commands(project, "s1", TOP_TEA, 1.5, origin_s=-0.5).do(project)
    assert min(k.time.offset_s for k in project.track("john/viseme").keys) == pytest.approx(1.1)


def test_lipsync_with_a_set_the_project_does_not_use_is_refused(project: Project) -> None:
    with pytest.raises(ValueError, match="minimal viseme set"):
        lipsync_commands(project, "s1", TOP_TEA, 1.0, viseme_set=VisemeSet.MPEG4)
    body = Clip("w1", TimeExpr.at(0.0), project.clip("s1").content)
    project.track("john/lower_body").clips.append(body)
    with pytest.raises(ValueError, match="not a line of speech"):
        lipsync_commands(project, "w1", TOP_TEA, 1.0)
