"""The peers' files on a character's lanes: a Papagayo .pgo, a Rhubarb TSV/JSON/XML and a MOHO
.dat saying the same mouth shapes at the same times put the same viseme keys on the lane; and the
studio's lines come out as Rhubarb TSV/JSON. The files follow the formats' documentation:
Papagayo-NG's "lipsync version 1" save format, Rhubarb Lip Sync's README (Output formats) and
the MOHO switch file as Papagayo and Rhubarb write it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from studio.core.errors import InputError
from studio.formats.lipsync import mouths, papagayo, rhubarb
from studio.formats.lipsync.place import import_lipsync, read_cues, rhubarb_export
from studio.model.kinds import VisemeSet
from studio.model.project import Project, Settings, VisemeKey
from studio.model.schedule import resolve
from studio.speech.project_speech import speak_project, timings_of

FPS = 24
# "Hi, Bob": (frame, Preston Blair mouth, Rhubarb mouth)
SHAPES = [(0, "rest", "X"), (3, "etc", "B"), (6, "AI", "D"), (12, "MBP", "A"), (15, "O", "E"),
          (20, "MBP", "A"), (24, "rest", "X")]  # fmt: skip
END_FRAME = 30

PGO = """lipsync version 1
hi_bob.wav
24
30
1
\tVoice 1
\tHi Bob
\t1
\t\tHi Bob
\t\t3
\t\t23
\t\t2
\t\t\tHi 3 11 2
\t\t\t\t3 etc
\t\t\t\t6 AI
\t\t\tBob 12 23 3
\t\t\t\t12 MBP
\t\t\t\t15 O
\t\t\t\t20 MBP
"""


def _write(tmp_path: Path) -> dict[str, Path]:
    files = {"pgo": tmp_path / "hi.pgo", "tsv": tmp_path / "hi.tsv", "dat": tmp_path / "hi.dat"}
    files["pgo"].write_text(PGO)
    tsv = [f"{f / FPS:.2f}\t{r}" for f, _, r in SHAPES] + [f"{END_FRAME / FPS:.2f}\tX"]
    files["tsv"].write_text("\n".join(tsv) + "\n")
    dat = ["MohoSwitch1"] + [f"{f + 1} {pb}" for f, pb, _ in SHAPES]
    files["dat"].write_text("\n".join(dat) + "\n")
    files["json"] = tmp_path / "hi.json"
    cues = [
        {"start": round(f / FPS, 2), "end": round(e / FPS, 2), "value": r}
        for (f, _, r), (e, _, _) in zip(SHAPES, [*SHAPES[1:], (END_FRAME, "", "")], strict=True)
    ]
    files["json"].write_text(json.dumps({"metadata": {"duration": 1.25}, "mouthCues": cues}))
    return files


def _keys(project: Project) -> list[tuple[float, str, float]]:
    track = project.track("anna/viseme")
    return [
        (round(k.time.offset_s, 2), k.viseme, round(k.weight, 2))
        for k in track.keys
        if isinstance(k, VisemeKey)
    ]


@pytest.mark.parametrize("viseme_set", [VisemeSet.MINIMAL, VisemeSet.MPEG4])
def test_the_same_mouths_from_each_tool_give_the_same_keys(
    tmp_path: Path, viseme_set: VisemeSet
) -> None:
    files = _write(tmp_path)
    got = {}
    for kind, path in files.items():
        project = Project(settings=Settings(viseme_set=viseme_set))
        placed = import_lipsync(project, path, "Anna", 0.0, fps=FPS)
        placed.macro.do(project)
        assert not placed.warnings
        got[kind] = _keys(project)
    assert got["pgo"], "the import put no keys on the lane"
    # Rhubarb's times are rounded to 10 ms, so compare at that resolution.
    for kind in ("tsv", "dat", "json"):
        assert len(got[kind]) == len(got["pgo"]), kind
        for a, b in zip(got[kind], got["pgo"], strict=True):
            assert a[1] == b[1] and abs(a[0] - b[0]) <= 0.011, (kind, a, b)
            assert abs(a[2] - b[2]) <= 0.05, (kind, a, b)
    # "Bob" closes the lips at frame 12: 0.5 s, the MPEG-4 set's pbm (the minimal set's mouth
    # is carried across the consonant, as for speech).
    if viseme_set is VisemeSet.MPEG4:
        assert any(t == 0.5 and v == "pbm" for t, v, _ in got["pgo"])


def test_a_papagayo_project_becomes_a_line_with_its_words(tmp_path: Path) -> None:
    files = _write(tmp_path)
    project = Project()
    import_lipsync(project, files["pgo"], "Anna", 2.0).macro.do(project)
    speech = speak_project(project)
    schedule = resolve(project, timings_of(project, speech))
    words = schedule.words["s1"]
    assert [w.text for w in words] == ["Hi", "Bob"]
    assert words[1].start_s == pytest.approx(2.0 + 12 / FPS)


def test_rhubarb_xml_reads_like_its_json(tmp_path: Path) -> None:
    xml = tmp_path / "hi.xml"
    xml.write_text(
        '<?xml version="1.0" encoding="utf-8"?><rhubarbResult><metadata><soundFile>hi.wav'
        "</soundFile><duration>0.47</duration></metadata><mouthCues>"
        '<mouthCue start="0.00" end="0.05">X</mouthCue><mouthCue start="0.05" end="0.27">D'
        '</mouthCue><mouthCue start="0.27" end="0.47">X</mouthCue></mouthCues></rhubarbResult>'
    )
    assert read_cues(xml)[0] == [
        mouths.Cue(0.0, 0.05, "X"),
        mouths.Cue(0.05, 0.27, "D"),
        mouths.Cue(0.27, 0.47, "X"),
    ]


def test_a_broken_file_says_where(tmp_path: Path) -> None:
    bad = tmp_path / "bad.pgo"
    bad.write_text("lipsync version 1\nx.wav\ntwenty-four\n")
    with pytest.raises(InputError) as caught:
        papagayo.read(bad)
    assert "bad.pgo:3:1" in caught.value.lines()[0]
    tsv = tmp_path / "bad.tsv"
    tsv.write_text("0.00\tX\noops\n")
    with pytest.raises(InputError):
        rhubarb.read(tsv)


def test_the_studio_exports_rhubarb_tsv_and_json(tmp_path: Path) -> None:
    files = _write(tmp_path)
    project = Project()
    import_lipsync(project, files["pgo"], "Anna", 0.0).macro.do(project)
    speech = speak_project(project)
    schedule = resolve(project, timings_of(project, speech))
    out = tmp_path / "out.tsv"
    out.write_bytes(rhubarb_export(project, speech, schedule))
    cues = rhubarb.read(out)
    # What went in comes out: the same Rhubarb mouths at the same frames.
    assert [(round(c.start_s * FPS), c.mouth) for c in cues] == [(f, r) for f, _, r in SHAPES]
    data = json.loads(rhubarb_export(project, speech, schedule, as_json=True))
    assert data["mouthCues"][0] == {"start": 0.0, "end": 0.12, "value": "X"}
    assert data["metadata"]["duration"] == pytest.approx(END_FRAME / FPS, abs=0.01)
