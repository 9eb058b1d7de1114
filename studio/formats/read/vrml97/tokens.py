"""VRML97 source: bytes to text (gzip, UTF-8), the header check, then the tokens.

Tokens come from one compiled pattern scanned over the whole text.

Each token keeps its 1-based line and column, so the parser can name the place of anything it
refuses. Commas are white space in VRML97; strings are decoded (`\\"` and `\\\\`) here.
"""

from __future__ import annotations

import math
import re
import zlib
from pathlib import Path
from typing import Final, NamedTuple

from studio.core.errors import InputError, Problem, Severity, SourceLocation
from studio.core.files import read_input_bytes

HEADER: Final = "#VRML V2.0 utf8"
MAX_FILE_BYTES: Final = 64 * 1024 * 1024
"""Worlds larger than this (after gunzip) are refused; Nancy is 120 KB."""

NUMBER: Final = "number"
STRING: Final = "string"
NAME: Final = "name"
PUNCT: Final = "punct"
EOF: Final = "eof"


class Token(NamedTuple):
    """One token: its kind, its text (decoded for strings) and where it starts."""

    kind: str
    text: str
    line: int
    column: int


# VRML97 (ISO/IEC 14772-1, 5.1.2): an Id may not start with a digit, + - . and may not hold
# control characters, space, " # ' , . [ \ ] { } or DEL anywhere.
_ID_FIRST = r"[^\x00-\x20\"#'+,\-.\[\\\]{}\x7f0-9]"
_ID_REST = r"[^\x00-\x20\"#',.\[\\\]{}\x7f]*"
_NUMBER = r"[+-]?(?:0[xX][0-9a-fA-F]+|(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)"

_MASTER = re.compile(
    r"(?P<ws>[\s,]+)"
    r"|(?P<comment>\#[^\n]*)"
    r'|(?P<string>"(?:[^"\\]|\\.)*")'
    r'|(?P<badstring>")'
    rf"|(?P<number>{_NUMBER})"
    rf"|(?P<name>{_ID_FIRST}{_ID_REST})"
    r"|(?P<punct>[{}\[\].])"
    r"|(?P<bad>.)",
    re.DOTALL,
)
_ESCAPE = re.compile(r"\\(.)", re.DOTALL)


def check_header(text: str, file: str) -> None:
    """Refuse anything that does not start with the VRML97 header, saying what it looks like."""
    first = text.split("\n", 1)[0].strip()
    if first.startswith(HEADER):
        return
    if first.startswith("#VRML V1.0"):
        message = f"this is a VRML 1.0 file ({first!r}); only VRML97 files ('{HEADER}') can be read"
    elif first.startswith("#VRML"):
        message = f"unsupported VRML header {first!r}; expected '{HEADER}'"
    elif first.startswith("#X3D"):
        message = f"this is an X3D classic-encoding file ({first!r}), not VRML97 ('{HEADER}')"
    elif first.startswith("<"):
        message = (
            f"this looks like an XML file (X3D?), not VRML97: the first line must be '{HEADER}'"
        )
    else:
        message = f"not a VRML97 file: the first line must be '{HEADER}'"
    raise InputError.at(file, 1, 1, message)


def _decode_string(raw: str) -> str:
    inner = raw[1:-1]
    return _ESCAPE.sub(r"\1", inner) if "\\" in inner else inner


def tokenize(text: str, file: str) -> list[Token]:
    """Split `text` into tokens (ending with an EOF token); raise InputError at a bad character.

    Line ends are normalised first (CR LF and lone CR become LF), so columns count characters
    from the start of the line, a tab counting as one.
    """
    if text.startswith("\ufeff"):
        text = text[1:]
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    check_header(text, file)
    tokens: list[Token] = []
    append = tokens.append
    line = 1
    line_start = 0
    for m in _MASTER.finditer(text):
        kind = m.lastgroup
        start = m.start()
        if kind == "ws" or kind == "comment" or kind == "string":
            if kind == "string":
                append(Token(STRING, _decode_string(m.group()), line, start - line_start + 1))
            end = m.end()
            newlines = text.count("\n", start, end)
            if newlines:
                line += newlines
                line_start = text.rfind("\n", start, end) + 1
        elif kind == "number" or kind == "name" or kind == "punct":
            append(Token(kind, m.group(), line, start - line_start + 1))
        elif kind == "badstring":
            raise InputError.at(
                file, line, start - line_start + 1, "unterminated string: no closing '\"'"
            )
        else:
            raise InputError.at(
                file, line, start - line_start + 1, f"unexpected character {m.group()!r}"
            )
    append(Token(EOF, "", line, len(text) - line_start + 1))
    return tokens


def number_value(text: str) -> float:
    """The value of a NUMBER token (decimal, exponent or 0x hexadecimal); inf where it is too
    large for a float (the parser refuses it, at its place)."""
    try:
        return float(text)
    except ValueError:
        pass
    try:
        return float(int(text, 16))
    except (OverflowError, ValueError):
        return math.inf


def read_source(path: Path | str) -> bytes:
    """A file's bytes, or InputError (no such file, a folder, too big, not readable)."""
    return read_input_bytes(path, MAX_FILE_BYTES)


def decode_source(data: bytes, name: str) -> tuple[str, list[Problem]]:
    """The text of a world's bytes (gunzipped when they start with the gzip magic), and warnings.

    Bytes that are not UTF-8 (1990s worlds often hold Latin-1 in comments) are read as Latin-1,
    with one warning at the first bad byte.
    """
    if data[:2] == b"\x1f\x8b":
        data = _gunzip(data, name)
    if len(data) > MAX_FILE_BYTES:
        raise InputError.at(name, 1, 1, f"the world is over {MAX_FILE_BYTES >> 20} MB")
    try:
        return data.decode("utf-8"), []
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        column = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        message = "not valid UTF-8 (as '#VRML V2.0 utf8' says); read as Latin-1 from here on"
        place = SourceLocation(name, line, column)
        return data.decode("latin-1"), [Problem(place, message, Severity.WARNING)]


def _gunzip(data: bytes, name: str) -> bytes:
    inflater = zlib.decompressobj(16 + zlib.MAX_WBITS)
    try:
        out = inflater.decompress(data, MAX_FILE_BYTES + 1)
    except zlib.error as e:
        raise InputError.at(name, 1, 1, f"the gzip data is corrupt ({e})") from None
    if len(out) > MAX_FILE_BYTES:
        raise InputError.at(name, 1, 1, f"the world is over {MAX_FILE_BYTES >> 20} MB unzipped")
    if not inflater.eof:
        raise InputError.at(
            name, 1, 1, "the gzip data is truncated: it ends before the end of the compressed world"
        )
    return out
