"""The examples in docs/eml.md are real: each one is a project the studio reads without a problem."""

from __future__ import annotations

import re

import pytest

from studio.formats import eml
from tests.conftest import REPO

DOC = REPO / "docs" / "eml.md"
BLOCKS = re.findall(r"```xml\n(.*?)```", DOC.read_text(encoding="utf-8"), re.DOTALL)


def test_the_reference_has_examples() -> None:
    assert len(BLOCKS) >= 10


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_each_example_in_the_eml_reference_is_a_valid_project(index: int) -> None:
    block = BLOCKS[index]
    if "<eml" not in block:
        pytest.fail(f"example {index} is not a whole project:\n{block}")
    result = eml.read_bytes(block.encode(), f"docs/eml.md example {index}")
    assert eml.warnings_of(result) == []
