"""No import cycle in studio/: the graph of which studio module imports which (read from the
source with ast, function-level imports included, `if TYPE_CHECKING:` imports left out) has
none, so each module can be read, tested and imported on its own, lower layers first; and the
pictures of docs/architecture.md are the graph as the code has it now."""

from __future__ import annotations

from pathlib import Path

from tools.import_graph import DOC, cycles, diagram_blocks, documented, import_graph

KNOWN_CYCLES: frozenset[frozenset[str]] = frozenset()
"""Cycles being taken apart elsewhere, each as the set of its modules."""


def test_the_graph_sees_the_imports() -> None:
    graph = import_graph()
    assert "studio.model.project" in graph["studio.formats.eml.reader"]
    assert "studio.formats.eml.versions" in graph["studio.formats.eml.reader"]
    assert "studio.core.time" in graph["studio.model.project"]


def test_lazy_imports_count_and_type_checking_ones_do_not(tmp_path: Path) -> None:
    pkg = tmp_path / "studio"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from studio import b\n"
        "def f() -> None:\n    from . import c\n"
    )
    (pkg / "b.py").write_text("import studio.a\n")
    (pkg / "c.py").write_text("from studio.a import f\n")
    graph = import_graph(pkg)
    assert graph["studio.a"] == {"studio.c"} and graph["studio.b"] == {"studio.a"}
    assert cycles(graph) == [{"studio.a", "studio.c"}]


def test_a_cycle_is_found() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [{"a", "b", "c"}]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_studio_has_no_import_cycle() -> None:
    found = [c for c in cycles(import_graph()) if frozenset(c) not in KNOWN_CYCLES]
    assert not found, "import cycles: " + "; ".join(" <-> ".join(sorted(c)) for c in found)


def test_the_architecture_pictures_are_made_from_the_code() -> None:
    text = DOC.read_text("utf-8")
    for name, body in diagram_blocks().items():
        assert documented(text, name) == body, (
            f"docs/architecture.md's {name} picture is out of date: python -m tools.import_graph"
        )
