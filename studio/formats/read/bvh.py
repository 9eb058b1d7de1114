"""BVH motion capture files: the HIERARCHY of joints with their OFFSETs and CHANNELS, and the
MOTION block of frames, read into arrays (one row of channel values per frame).

Lines may end in CRLF, LF or CR, mixed; columns are 1-based characters (a tab counts as one).
Joint names are the rest of their line, so Mixamo's `mixamorig:Hips` is a name like any other.
Rotation channels are degrees, composed in the order the CHANNELS line lists them (see
`studio.engine.quaternion.from_euler`); OFFSETs and positions are in the file's own units.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import InputError, Problem, Severity, SourceLocation
from studio.core.files import read_input_bytes
from studio.engine import quaternion as quat

Float = NDArray[np.float64]
Index = NDArray[np.int32]

MAX_FILE_BYTES = 64 * 1024 * 1024
"""BVH files larger than this are refused before they are read (about six minutes of 120 fps
capture of a 60-joint skeleton; CMU's files are under 10 MB)."""
FRAME_TIME_RANGE_S = (1e-4, 10.0)
"""The frame times a file may give (10,000 fps to one frame in 10 s)."""
CHANNEL_NAMES = frozenset(f"{axis}{kind}" for axis in "XYZ" for kind in ("position", "rotation"))
_LINE_BREAK = re.compile(r"\r\n|\r|\n")
_TOKEN = re.compile(r"\S+")
_HEADER = re.compile(r"^\s*(Frames|Frame\s+Time)\s*:\s*", re.IGNORECASE)


@dataclass(frozen=True)
class BvhJoint:
    """One joint of the HIERARCHY; `parent` is an index into the joint list (-1 for ROOT)."""

    name: str
    parent: int
    offset: Float
    channels: tuple[str, ...]
    end_site: Float | None = None


@dataclass(frozen=True, eq=False)
class BvhMotion:
    """A parsed BVH file: joints parents-first, and `frames` (F, C) of every channel's values.

    Columns of `frames` follow the joints in file order, each joint's channels in its CHANNELS
    order. `warnings` holds doubts that did not stop the read (extra frame lines).
    """

    name: str
    joints: list[BvhJoint]
    frame_time_s: float
    frames: Float
    warnings: tuple[Problem, ...] = ()
    _starts: tuple[int, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        starts, total = [], 0
        for joint in self.joints:
            starts.append(total)
            total += len(joint.channels)
        if self.frames.ndim != 2 or self.frames.shape[1] != total:
            raise ValueError(f"expected frames (F, {total}), got {self.frames.shape}")
        object.__setattr__(self, "_starts", tuple(starts))

    @property
    def frame_count(self) -> int:
        return int(self.frames.shape[0])

    @property
    def duration_s(self) -> float:
        return self.frame_count * self.frame_time_s

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    @property
    def parents(self) -> Index:
        return np.array([j.parent for j in self.joints], dtype=np.int32)

    @property
    def offsets(self) -> Float:
        """Each joint's OFFSET from its parent (J, 3), file units."""
        return np.array([j.offset for j in self.joints], dtype=np.float64).reshape(-1, 3)

    def channel(self, joint: str, name: str) -> Float:
        """One channel's values over all frames (F,), e.g. `channel("Hips", "Yposition")`."""
        j = self.joint_names.index(joint)
        return self.frames[:, self._starts[j] + self.joints[j].channels.index(name)]

    def local_rotations(self) -> Float:
        """Every joint's rotation in its parent's frame, all frames (F, J, 4) quaternions.

        Joints with fewer than three rotation channels get zero angles for the missing axes;
        joints sharing a channel order are converted in one vectorised step.
        """
        result = quat.identity((self.frame_count, len(self.joints)))
        by_order: dict[str, tuple[list[int], list[list[int]]]] = {}
        for j, joint in enumerate(self.joints):
            axes = [c[0] for c in joint.channels if c.endswith("rotation")]
            if not axes:
                continue
            columns = [
                self._starts[j] + i for i, c in enumerate(joint.channels) if c.endswith("rotation")
            ]
            order = "".join(axes) + "".join(a for a in "XYZ" if a not in axes)
            joints, cols = by_order.setdefault(order, ([], []))
            joints.append(j)
            cols.append(columns)
        for order, (joints, cols) in by_order.items():
            angles = np.zeros((self.frame_count, len(joints), 3))
            for k, columns in enumerate(cols):
                angles[:, k, : len(columns)] = self.frames[:, columns]
            result[:, joints, :] = quat.from_euler(angles, order, degrees=True)
        return result

    def root_positions(self) -> Float:
        """The ROOT's position (F, 3) in file units: its position channels, else its OFFSET.

        As in most readers, position channels replace the OFFSET rather than add to it.
        """
        root = self.joints[0]
        positions = np.broadcast_to(root.offset, (self.frame_count, 3)).copy()
        for i, name in enumerate(root.channels):
            if name.endswith("position"):
                positions[:, "XYZ".index(name[0])] = self.frames[:, self._starts[0] + i]
        return positions


@dataclass(frozen=True)
class _Token:
    text: str
    line: int
    column: int


class _Tokens:
    """The HIERARCHY's words with their places, read up to (and including) MOTION."""

    def __init__(self, lines: list[str], name: str) -> None:
        self.name = name
        self.lines = lines
        self._items = self._scan(lines)
        self.last = _Token("", 1, 1)

    @staticmethod
    def _scan(lines: list[str]) -> Iterator[_Token]:
        for number, line in enumerate(lines, start=1):
            for match in _TOKEN.finditer(line):
                yield _Token(match.group(), number, match.start() + 1)

    def next_or_none(self) -> _Token | None:
        token = next(self._items, None)
        if token is not None:
            self.last = token
        return token

    def next(self, expected: str) -> _Token:
        token = next(self._items, None)
        if token is None:
            raise self.error(self.end(), f"the file ends where {expected} was expected")
        self.last = token
        return token

    def rest_of_line(self, after: _Token) -> str:
        """The text after a keyword on its line (a joint's name), consuming its words."""
        text = self.lines[after.line - 1][after.column - 1 + len(after.text) :].strip()
        for _ in text.split():
            self.next("a name")
        return text

    def end(self) -> _Token:
        line = len(self.lines)
        while line > 1 and not self.lines[line - 1].strip():
            line -= 1
        return _Token("", line, len(self.lines[line - 1].rstrip()) + 1)

    def error(self, at: _Token, message: str) -> InputError:
        return InputError.at(self.name, at.line, at.column, message)


def _number(tokens: _Tokens, what: str) -> float:
    token = tokens.next(what)
    try:
        value = float(token.text)
    except ValueError:
        raise tokens.error(token, f"expected {what}, not {token.text!r}") from None
    if not np.isfinite(value):
        raise tokens.error(token, f"{what} must be a finite number, not {token.text!r}")
    return value


def _offset(tokens: _Tokens) -> Float:
    return np.array([_number(tokens, "an OFFSET value") for _ in range(3)])


def _expect(tokens: _Tokens, word: str, context: str) -> _Token:
    token = tokens.next(f"{word!r} {context}")
    if token.text != word:
        raise tokens.error(token, f"expected {word!r} {context}, not {token.text!r}")
    return token


def _channels(tokens: _Tokens) -> tuple[str, ...]:
    count_token = tokens.next("a channel count")
    if not count_token.text.isdigit() or int(count_token.text) > 6:
        raise tokens.error(count_token, f"expected a channel count 0..6, not {count_token.text!r}")
    names: list[str] = []
    for _ in range(int(count_token.text)):
        token = tokens.next("a channel name")
        if token.text not in CHANNEL_NAMES:
            raise tokens.error(
                token, f"unknown channel {token.text!r} (use X/Y/Z position or rotation)"
            )
        if token.text in names:
            raise tokens.error(token, f"channel {token.text!r} appears twice for one joint")
        names.append(token.text)
    return tuple(names)


def _open_joint(
    tokens: _Tokens, joints: list[BvhJoint], keyword: _Token, parent: int
) -> tuple[tuple[int, str, _Token], _Token]:
    """Read a JOINT's (or the ROOT's) name, `{`, OFFSET and CHANNELS: the open joint (its index,
    name and brace) and the token after them (a child, an End Site or the closing brace)."""
    name = tokens.rest_of_line(keyword).removesuffix("{").strip()
    if not name:
        raise tokens.error(keyword, f"{keyword.text} without a name")
    brace = (
        tokens.last
        if tokens.last.text.endswith("{")
        else _expect(tokens, "{", f"after {keyword.text} {name}")
    )
    _expect(tokens, "OFFSET", f"first in joint {name!r}")
    offset = _offset(tokens)
    token = tokens.next("CHANNELS")
    channels: tuple[str, ...] = ()
    if token.text == "CHANNELS":
        channels = _channels(tokens)
        token = tokens.next(f"'}}' closing joint {name!r}")
    joints.append(BvhJoint(name, parent, offset, channels))
    return (len(joints) - 1, name, brace), token


def _joints(tokens: _Tokens, root: _Token) -> list[BvhJoint]:
    """Every joint under the ROOT, parents first. A stack of open joints, not recursion, so any
    depth of JOINT blocks reads (a file of 1,000 nested JOINTs is as good as a flat one)."""
    joints: list[BvhJoint] = []
    opened, token = _open_joint(tokens, joints, root, -1)
    stack = [opened]
    while True:
        index, name, brace = stack[-1]
        if token.text == "}":
            stack.pop()
            if not stack:
                return joints
            token = tokens.next(f"'}}' closing joint {stack[-1][1]!r}")
            continue
        if token.text == "JOINT":
            opened, token = _open_joint(tokens, joints, token, index)
            stack.append(opened)
            continue
        if token.text == "End":
            _expect(tokens, "Site", "after 'End'")
            _expect(tokens, "{", "opening an End Site")
            _expect(tokens, "OFFSET", "in an End Site")
            site = _offset(tokens)
            _expect(tokens, "}", "closing an End Site")
            joints[index] = dataclasses.replace(joints[index], end_site=site)
        elif token.text in ("MOTION", "ROOT"):
            raise tokens.error(
                token,
                f"{token.text} inside joint {name!r}: its '{{' at {brace.line}:{brace.column}"
                " is never closed",
            )
        else:
            raise tokens.error(
                token, f"expected JOINT, End Site or '}}' in joint {name!r}, not {token.text!r}"
            )
        token = tokens.next(f"'}}' closing joint {name!r}")


def _hierarchy(tokens: _Tokens) -> tuple[list[BvhJoint], _Token]:
    """The joints, and the MOTION token that follows them."""
    first = tokens.next("HIERARCHY")
    if first.text != "HIERARCHY":
        raise tokens.error(first, f"a BVH file starts with HIERARCHY, not {first.text!r}")
    root = tokens.next("ROOT")
    if root.text != "ROOT":
        raise tokens.error(root, f"expected ROOT after HIERARCHY, not {root.text!r}")
    joints = _joints(tokens, root)
    token = tokens.next_or_none()
    if token is None:
        raise tokens.error(tokens.end(), "the file has no MOTION section")
    if token.text in ("JOINT", "End", "}"):
        raise tokens.error(
            token, f"{token.text!r} outside the ROOT's braces: the hierarchy is broken"
        )
    if token.text == "ROOT":
        raise tokens.error(token, "a second ROOT: only one skeleton per file is supported")
    if token.text != "MOTION":
        raise tokens.error(token, f"expected MOTION after the hierarchy, not {token.text!r}")
    return joints, token


def _header_value(lines: list[str], number: int, key: str, name: str) -> tuple[str, int]:
    """The value text and its column on a `Frames:` / `Frame Time:` line (1-based number)."""
    if number > len(lines):
        last = lines[-1]
        raise InputError.at(
            name, len(lines), len(last.rstrip()) + 1, f"the file ends where '{key}:' was expected"
        )
    line = lines[number - 1]
    match = _HEADER.match(line)
    if match is None or re.sub(r"\s+", " ", match.group(1)).lower() != key.lower():
        column = len(line) - len(line.lstrip()) + 1
        raise InputError.at(name, number, column, f"expected '{key}:' here")
    value = line[match.end() :].strip()
    if not value:
        raise InputError.at(name, number, len(line.rstrip()) + 1, f"'{key}:' needs a value")
    return value, match.end() + 1


def _motion_header(lines: list[str], motion: _Token, name: str) -> tuple[int, float, int]:
    """Declared frame count, frame time (s), and the line number of the first frame."""
    line = motion.line + 1
    text, column = _header_value(lines, line, "Frames", name)
    if not text.isdigit():
        raise InputError.at(
            name, line, column, f"the frame count must be a whole number, not {text!r}"
        )
    count = int(text)
    if count == 0:
        raise InputError.at(name, line, column, "'Frames: 0': the file holds no motion")
    text, column = _header_value(lines, line + 1, "Frame Time", name)
    try:
        frame_time_s = float(text)
    except ValueError:
        raise InputError.at(
            name, line + 1, column, f"the frame time must be a number, not {text!r}"
        ) from None
    low_s, high_s = FRAME_TIME_RANGE_S
    if not (np.isfinite(frame_time_s) and frame_time_s > 0.0):
        raise InputError.at(
            name, line + 1, column, f"the frame time must be positive, not {text!r}"
        )
    if not low_s <= frame_time_s <= high_s:
        raise InputError.at(
            name,
            line + 1,
            column,
            f"the frame time must lie within {low_s:g} to {high_s:g} s, not {text!r}",
        )
    return count, frame_time_s, line + 2


def _bad_value(lines: list[str], first: int, name: str) -> InputError:
    """The first value of the frame lines (from line `first`) that is not a finite number."""
    for number in range(first, len(lines) + 1):
        for match in _TOKEN.finditer(lines[number - 1]):
            try:
                ok = bool(np.isfinite(float(match.group())))
            except ValueError:
                ok = False
            if not ok:
                return InputError.at(
                    name, number, match.start() + 1, f"not a number: {match.group()!r}"
                )
    raise AssertionError("no bad value found")


def _frames(
    lines: list[str], first: int, declared: int, channels: int, name: str
) -> tuple[Float, list[Problem]]:
    numbers = [n for n in range(first, len(lines) + 1) if lines[n - 1].strip()]
    warnings: list[Problem] = []
    if len(numbers) > declared:
        extra = numbers[declared]
        warnings.append(
            Problem(
                SourceLocation(name, extra, 1),
                f"{len(numbers) - declared} frame lines after the {declared} that 'Frames:' declares are ignored",
                Severity.WARNING,
            )
        )
        numbers = numbers[:declared]
    rows = [lines[n - 1].split() for n in numbers]
    for number, row in zip(numbers, rows, strict=True):
        if len(row) != channels:
            line = lines[number - 1]
            if len(row) < channels:
                column = len(line.rstrip()) + 1
            else:
                column = [m.start() for m in _TOKEN.finditer(line)][channels] + 1
            raise InputError.at(
                name, number, column, f"a frame needs {channels} values, this one has {len(row)}"
            )
    if len(numbers) < declared:
        end = len(lines)
        while end > 1 and not lines[end - 1].strip():
            end -= 1
        raise InputError.at(
            name,
            end,
            len(lines[end - 1].rstrip()) + 1,
            f"'Frames:' declares {declared} frames but the file ends after {len(numbers)}",
        )
    try:
        values = np.array([v for row in rows for v in row], dtype=np.float64)
    except ValueError:
        raise _bad_value(lines, first, name) from None
    if not np.all(np.isfinite(values)):
        raise _bad_value(lines, first, name)
    return values.reshape(len(rows), channels), warnings


def parse(text: str, name: str) -> BvhMotion:
    """A BVH file's text (`name` is for messages and the motion's name)."""
    lines = _LINE_BREAK.split(text)
    tokens = _Tokens(lines, name)
    joints, motion = _hierarchy(tokens)
    declared, frame_time_s, first = _motion_header(lines, motion, name)
    channels = sum(len(j.channels) for j in joints)
    frames, warnings = _frames(lines, first, declared, channels, name)
    return BvhMotion(Path(name).stem, joints, frame_time_s, frames, tuple(warnings))


def read(path: Path | str) -> BvhMotion:
    """Read a BVH file from disk (UTF-8, or Latin-1 where it is not valid UTF-8); a file over
    MAX_FILE_BYTES is refused before it is read."""
    path = Path(path)
    try:
        data = read_input_bytes(path, MAX_FILE_BYTES)
    except OSError as error:
        raise InputError.at(str(path), 1, 1, f"cannot read the file: {error.strerror}") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    return parse(text, str(path))
