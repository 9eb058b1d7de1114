"""The import graph of studio/, read from the source with ast: which module imports which
(function-level imports included, `if TYPE_CHECKING:` ones left out), its cycles, and the
package-level picture of docs/architecture.md as a Mermaid diagram.

`python -m tools.import_graph` rewrites the diagram in docs/architecture.md from the code;
tests/test_import_graph.py fails when the code has a cycle or the picture is out of date.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDIO = ROOT / "studio"
DOC = ROOT / "docs" / "architecture.md"
GUI = ("studio.preview", "studio.timeline", "studio.ui", "studio.cli")
"""The packages above the line (HOUSE_STYLE.md): the only ones that may import Qt or moderngl."""

Graph = dict[str, set[str]]


def module_name(path: Path, root: Path = STUDIO) -> str:
    parts = path.relative_to(root.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement, at any depth, except under `if TYPE_CHECKING:`."""
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            for other in node.orelse:
                yield from _imports(other)
            continue
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        yield from _imports(node)


def _targets(
    node: ast.Import | ast.ImportFrom, package: str, known: Mapping[str, Path]
) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    base = node.module or ""
    if node.level:
        parts = package.split(".")
        up = parts[: len(parts) - node.level + 1]
        base = ".".join([*up, base] if base else up)
    # `from a.b import c`: the submodule a.b.c where there is one, else a name of a.b.
    return [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]


def import_graph(root: Path = STUDIO) -> Graph:
    """Module -> the studio modules it imports."""
    paths = {module_name(p, root): p for p in sorted(root.rglob("*.py"))}
    graph: Graph = {name: set() for name in paths}
    for name, path in paths.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in _imports(ast.parse(path.read_text("utf-8"), str(path))):
            found = _targets(node, package, paths)
            graph[name] |= {t for t in found if t in paths and t != name}
    return graph


def cycles(graph: Mapping[str, set[str]]) -> list[set[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[set[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(component)

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def package_of(module: str) -> str | None:
    """The box a module is drawn in: its top package, the formats by subpackage; None for the
    package's own `studio/__init__.py` and `__main__.py`."""
    parts = module.split(".")
    if len(parts) < 2 or parts[1] == "__main__":
        return None
    return ".".join(parts[:3] if parts[1] == "formats" and len(parts) > 2 else parts[:2])


def package_graph(graph: Mapping[str, set[str]]) -> Graph:
    return grouped(graph, package_of)


def reduced(graph: Mapping[str, set[str]]) -> Graph:
    """The transitive reduction of an acyclic graph: an edge a -> c is left out where a path
    a -> b -> ... -> c says the same."""

    def reach(v: str, seen: set[str]) -> set[str]:
        for w in graph.get(v, ()):
            if w not in seen:
                seen.add(w)
                reach(w, seen)
        return seen

    below = {v: reach(v, set()) for v in graph}
    return {
        a: {c for c in targets if not any(c in below[b] for b in targets if b != c)}
        for a, targets in graph.items()
    }


def flow_of(module: str) -> str | None:
    """The box a module is drawn in on the picture of the pipelines and the formats: each
    pipeline module, each reader and writer, the EML, world and lip-sync packages."""
    parts = module.split(".")
    if parts[1:2] == ["pipeline"] and len(parts) > 2:
        return module
    if parts[1:2] == ["formats"] and len(parts) > 2:
        return ".".join(
            parts[:4] if parts[2] in ("read", "write") and len(parts) > 3 else parts[:3]
        )
    return None


def grouped(graph: Mapping[str, set[str]], box: Callable[[str], str | None]) -> Graph:
    """The graph between boxes: a -> b where a module of a imports one of b."""
    out: Graph = {}
    for a, targets in graph.items():
        pa = box(a)
        if pa is None:
            continue
        out.setdefault(pa, set())
        for b in targets:
            pb = box(b)
            if pb is not None and pb != pa:
                out[pa].add(pb)
    return {k: v for k, v in out.items() if v or any(k in t for t in out.values())}


def _node(package: str) -> str:
    return package.removeprefix("studio.").replace(".", "_")


def _label(box: str) -> str:
    return box.removeprefix("studio.")


def mermaid(graph: Mapping[str, set[str]]) -> str:
    """The package graph, reduced, as a Mermaid flowchart: lower layers at the bottom, the
    packages above the line in a box of their own."""
    lines = ["flowchart BT"]
    for name, title, members in (
        ("above", "above the line: Qt, pyqtgraph, moderngl", sorted(p for p in graph if p in GUI)),
        ("below", "below the line: Python, numpy, lxml", sorted(p for p in graph if p not in GUI)),
    ):
        lines.append(f'  subgraph {name}["{title}"]')
        lines += [f'    {_node(p)}["{_label(p)}"]' for p in members]
        lines.append("  end")
    return "\n".join(lines + _edges(graph))


def flow_mermaid(graph: Mapping[str, set[str]]) -> str:
    """The pipelines and the formats they call, every import drawn, left to right."""
    lines = ["flowchart LR"] + [f'  {_node(p)}["{_label(p)}"]' for p in sorted(graph)]
    return "\n".join(lines + _edges(graph, reduce=False))


def _edges(graph: Mapping[str, set[str]], reduce: bool = True) -> list[str]:
    drawn = reduced(graph) if reduce else graph
    return [f"  {_node(a)} --> {_node(b)}" for a, t in sorted(drawn.items()) for b in sorted(t)]


def diagram_blocks() -> dict[str, str]:
    """Each picture's marker name and its Mermaid text, as the code is now."""
    graph = import_graph()
    return {
        "layers": mermaid(package_graph(graph)),
        "formats": flow_mermaid(grouped(graph, flow_of)),
    }


def _markers(name: str) -> tuple[str, str]:
    return f"<!-- import graph {name}: begin -->", f"<!-- import graph {name}: end -->"


def documented(text: str, name: str) -> str:
    """The Mermaid text between a picture's markers in the document."""
    begin, end = _markers(name)
    body = text[text.index(begin) + len(begin) : text.index(end)]
    return body.strip().removeprefix("```mermaid").removesuffix("```").strip()


def main() -> int:
    text = DOC.read_text("utf-8")
    for name, body in diagram_blocks().items():
        begin, end = _markers(name)
        old = text[text.index(begin) : text.index(end) + len(end)]
        text = text.replace(old, f"{begin}\n```mermaid\n{body}\n```\n{end}")
    DOC.write_text(text, "utf-8")
    print(f"wrote the import graphs into {DOC.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
