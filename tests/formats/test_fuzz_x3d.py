"""Fuzzing the x3d reader (issue 20): 200 seeded mutants of the reference files, the examples
and small generated inputs (benchmarks/fuzz.py's mutator; `python -m benchmarks.fuzz --reader
x3d` runs it for longer). Each must give a located error or a project that validates."""

from __future__ import annotations

from benchmarks.fuzz import fuzz, readers


def test_x3d_mutants_give_located_errors_or_valid_projects() -> None:
    tally = fuzz(readers()["x3d"], seed=20, cases=200, seconds=None)
    assert tally.findings == []
    assert tally.cases >= 200
    assert tally.outcomes.get("error", 0) > 0 and tally.outcomes.get("project", 0) > 0
