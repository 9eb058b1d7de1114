"""Allen's 13 interval relations (Table 1 of the CONFUCIUS paper), as endpoint conditions.

`relation_between(a, b)` names the one relation that holds between two time ranges; a
`Relation` in a project is a constraint that the engine keeps true when clips move.
"""

from __future__ import annotations

from enum import StrEnum

from studio.core.time import TIME_TOLERANCE_S, TimeRange


class AllenRelation(StrEnum):
    PRECEDES = "precedes"
    PRECEDED_BY = "preceded_by"
    MEETS = "meets"
    MET_BY = "met_by"
    OVERLAPS = "overlaps"
    OVERLAPPED_BY = "overlapped_by"
    DURING = "during"
    CONTAINS = "contains"
    STARTS = "starts"
    STARTED_BY = "started_by"
    FINISHES = "finishes"
    FINISHED_BY = "finished_by"
    EQUALS = "equals"

    @property
    def inverse(self) -> AllenRelation:
        """The relation of b to a when this is the relation of a to b."""
        return _INVERSE[self]

    def holds(self, a: TimeRange, b: TimeRange) -> bool:
        return relation_between(a, b) is self


_PAIRS = [
    (AllenRelation.PRECEDES, AllenRelation.PRECEDED_BY),
    (AllenRelation.MEETS, AllenRelation.MET_BY),
    (AllenRelation.OVERLAPS, AllenRelation.OVERLAPPED_BY),
    (AllenRelation.DURING, AllenRelation.CONTAINS),
    (AllenRelation.STARTS, AllenRelation.STARTED_BY),
    (AllenRelation.FINISHES, AllenRelation.FINISHED_BY),
    (AllenRelation.EQUALS, AllenRelation.EQUALS),
]
_INVERSE = {**{a: b for a, b in _PAIRS}, **{b: a for a, b in _PAIRS}}


def _cmp(u: float, v: float) -> int:
    if abs(u - v) <= TIME_TOLERANCE_S:
        return 0
    return -1 if u < v else 1


def relation_between(a: TimeRange, b: TimeRange) -> AllenRelation:
    """The Allen relation of `a` to `b` ("a during b"), endpoints compared within tolerance."""
    ss = _cmp(a.start_s, b.start_s)
    ee = _cmp(a.end_s, b.end_s)
    if ss == 0 and ee == 0:
        return AllenRelation.EQUALS
    if ss == 0:
        return AllenRelation.STARTS if ee < 0 else AllenRelation.STARTED_BY
    if ee == 0:
        return AllenRelation.FINISHES if ss > 0 else AllenRelation.FINISHED_BY
    a_end_b_start = _cmp(a.end_s, b.start_s)
    if a_end_b_start == 0:
        return AllenRelation.MEETS
    if a_end_b_start < 0:
        return AllenRelation.PRECEDES
    b_end_a_start = _cmp(b.end_s, a.start_s)
    if b_end_a_start == 0:
        return AllenRelation.MET_BY
    if b_end_a_start < 0:
        return AllenRelation.PRECEDED_BY
    if ss < 0:
        return AllenRelation.OVERLAPS if ee < 0 else AllenRelation.CONTAINS
    return AllenRelation.DURING if ee < 0 else AllenRelation.OVERLAPPED_BY
