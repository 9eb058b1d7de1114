"""Bad input: every file the studio cannot use gets `FILE:LINE:COL: message` lines, and no crash."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from studio.core.errors import InputError
from studio.formats import eml
from studio.formats.xml_source import MAX_FILE_BYTES

# (name, document, expected line, expected column, words the message must contain)
CASES = [
    ("not_xml", b"hello, this is not xml", 1, 1, "not well-formed XML"),
    ("empty", b"", 1, 1, "empty"),
    ("not_eml", b"<html><body/></html>", 1, 1, "root element is <html>"),
    ("broken_xml", b"<eml>\n  <character id='a'>\n</eml>", 3, 7, "mismatch"),
    (
        "unknown_element",
        b"<eml>\n  <character id='a'/>\n  <foo/>\n</eml>",
        3,
        3,
        "unknown element <foo>",
    ),
    (
        "unknown_attribute",
        b"<eml>\n  <character id='a' colour='red'/>\n</eml>",
        2,
        21,
        "unknown attribute 'colour'",
    ),
    (
        "unknown_time_id",
        b"<eml>\n<voice-text time='t9'>Hi</voice-text>\n</eml>",
        2,
        13,
        "unknown time id 't9'",
    ),
    (
        "time_cycle",
        b"<eml>\n<gesture-key time='t2' timeId='t1' duration='1' handedness='left'/>\n"
        b"<gesture-key time='t1' timeId='t2' duration='1' handedness='left'/>\n</eml>",
        2,
        14,
        "depends on itself: t2 -> t1 -> t2",
    ),
    (
        "marker_cycle",
        b"<eml>\n<voice-text time='t2'>Hello <tm name='t2'/>world</voice-text>\n</eml>",
        2,
        13,
        "depends on itself",
    ),
    (
        "negative_duration",
        b"<eml>\n<gesture-key time='0' duration='-0.2' handedness='right'/>\n</eml>",
        2,
        23,
        "cannot be negative",
    ),
    (
        "hand_that_does_not_exist",
        b"<eml>\n<gesture-key time='0' duration='0.2' handedness='middle'/>\n</eml>",
        2,
        38,
        "'handedness' = 'middle' is not one of: left, right, both",
    ),
    (
        "value_out_of_range",
        b"<eml>\n<body-set-control-parameter time='0' parameterId='Joy' value='1.5'/>\n</eml>",
        2,
        56,
        "out of range",
    ),
    (
        "unknown_parameter",
        b"<eml>\n<body-set-control-parameter time='0' parameterId='Happiness' value='1'/>\n</eml>",
        2,
        38,
        "unknown control parameter 'Happiness'",
    ),
    (
        "duplicate_id",
        b"<eml>\n<character id='a'/>\n<character id='a'/>\n</eml>",
        3,
        12,
        "already used",
    ),
    (
        "bad_time",
        b"<eml>\n<voice-text time='soon!'>x</voice-text>\n</eml>",
        2,
        13,
        "bad time value",
    ),
    (
        "unknown_character",
        b"<eml>\n<timeline><track kind='speech' character='zed'/></timeline>\n</eml>",
        2,
        32,
        "unknown character 'zed'",
    ),
    (
        "relation_to_unknown_clip",
        b"<eml>\n<voice-text id='s1'>Hi</voice-text>\n"
        b"<relations><relation a='s1' b='c9' type='meets'/></relations>\n</eml>",
        3,
        29,
        "unknown clip 'c9'",
    ),
    (
        "newer_version",
        b'<eml version="7"/>',
        1,
        6,
        "newer studio",
    ),
    (
        "xml_bomb",
        b'<?xml version="1.0"?>\n<!DOCTYPE lolz [\n <!ENTITY lol "lol">\n'
        b' <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">\n'
        b' <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">\n]>\n'
        b"<eml><voice-text>&lol3;</voice-text></eml>",
        2,
        1,
        "DOCTYPE declarations are not allowed",
    ),
    (
        "external_dtd_is_never_read",
        b'<?xml version="1.0"?>\n<!DOCTYPE eml SYSTEM "file:///etc/passwd">\n<eml/>',
        2,
        1,
        "DOCTYPE",
    ),
    (
        "external_entity",
        b'<?xml version="1.0"?>\n<!DOCTYPE eml [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
        b"<eml><voice-text>&x;</voice-text></eml>",
        2,
        1,
        "DOCTYPE",
    ),
]


@pytest.mark.parametrize(
    ("name", "data", "line", "column", "words"), CASES, ids=[c[0] for c in CASES]
)
def test_bad_input_is_reported_with_its_place(
    tmp_path: Path, name: str, data: bytes, line: int, column: int, words: str
) -> None:
    path = tmp_path / f"{name}.eml"
    path.write_bytes(data)
    with pytest.raises(InputError) as caught:
        eml.read(path)
    first = caught.value.problems[0]
    assert first.format().startswith(f"{path}:{line}:{column}: "), first.format()
    assert words in first.message


def test_every_problem_gets_its_own_line(tmp_path: Path) -> None:
    path = tmp_path / "many.eml"
    path.write_bytes(
        b"<eml>\n  <character id='a' colour='red'/>\n  <foo/>\n"
        b"  <gesture-key time='0' duration='0.2' handedness='middle'/>\n</eml>"
    )
    with pytest.raises(InputError) as caught:
        eml.read(path)
    lines = caught.value.lines()
    assert [ln.split(":")[1] for ln in lines] == ["2", "3", "4"]


def test_two_gigabyte_file_is_refused_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "huge.eml"
    with open(path, "wb") as f:  # sparse: takes no disk space
        f.truncate(2 * 1024**3)
    with pytest.raises(InputError) as caught:
        eml.read(path)
    assert "2.0 GB, over the" in caught.value.problems[0].message
    assert os.path.getsize(path) > MAX_FILE_BYTES


def test_missing_file_and_folder(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        eml.read(tmp_path / "absent.eml")
    with pytest.raises(InputError, match="folder"):
        eml.read(tmp_path)


def test_unknown_speech_markup_is_a_warning_and_its_text_is_kept() -> None:
    result = eml.read_bytes(
        b"<eml><voice-text>Hello <whisper>quiet</whisper> world</voice-text></eml>", "w.eml"
    )
    warnings = eml.warnings_of(result)
    assert len(warnings) == 1 and "<whisper>" in warnings[0].message
    clip = result.project.clip("s1")
    assert clip.name == "Hello quiet world"


def test_empty_voice_text_is_a_warning() -> None:
    result = eml.read_bytes(b"<eml><voice-text time='0'/></eml>", "e.eml")
    assert any("empty <voice-text>" in w.message for w in eml.warnings_of(result))


def test_the_schema_rejects_what_the_reader_rejects() -> None:
    """Both checks run on every load; for structural faults they agree."""
    from studio.formats.xml_source import parse_bytes

    for data in (
        b"<eml><foo/></eml>",
        b"<eml><character id='a' colour='red'/></eml>",
        b"<eml><gesture-key time='0' duration='0.2' handedness='middle'/></eml>",
        b"<eml><timeline><track kind='camera' character='a'/></timeline></eml>",
    ):
        assert eml.schema_problems(parse_bytes(data, "x.eml")), data
