"""Errors the user can cause, each with the place in a file it comes from.

Every message the studio shows about a file reads `FILE:LINE:COL: message`, on the command line
and in the GUI's dialogs alike; these types carry what that line needs.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from enum import StrEnum


@dataclass(frozen=True, order=True)
class SourceLocation:
    """A place in a text file: 1-based line and column."""

    file: str
    line: int = 1
    column: int = 1

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Problem:
    """One thing wrong (or doubtful) in a file, at one place."""

    location: SourceLocation
    message: str
    severity: Severity = Severity.ERROR

    def format(self) -> str:
        if self.severity is Severity.WARNING:
            return f"{self.location}: warning: {self.message}"
        return f"{self.location}: {self.message}"


class StudioError(Exception):
    """Base of every error a user can cause; never shown as a traceback."""


class InputError(StudioError):
    """A file or an argument the studio cannot use: one or more problems with their places."""

    def __init__(self, problems: Sequence[Problem]) -> None:
        if not problems:
            raise ValueError("an InputError needs at least one problem")
        self.problems: tuple[Problem, ...] = tuple(problems)
        super().__init__("\n".join(p.format() for p in self.problems))

    @classmethod
    def at(cls, file: str, line: int, column: int, message: str) -> InputError:
        return cls([Problem(SourceLocation(file, line, column), message)])

    def lines(self) -> list[str]:
        return [p.format() for p in self.problems]


class UsageError(StudioError):
    """A command used in a way it cannot be (no file place to name)."""


class WriteError(StudioError):
    """A file the studio could not write (read-only folder, full disk, no such folder): the
    message is `cannot write PATH: reason`, and the file that was there is untouched."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(f"cannot write {path}: {reason}")
        self.path = path
        self.reason = reason


def errors_only(problems: Iterable[Problem]) -> list[Problem]:
    return [p for p in problems if p.severity is Severity.ERROR]
