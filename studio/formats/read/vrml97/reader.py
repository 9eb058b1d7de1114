"""The studio's VRML97 reader: nodes, DEF/USE, PROTO/EXTERNPROTO, Script declarations, ROUTEs.

Field values are read generically, without per-node type tables: numbers become floats (several
in a row a tuple, `1 2 3`), a `[ ]` list becomes a flat Python list, so an MFRotation is a list
of 4n floats. Instances of a PROTO are nodes whose `proto` is the declaration, so `node.get`
falls back to the PROTO's defaults. Errors raise InputError at the offending token; doubtful
things (unknown node types, ROUTEs to nowhere) are warnings on `scene.warnings`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from studio.core.errors import InputError, Problem, Severity, SourceLocation
from studio.formats.read.vrml97 import tokens as vrml_tokens
from studio.formats.read.vrml97.nodes import (
    BUILTIN_NODE_TYPES,
    DECLARATION_KINDS,
    FIELD_TYPES,
    NOWHERE,
    FieldValue,
    InterfaceDecl,
    ProtoDecl,
    Route,
    ScalarValue,
    VrmlNode,
    VrmlScene,
)
from studio.formats.read.vrml97.tokens import EOF, NAME, NUMBER, PUNCT, STRING, Token, number_value

MAX_NESTING = 100
"""Nodes and PROTO bodies nested deeper than this, together, are refused (an H-Anim figure with
fingers nests ~60 deep). Each level costs the parser about six Python frames, so 100 levels
stay well inside Python's default limit of 1,000 (a RecursionError is still caught, as a
backstop, and named at the token the parser stood at)."""
# fmt: off
_KEYWORDS = frozenset(
    {
        "DEF", "EXTERNPROTO", "FALSE", "IS", "NULL", "PROTO", "ROUTE", "TO", "TRUE", "USE", "eventIn",
        "eventOut", "exposedField", "field",
    }
)
# fmt: on


@dataclass
class _Scope:
    """A DEF/PROTO name space: the file, or one PROTO body (which still sees outer PROTOs)."""

    parent: _Scope | None = None
    proto: ProtoDecl | None = None
    defs: dict[str, VrmlNode] = field(default_factory=dict)
    protos: dict[str, ProtoDecl] = field(default_factory=dict)
    routes: list[Route] = field(default_factory=list)

    def lookup_proto(self, name: str) -> ProtoDecl | None:
        scope: _Scope | None = self
        while scope is not None:
            if name in scope.protos:
                return scope.protos[name]
            scope = scope.parent
        return None


class _Parser:
    def __init__(self, tokens: list[Token], file: str) -> None:
        self.toks = tokens
        self.pos = 0
        self.file = file
        self.warnings: list[Problem] = []
        self._warned_types: set[str] = set()
        self._depth = 0

    # -- tokens and problems -------------------------------------------------------------
    def loc(self, tok: Token) -> SourceLocation:
        return SourceLocation(self.file, tok.line, tok.column)

    def error(self, tok: Token, message: str) -> InputError:
        return InputError.at(self.file, tok.line, tok.column, message)

    def warn(self, tok: Token, message: str) -> None:
        self.warnings.append(Problem(self.loc(tok), message, Severity.WARNING))

    def next(self) -> Token:
        tok = self.toks[self.pos]
        if tok.kind != EOF:
            self.pos += 1
        return tok

    def peek_is(self, kind: str, text: str) -> bool:
        tok = self.toks[self.pos]
        return tok.kind == kind and tok.text == text

    def expect_name(self, what: str) -> Token:
        tok = self.next()
        if tok.kind != NAME or tok.text in _KEYWORDS:
            raise self.error(tok, f"expected {what}, found {_describe(tok)}")
        return tok

    def expect_punct(self, char: str, what: str) -> Token:
        tok = self.next()
        if tok.kind != PUNCT or tok.text != char:
            raise self.error(tok, f"expected '{char}' {what}, found {_describe(tok)}")
        return tok

    def unclosed(self, opener: Token, what: str) -> InputError:
        closer = "}" if opener.text == "{" else "]"
        return self.error(
            opener,
            f"this '{opener.text}' ({what}) is never closed: the file ends before its '{closer}'",
        )

    # -- statements ------------------------------------------------------------------------
    def statements(self, scope: _Scope, opener: Token | None) -> list[VrmlNode]:
        """Nodes, PROTOs and ROUTEs up to the end of file, or up to the '}' closing `opener`."""
        nodes: list[VrmlNode] = []
        while True:
            tok = self.toks[self.pos]
            if tok.kind == EOF:
                if opener is not None:
                    raise self.unclosed(opener, "PROTO body")
                return nodes
            if opener is not None and tok.kind == PUNCT and tok.text == "}":
                self.next()
                return nodes
            if tok.kind == NAME and tok.text in ("PROTO", "EXTERNPROTO", "ROUTE"):
                self.statement(scope)
            elif tok.kind == NAME:
                nodes.append(self.node(scope))
            elif tok.kind == PUNCT and tok.text in "}]":
                raise self.error(tok, f"this '{tok.text}' closes nothing: no '{{' or '[' is open")
            else:
                raise self.error(
                    tok, f"expected a node, PROTO, EXTERNPROTO or ROUTE, found {_describe(tok)}"
                )

    def statement(self, scope: _Scope) -> None:
        text = self.toks[self.pos].text
        if text == "ROUTE":
            self.route(scope)
        elif text == "PROTO":
            self.proto(scope)
        else:
            self.externproto(scope)

    def node(self, scope: _Scope) -> VrmlNode:
        tok = self.next()
        if tok.kind == NAME and tok.text == "USE":
            name = self.expect_name("a DEF name after USE")
            used = scope.defs.get(name.text)
            if used is None:
                raise self.error(name, _undefined(name.text, scope))
            return used
        if tok.kind == NAME and tok.text == "DEF":
            name = self.expect_name("a name after DEF")
            node = self.node_body(self.expect_name("a node type after DEF " + name.text), scope)
            node.def_name = name.text
            if name.text in scope.defs:
                self.warn(name, f"DEF {name.text} again: later USEs and ROUTEs mean this node")
            scope.defs[name.text] = node
            return node
        if tok.kind != NAME or tok.text in _KEYWORDS:
            raise self.error(tok, f"expected a node, found {_describe(tok)}")
        return self.node_body(tok, scope)

    def node_body(self, type_tok: Token, scope: _Scope) -> VrmlNode:
        opener = self.expect_punct("{", f"after the node type {type_tok.text}")
        self.enter(type_tok)
        node = self.node_fields(type_tok, opener, scope)
        self._depth -= 1
        return node

    def enter(self, tok: Token) -> None:
        """One level deeper (a node or a PROTO body), refused beyond MAX_NESTING."""
        if self._depth >= MAX_NESTING:
            raise self.error(tok, f"nodes and PROTOs are nested more than {MAX_NESTING} deep here")
        self._depth += 1

    def node_fields(self, type_tok: Token, opener: Token, scope: _Scope) -> VrmlNode:
        node = VrmlNode(type_tok.text, location=self.loc(type_tok))
        node.proto = scope.lookup_proto(type_tok.text)
        known = node.proto is not None or type_tok.text in BUILTIN_NODE_TYPES
        if not known and type_tok.text not in self._warned_types:
            self._warned_types.add(type_tok.text)
            self.warn(type_tok, f"unknown node type {type_tok.text!r} (not VRML97, no PROTO)")
        while True:
            tok = self.toks[self.pos]
            if tok.kind == PUNCT and tok.text == "}":
                self.next()
                return node
            if tok.kind == EOF:
                raise self.unclosed(opener, f"node {type_tok.text}")
            if tok.kind != NAME:
                raise self.error(
                    tok, f"expected a field name or '}}' in {type_tok.text}, found {_describe(tok)}"
                )
            if tok.text in ("PROTO", "EXTERNPROTO", "ROUTE"):
                self.statement(scope)
            elif tok.text in DECLARATION_KINDS and type_tok.text == "Script":
                node.script_interface.append(self.declaration(scope, defaults=True))
            else:
                self.node_field(node, scope)

    def node_field(self, node: VrmlNode, scope: _Scope) -> None:
        tok = self.expect_name(f"a field name in {node.type_name}")
        name = tok.text
        if node.proto is not None and node.proto.declaration(name) is None:
            self.warn(tok, f"{node.type_name} has no field {name!r}")
        if self.peek_is(NAME, "IS"):
            self.next()
            target = self.expect_name("a PROTO field name after IS")
            self.check_is(target, scope)
            node.is_links[name] = target.text
            return
        if name in node.fields:
            self.warn(tok, f"field {name!r} given twice in {node.type_name}; the last one is used")
        node.fields[name] = self.value(scope, name)
        node.field_locations[name] = self.loc(tok)

    def check_is(self, target: Token, scope: _Scope) -> None:
        if scope.proto is None:
            raise self.error(target, "IS can only be used inside a PROTO body")
        if scope.proto.declaration(target.text) is None:
            raise self.error(target, f"PROTO {scope.proto.name} declares no {target.text!r}")

    # -- values ----------------------------------------------------------------------------
    def value(self, scope: _Scope, field_name: str) -> FieldValue:
        tok = self.toks[self.pos]
        if tok.kind == NUMBER:
            numbers = self.numbers()
            return numbers[0] if len(numbers) == 1 else tuple(numbers)
        if tok.kind == STRING:
            self.next()
            return tok.text
        if tok.kind == PUNCT and tok.text == "[":
            return self.multiple(scope, field_name)
        if tok.kind == NAME:
            if tok.text in ("TRUE", "FALSE", "NULL"):
                self.next()
                return None if tok.text == "NULL" else tok.text == "TRUE"
            if self.starts_node():
                return self.node(scope)
        raise self.error(tok, f"expected a value for field {field_name!r}, found {_describe(tok)}")

    def starts_node(self) -> bool:
        tok = self.toks[self.pos]
        if tok.text in ("DEF", "USE"):
            return True
        after = self.toks[self.pos + 1] if tok.kind != EOF else tok
        return tok.text not in _KEYWORDS and after.kind == PUNCT and after.text == "{"

    def numbers(self) -> list[float]:
        toks = self.toks
        i = self.pos
        out: list[float] = []
        while toks[i].kind == NUMBER:
            value = number_value(toks[i].text)
            if not math.isfinite(value):
                raise self.error(toks[i], f"{toks[i].text[:40]!r} is too large to be a number")
            out.append(value)
            i += 1
        self.pos = i
        return out

    def multiple(self, scope: _Scope, field_name: str) -> list[ScalarValue]:
        opener = self.next()
        items: list[ScalarValue] = []
        while True:
            tok = self.toks[self.pos]
            if tok.kind == NUMBER:
                items.extend(self.numbers())
            elif tok.kind == STRING:
                items.append(self.next().text)
            elif tok.kind == PUNCT and tok.text == "]":
                self.next()
                return items
            elif tok.kind == NAME and tok.text in ("TRUE", "FALSE"):
                items.append(self.next().text == "TRUE")
            elif tok.kind == NAME and self.starts_node():
                items.append(self.node(scope))
            elif tok.kind == EOF:
                raise self.unclosed(opener, f"values of {field_name!r}")
            else:
                raise self.error(tok, f"unexpected {_describe(tok)} in the list of {field_name!r}")

    # -- declarations ------------------------------------------------------------------------
    def declaration(self, scope: _Scope, defaults: bool) -> InterfaceDecl:
        kind = self.next()
        if kind.kind != NAME or kind.text not in DECLARATION_KINDS:
            raise self.error(
                kind, f"expected eventIn, eventOut, field or exposedField, found {_describe(kind)}"
            )
        type_tok = self.expect_name(f"a field type after {kind.text}")
        if type_tok.text not in FIELD_TYPES:
            raise self.error(type_tok, f"unknown field type {type_tok.text!r}")
        name = self.expect_name(f"a name after {kind.text} {type_tok.text}")
        decl = InterfaceDecl(kind.text, type_tok.text, name.text, location=self.loc(name))
        if self.peek_is(NAME, "IS"):
            self.next()
            target = self.expect_name("a PROTO field name after IS")
            self.check_is(target, scope)
            decl.is_link = target.text
        elif defaults and kind.text in ("field", "exposedField"):
            decl.default = self.value(scope, name.text)
        return decl

    def interface(self, scope: _Scope, defaults: bool) -> list[InterfaceDecl]:
        opener = self.expect_punct("[", "to open the interface")
        decls: list[InterfaceDecl] = []
        while not self.peek_is(PUNCT, "]"):
            if self.toks[self.pos].kind == EOF:
                raise self.unclosed(opener, "PROTO interface")
            decls.append(self.declaration(scope, defaults))
        self.next()
        return decls

    def proto(self, scope: _Scope) -> None:
        self.next()
        name = self.expect_name("a name after PROTO")
        decl = ProtoDecl(name.text, self.interface(scope, defaults=True), self.loc(name))
        body = _Scope(parent=scope, proto=decl)
        self.enter(name)
        decl.body = self.statements(
            body, self.expect_punct("{", f"to open the body of {name.text}")
        )
        self._depth -= 1
        decl.routes, decl.defs, decl.protos = body.routes, body.defs, body.protos
        self.declare(scope, name, decl)

    def externproto(self, scope: _Scope) -> None:
        self.next()
        name = self.expect_name("a name after EXTERNPROTO")
        decl = ProtoDecl(name.text, self.interface(scope, defaults=False), self.loc(name))
        decl.external = True
        urls = self.value(scope, "url")
        decl.urls = [u for u in (urls if isinstance(urls, list) else [urls]) if isinstance(u, str)]
        self.declare(scope, name, decl)

    def declare(self, scope: _Scope, name: Token, decl: ProtoDecl) -> None:
        if name.text in scope.protos:
            self.warn(name, f"PROTO {name.text} declared again; later instances use this one")
        scope.protos[name.text] = decl

    def route(self, scope: _Scope) -> None:
        keyword = self.next()
        src, src_field = self.route_end(scope, "after ROUTE")
        to = self.next()
        if to.kind != NAME or to.text != "TO":
            raise self.error(to, f"expected TO in the ROUTE, found {_describe(to)}")
        dst, dst_field = self.route_end(scope, "after TO")
        if src is None or dst is None:
            return
        for node, event, incoming in ((src, src_field, False), (dst, dst_field, True)):
            if node.proto is not None and not node.proto.accepts(event.text, incoming):
                kind = "eventIn" if incoming else "eventOut"
                self.warn(event, f"{node.type_name} has no {kind} {event.text!r}; ROUTE ignored")
                return
        scope.routes.append(Route(src, src_field.text, dst, dst_field.text, self.loc(keyword)))

    def route_end(self, scope: _Scope, where: str) -> tuple[VrmlNode | None, Token]:
        name = self.expect_name(f"a DEF name {where}")
        self.expect_punct(".", f"between {name.text} and its event name")
        event = self.expect_name(f"an event name after {name.text}.")
        node = scope.defs.get(name.text)
        if node is None:
            self.warn(name, f"ROUTE names {name.text!r}, which no DEF names; ROUTE ignored")
        return node, event


def _undefined(name: str, scope: _Scope) -> str:
    outer = scope.parent
    while outer is not None and name not in outer.defs:
        outer = outer.parent
    if scope.proto is not None and outer is not None:
        return f"USE of {name!r} inside PROTO {scope.proto.name}: DEFs outside its body are not visible"
    return f"USE of undefined name {name!r} (no DEF before it)"


def _describe(tok: Token) -> str:
    if tok.kind == EOF:
        return "the end of the file"
    if tok.kind == STRING:
        return "a string"
    return repr(tok.text)


def parse(text: str, name: str) -> VrmlScene:
    """Parse VRML97 `text` (named `name` in messages)."""
    parser = _Parser(vrml_tokens.tokenize(text, name), name)
    scope = _Scope()
    try:
        nodes = parser.statements(scope, None)
    except RecursionError:
        tok = parser.toks[parser.pos]
        raise parser.error(tok, "nested too deeply to read here") from None
    return VrmlScene(name, nodes, scope.protos, scope.routes, scope.defs, parser.warnings)


def parse_bytes(data: bytes, name: str) -> VrmlScene:
    """Parse a file's bytes, gunzipping them first when they start with the gzip magic."""
    text, warnings = vrml_tokens.decode_source(data, name)
    scene = parse(text, name)
    scene.warnings[:0] = warnings
    return scene


def read(path: Path | str) -> VrmlScene:
    """Read a .wrl or .wrl.gz file (gzip is found by its magic bytes, not by the name)."""
    return parse_bytes(vrml_tokens.read_source(path), str(path))


__all__ = [
    "NOWHERE",
    "FieldValue",
    "InterfaceDecl",
    "ProtoDecl",
    "Route",
    "ScalarValue",
    "VrmlNode",
    "VrmlScene",
    "parse",
    "parse_bytes",
    "read",
]
