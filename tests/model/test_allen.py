"""Allen's 13 interval relations, as Table 1 of the CONFUCIUS paper defines them by endpoints."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from studio.core.time import TimeRange
from studio.model.allen import AllenRelation, relation_between

R = AllenRelation

# x relative to y, one example each, read off Table 1's endpoint conditions.
EXAMPLES = {
    R.PRECEDES: ((0, 1), (2, 3)),  # x_e < y_s
    R.PRECEDED_BY: ((2, 3), (0, 1)),
    R.MEETS: ((0, 2), (2, 3)),  # x_e = y_s
    R.MET_BY: ((2, 3), (0, 2)),
    R.OVERLAPS: ((0, 2), (1, 3)),  # x_s < y_s < x_e < y_e
    R.OVERLAPPED_BY: ((1, 3), (0, 2)),
    R.DURING: ((1, 2), (0, 3)),  # x_s > y_s and x_e < y_e
    R.CONTAINS: ((0, 3), (1, 2)),
    R.STARTS: ((0, 1), (0, 3)),  # x_s = y_s and x_e < y_e
    R.STARTED_BY: ((0, 3), (0, 1)),
    R.FINISHES: ((2, 3), (0, 3)),  # x_e = y_e and x_s > y_s
    R.FINISHED_BY: ((0, 3), (2, 3)),
    R.EQUALS: ((0, 3), (0, 3)),
}


def _range(se: tuple[float, float]) -> TimeRange:
    return TimeRange(se[0], se[1] - se[0])


def test_there_are_thirteen_relations() -> None:
    assert len(AllenRelation) == 13 and set(EXAMPLES) == set(AllenRelation)


@pytest.mark.parametrize("relation", list(AllenRelation))
def test_each_relation_holds_for_its_example_and_no_other_does(relation: AllenRelation) -> None:
    x, y = (_range(se) for se in EXAMPLES[relation])
    assert relation_between(x, y) is relation
    assert [r for r in AllenRelation if r.holds(x, y)] == [relation]


@pytest.mark.parametrize("relation", list(AllenRelation))
def test_inverse_swaps_the_intervals(relation: AllenRelation) -> None:
    x, y = (_range(se) for se in EXAMPLES[relation])
    assert relation_between(y, x) is relation.inverse
    assert relation.inverse.inverse is relation


times = st.floats(-100, 100, allow_nan=False)


@given(times, st.floats(0, 50), times, st.floats(0, 50))
def test_exactly_one_relation_holds_and_inverse_is_consistent(
    a: float, da: float, b: float, db: float
) -> None:
    x, y = TimeRange(a, da), TimeRange(b, db)
    assert sum(r.holds(x, y) for r in AllenRelation) == 1
    assert relation_between(y, x) is relation_between(x, y).inverse


def test_endpoints_within_a_microsecond_count_as_equal() -> None:
    assert relation_between(TimeRange(0, 1), TimeRange(1.0000001, 1)) is R.MEETS
